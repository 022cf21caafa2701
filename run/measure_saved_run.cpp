// `repose measure` as library code: the angles of a saved run, from its snapshots (all or a
// window of revolutions) or, for a run that keeps none, from its checkpoint's angle meter.
#include "measure_saved_run.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "analysis/analysis_spec.hpp"
#include "analysis/angle_meter.hpp"
#include "analysis/slice_angle.hpp"
#include "analysis/window_meter.hpp"
#include "engine/units.hpp"
#include "io/checkpoint.hpp"
#include "io/run_directory.hpp"
#include "io/snapshot_vtp.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

// A run in progress that keeps no snapshots: its checkpoint carries the angle meter, and
// this is what it has measured so far (result.json's angles, were the run to end now).
nlohmann::json measure_checkpoint(const MeasureRequest& o, const std::string& checkpoint) {
    if (o.slice_width_m > 0 || o.chord_fraction > 0 || !o.window.whole())
        throw std::runtime_error(o.path +
                                 ": the run keeps no snapshots, so only its own measurement (no --slice-width-m, "
                                 "--chord-fraction, --skip-rev or --window-rev) can be read from its checkpoint");
    const Checkpoint c = read_checkpoint(checkpoint);
    if (!c.header.contains("observers") || !c.header["observers"].contains("angle_meter"))
        throw std::runtime_error(checkpoint +
                                 ": the checkpoint carries no angle meter (the run's analysis is off, or an "
                                 "older repose wrote it)");
    nlohmann::json r = AngleMeter::from_state(c.header["observers"]["angle_meter"]).results();
    r["source"] = checkpoint;
    r["in_progress"] = {{"step", c.header.value("step", 0ull)}, {"time_s", c.header.value("time_s", 0.0)}};
    r["scene"] = c.header.value("scene", nlohmann::json::object());
    return r;
}

}  // namespace

nlohmann::json measure_saved_run(const MeasureRequest& o) {
    const std::string checkpoint = o.path + "/checkpoint/state.ckpt";
    if (fs::is_directory(o.path) && fs::exists(checkpoint)) {
        bool any = false;
        if (fs::is_directory(o.path + "/snapshots"))
            for (const auto& e : fs::directory_iterator(o.path + "/snapshots"))
                any = any || e.path().extension() == ".vtp";
        if (!any) return measure_checkpoint(o, checkpoint);
    }
    const auto files = snapshot_files(o.path);
    AngleMeterSpec spec;
    // A run directory's scene says how it was measured; options override.
    const nlohmann::json scene = run_scene(o.path);
    nlohmann::json scene_analysis = scene.value("analysis", nlohmann::json::object());
    const std::string boundary = scene.value("drum", nlohmann::json::object()).value("axial_boundary", "caps");
    spec.mirror = boundary == "mirror";
    spec.periodic = boundary == "periodic";
    // Every snapshot measured must have a surface to measure: gravity across the axis.
    auto measurable = [](const std::string& file) {
        Snapshot s = read_snapshot_vtp(file);
        const std::string why = gravity_problem(s);
        if (!why.empty()) throw std::runtime_error(file + ": " + why);
        return s;
    };
    Snapshot first = measurable(files.front());
    double d_mean = 0;
    for (double d : first.diameter_m) d_mean += d / double(first.size());
    spec.slice_width_m = scene_analysis.value(
        "slice_width_m", default_slice_width_m(d_mean, first.drum_length_m, least_slices(spec.mirror, spec.periodic)));
    spec.slice.column_width_m = scene_analysis.value("column_width_m", default_column_width_m(d_mean));
    spec.slice.chord_fraction = scene_analysis.value("chord_fraction", 0.6);
    spec.slice.s_shape_threshold_deg = scene_analysis.value("s_shape_threshold_deg", 5.0);
    if (o.slice_width_m > 0) spec.slice_width_m = o.slice_width_m;
    if (o.chord_fraction > 0) spec.slice.chord_fraction = o.chord_fraction;
    if (first.size() == 0) throw std::runtime_error(files.front() + ": the snapshot has no grains");

    // A window reads every snapshot's time first (a second read of the files it keeps is
    // cheaper than holding a long run's snapshots in memory).
    std::vector<std::size_t> kept;
    if (o.window.whole()) {
        for (std::size_t i = 0; i < files.size(); ++i) kept.push_back(i);
    } else {
        std::vector<double> times;
        for (std::size_t i = 0; i < files.size(); ++i) {
            if (i == 0) {
                times.push_back(first.time_s);
                continue;
            }
            const Snapshot s = read_snapshot_vtp(files[i]);
            check_same_series(first, s, files.front(), files[i]);
            times.push_back(s.time_s);
        }
        const double period = first.omega_rad_s != 0 ? 2 * kPi / std::abs(first.omega_rad_s) : 0.0;
        try {
            kept = window_snapshots(times, period, o.window);
        } catch (const std::invalid_argument& e) {
            throw std::runtime_error("--skip-rev " + std::to_string(o.window.skip_rev) + " --window-rev " +
                                     std::to_string(o.window.length_rev) + ": " + e.what());
        }
    }
    AngleMeter meter(spec);
    Snapshot last;
    double first_time_s = 0;
    for (std::size_t i : kept) {
        last = i == 0 ? first : measurable(files[i]);
        if (i != 0) check_same_series(first, last, files.front(), files[i]);
        if (i == kept.front()) first_time_s = last.time_s;
        meter.on_snapshot(last);
    }
    nlohmann::json r = meter.results();
    r["source"] = o.path;
    // What a run that ended at the window's last snapshot would have cost (the engine counts
    // steps from the filling, settling included), so that a window is a point of a tradeoff.
    r["derived"] = {{"particles", first.size()}};
    r["observed"] = {{"steps", last.step}, {"simulated_s", last.time_s}};
    r["window"] = window_json(o.window, kept.size(), files.size(), first_time_s, last.time_s);
    if (!scene.empty()) r["scene"] = scene;
    r["analysis"] = analysis_json(spec);
    return r;
}

}  // namespace repose
