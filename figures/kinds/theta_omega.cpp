// Theta(Omega): the end-cap and middle angles against the rotation speed (the paper's fig.
// fit and fig. mri), with the quadratic fit, Zik et al.'s theory and Rajchenbach's law.
#include <algorithm>
#include <cmath>
#include <set>

#include "analysis/curve_fits.hpp"
#include "analysis/theory.hpp"
#include "figures/figure_series.hpp"
#include "figures/paper_fits.hpp"
#include "figures/paper_data.hpp"

namespace repose {

namespace {

void fits(const FigureInput& in, FigureData& d, const std::vector<FigureSeries>& measured, double x0, double x1) {
    for (const auto& s : measured) {
        const Series points = fit_input(s);
        if (distinct_x(points) < 3) {
            d.notes.push_back("quadratic fit of \"" + s.name + "\" needs 3 speeds, has " +
                              distinct_text(points, "speeds"));
            continue;
        }
        const FitResult fr = fit_quadratic(points);
        if (!fr.converged && fr.value.empty()) continue;
        const std::string where = s.name.substr(s.name.find(':') + 2);
        const auto label = add_fit(d,
                                   fit_json("quadratic, " + where, "Theta = Theta_c + alpha Omega^2 (Omega in rpm)",
                                            {"Theta_c_deg", "alpha_deg_per_rpm2"}, fr, points),
                                   "quadratic fit of \"" + s.name + "\"");
        if (!label) continue;
        d.series.push_back(curve("fit: Theta_c + alpha Omega^2, " + where + *label, "fit", x0, x1, lighter(s.colour),
                                 [&](double x) { return quadratic_model(x, fr.value); }));
    }
    std::set<double> radii;
    for (auto i : in.finished) radii.insert(in.plan.points[i].scene.drum.radius_m);
    if (radii.size() == 1) {
        const double r = *radii.begin();
        d.series.push_back(curve("theory: Zik et al., the paper's c and mu, R = " + fmt(100 * r) + " cm", "theory",
                                 std::min(x0, 0.0), x1, kTheory,
                                 [&](double x) { return zik_theta_deg(rpm_to_rad_s(x), r); }));
    } else {
        d.notes.push_back("Zik theory not drawn: its points have " + std::to_string(radii.size()) + " drum radii");
    }
}

void paper(const FigureInput&, FigureData& d, const std::vector<FigureSeries>& measured, double, double) {
    add_paper(d, "fig_fit",
              {{"simulation", "paper: simulation (fig. fit)"}, {"experiment_MRI", "paper: MRI experiment (fig. fit)"}});
    add_paper(d, "fig_mri", {{"nonMRI_endcap", "paper: experiment, end cap (fig. mri)"}}, 1.0, 2);
    compare_with_paper(d, {{"simulation: middle", "paper: simulation (fig. fit)"},
                           {"simulation: middle", "paper: MRI experiment (fig. fit)"},
                           {"simulation: end caps", "paper: experiment, end cap (fig. mri)"}});
    add_rajchenbach_fits(d, measured);
    const double none = NAN;
    compare_paper_fits(
        d, {{"quadratic, middle",
             "fig_fit",
             {"simulation"},
             {"Theta_c_deg", "alpha_deg_per_rpm2"},
             {none, none},
             "the paper's simulated middle angles (fig. fit), refitted"},
            {"Rajchenbach, end caps",
             "fig_mustard",
             {"yellow_2.5mm"},
             {"a_deg", "m"},
             {none, 0.87},
             "the paper's experimental 2.5 mm end caps (fig. mustard), refitted as its text did; it fitted no "
             "simulated end caps"},
            {kRajchenbachFree,
             "fig_mustard",
             {"yellow_2.5mm"},
             {"Theta_c_deg", "a_deg", "m"},
             {34.1, none, none},
             "the paper's experimental 2.5 mm end caps (fig. mustard), refitted with Theta_c free and their error "
             "bars; the paper chose Theta_c = 34.1 deg (its text) and gave m = 0.87 for it"}});
}

void draw(const FigureInput& in, FigureData& d) { draw_curves(in, d, {theta_series, fits, paper}); }

}  // namespace

const FigureKind& theta_omega_kind() {
    static const FigureKind kind = [] {
        FigureKind k;
        k.name = "theta_omega";
        k.x = "drum.omega_rpm";
        k.x_title = "Omega (rpm)";
        k.y_title = "Theta, dynamic angle of repose (deg)";
        k.title = "Dynamic angle of repose against rotation speed";
        k.x_of = [](const PlannedPoint& p) { return p.scene.drum.omega_rpm; };
        k.draw = draw;
        return k;
    }();
    return kind;
}

}  // namespace repose
