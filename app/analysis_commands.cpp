// `repose measure`, `repose fit`, `repose theory`: the analysis on saved data, through
// run/measure_saved_run, analysis/profile_csv and analysis/theory; here only where the
// results go.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "analysis/anchored_profile_fit.hpp"
#include "analysis/angle_meter.hpp"
#include "analysis/profile_csv.hpp"
#include "analysis/profile_fit.hpp"
#include "analysis/theory.hpp"
#include "commands.hpp"
#include "io/atomic_file.hpp"
#include "run/measure_saved_run.hpp"

namespace fs = std::filesystem;

namespace repose {

int measure_command(const MeasureOptions& o) {
    nlohmann::json r;
    try {
        r = measure_saved_run({o.path, o.slice_width_m, o.chord_fraction, o.window});
    } catch (const std::exception& e) {  // a run or snapshot that cannot be measured: bad input (exit 2)
        std::fprintf(stderr, "repose: error: %s\n", e.what());
        return 2;
    }
    if (o.out_dir.empty()) {
        std::printf("%s\n", r.dump(2).c_str());
        return 0;
    }
    std::error_code ec;
    fs::create_directories(o.out_dir, ec);
    if (ec) throw std::runtime_error("--out " + o.out_dir + ": cannot create the directory (" + ec.message() + ")");
    write_file_atomic(o.out_dir + "/theta_profile.csv", AngleMeter::profile_csv(r));
    write_file_atomic(o.out_dir + "/angles.json", r.dump(2) + "\n");
    if (r.contains("window"))
        std::fprintf(stderr, "repose: wrote %s/angles.json and theta_profile.csv (%zu of %zu snapshots)\n",
                     o.out_dir.c_str(), r["window"]["snapshots"].get<std::size_t>(),
                     r["window"]["of_snapshots"].get<std::size_t>());
    return 0;
}

int fit_command(const FitOptions& o) {
    if (std::isfinite(o.theta_inf_deg)) {
        const AnchoredProfileFit a = fit_profile_anchored(read_profile_csv(o.csv_path, o.length_m), o.length_m,
                                                          o.theta_inf_deg, o.theta_inf_err_deg);
        nlohmann::json j = anchored_profile_fit_json(a);
        j["length_m"] = o.length_m;
        std::printf("%s\n", j.dump(2).c_str());
        return a.ok ? 0 : 3;
    }
    const ProfileFit f = fit_profile(read_profile_csv(o.csv_path, o.length_m), o.length_m);
    nlohmann::json j = profile_fit_json(f);
    j["length_m"] = o.length_m;
    std::printf("%s\n", j.dump(2).c_str());
    return f.ok ? 0 : 3;
}

int theory_command(const TheoryOptions& o) {
    const double omega = rpm_to_rad_s(o.omega_rpm);
    if (o.profile) {
        std::printf("x_m,y_m\n");
        for (auto [x, y] : zik_surface(omega, o.radius_m, o.c_s_m2, o.mu)) std::printf("%.6g,%.6g\n", x, y);
    } else {
        std::printf("%.4f\n", zik_theta_deg(omega, o.radius_m, o.c_s_m2, o.mu));
    }
    return 0;
}

}  // namespace repose
