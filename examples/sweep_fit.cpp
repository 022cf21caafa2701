// Example 2: a sweep driver. A few scenes (a slab of an endless drum at three speeds) run in
// turn with repose's angle meter attached, and the middle angle's rise with Omega is fitted
// with the analysis library's Theta = Theta_c + alpha Omega^2 (the paper's Fig. 2 fit).
//
//   sweep_fit [OMEGA_RPM ...]          (default: 20 40 60)
//
// The same sweep as a figure set needs no code (examples/my_material/); this is for drivers
// of one's own: another search, another quantity, another fit.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <vector>

#include "analysis/angle_meter.hpp"
#include "analysis/curve_fits.hpp"
#include "engine/engine.hpp"
#include "engine/run_phases.hpp"
#include "scene/resolve_scene.hpp"
#include "scene/scene_json.hpp"

int main(int argc, char** argv) {
    std::vector<double> omegas;
    for (int i = 1; i < argc; ++i) omegas.push_back(std::atof(argv[i]));
    if (omegas.empty()) omegas = {20, 40, 60};
    repose::Series fit_input;  // x: Omega (rpm), y: Theta (deg), err: its standard error
    try {
        for (double omega : omegas) {
            nlohmann::json doc = {
                {"drum",
                 {{"radius_m", 0.015}, {"length_m", 0.016}, {"omega_rpm", omega}, {"axial_boundary", "periodic"}}},
                {"grains", {{"diameter_m", 0.002}}},
                {"contact", {{"stiffness_n_m", 1000}}},
                {"phases", {{"settle_max_s", 0.2}, {"transient_rev", 0.25}, {"measure_rev", 0.75}}},
                {"output", {{"snapshot_interval_s", 0.03}}},
            };
            const repose::Scene scene = repose::parse_scene(doc);
            repose::Engine engine(scene);
            // The defaults that depend on the grains (slice width 2 d, column width d), filled in.
            const repose::Scene resolved = repose::resolved_for(scene, engine);
            const auto& a = resolved.analysis;
            repose::AngleMeterSpec spec{a.slice_width_m, {a.column_width_m, a.chord_fraction, a.s_shape_threshold_deg}};
            repose::AngleMeter meter(spec);
            repose::run_phases(engine, {&meter}, nullptr, resolved.output.snapshot_interval_s);
            const nlohmann::json r = meter.results();
            const auto& middle = r["theta_middle_deg"];
            if (!middle.is_object() || !middle["value"].is_number()) {
                std::cerr << "sweep_fit: no middle angle at " << omega << " rpm (regime " << r.value("regime", "?")
                          << ")\n";
                return 3;
            }
            const double theta = middle["value"], err = middle["err"].is_number() ? middle["err"].get<double>() : 0.5;
            std::printf("Omega = %5.1f rpm: Theta_middle = %.2f +- %.2f deg (%zu snapshots, %zu grains)\n", omega,
                        theta, err, meter.snapshots(), engine.size());
            fit_input.x.push_back(omega);
            fit_input.y.push_back(theta);
            fit_input.err.push_back(std::max(err, 0.05));
        }
        if (fit_input.x.size() < 3) return 0;  // two parameters need three points to say anything
        const repose::FitResult fit = repose::fit_quadratic(fit_input);
        std::printf(
            "fit Theta = Theta_c + alpha Omega^2: Theta_c = %.2f +- %.2f deg, alpha = %.3g +- %.2g deg/rpm^2, "
            "reduced chi^2 %.2f\n",
            fit.value[0], fit.error[0], fit.value[1], fit.error[1], fit.reduced_chi2);
        return fit.converged ? 0 : 4;
    } catch (const std::exception& e) {
        std::cerr << "sweep_fit: " << e.what() << "\n";
        return 2;
    }
}
