#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "commands.hpp"
#include "describe.hpp"
#include "analysis/angle_meter.hpp"
#include "engine/engine.hpp"
#include "engine/json_reader.hpp"
#include "engine/run_phases.hpp"
#include "engine/scene_json.hpp"
#include "io/atomic_file.hpp"
#include "io/snapshot_vtp.hpp"
#include "io/snapshot_writer.hpp"
#include "render/render_observer.hpp"
#include "version.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

std::vector<InitialGrain> load_bed(const Scene& scene) {
    Snapshot bed;
    try {
        bed = read_snapshot_vtp(scene.fill.from_bed);
    } catch (const std::exception& e) {
        throw ConfigError(std::string("fill.from_bed = \"") + scene.fill.from_bed + "\": " + e.what());
    }
    auto close = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); };
    if (!close(bed.drum_radius_m, scene.drum.radius_m) || !close(bed.drum_length_m, scene.drum.length_m))
        throw ConfigError("fill.from_bed = \"" + scene.fill.from_bed + "\": the bed was settled in a drum of R = " +
                          std::to_string(bed.drum_radius_m) + " m, L = " + std::to_string(bed.drum_length_m) +
                          " m; expected the scene's drum (R = " + std::to_string(scene.drum.radius_m) +
                          " m, L = " + std::to_string(scene.drum.length_m) + " m)");
    std::vector<InitialGrain> grains(bed.size());
    for (std::size_t i = 0; i < bed.size(); ++i)
        grains[i] = {bed.id[i], bed.position_m[i], bed.velocity_m_s[i], bed.diameter_m[i]};
    return grains;
}

// Refuses to mix two runs in one directory; removes a stale result.json so that an
// interrupted rerun never looks complete.
void prepare_out_dir(const std::string& dir, const std::string& hash, bool force) {
    const fs::path result = fs::path(dir) / "result.json";
    if (fs::exists(result)) {
        std::string old_hash;
        try {
            std::ifstream in(result);
            auto j = nlohmann::json::parse(in);
            old_hash = j.value("scene_hash", "");
        } catch (...) {
        }
        if (old_hash != hash && !force)
            throw std::runtime_error("--out " + dir + " holds the results of another scene (scene_hash " + old_hash +
                                     "); choose another directory or pass --force");
        fs::remove(result);
    }
    std::error_code ec;
    fs::create_directories(fs::path(dir) / "snapshots", ec);
    if (ec) throw std::runtime_error("--out " + dir + ": cannot create the directory (" + ec.message() + ")");
    if (::access(dir.c_str(), W_OK) != 0) throw std::runtime_error("--out " + dir + ": directory is not writable");
    // Old snapshots of an earlier run of this scene would mix with the new ones.
    for (const auto& entry : fs::directory_iterator(fs::path(dir) / "snapshots"))
        if (entry.path().extension() == ".vtp") fs::remove(entry.path());
    if (fs::is_directory(fs::path(dir) / "renders"))
        for (const auto& entry : fs::directory_iterator(fs::path(dir) / "renders"))
            if (entry.path().extension() == ".png" || entry.path().extension() == ".mp4") fs::remove(entry.path());
}

void progress_line(const Progress& p) {
    int eta = int(p.eta_s + 0.5);
    std::fprintf(stderr, "\r\033[K[%s] %.3f / %.3f s simulated, %.0f steps/s, ETA %d:%02d", p.phase, p.phase_time_s,
                 p.phase_duration_s, p.steps_per_second, eta / 60, eta % 60);
    std::fflush(stderr);
}

}  // namespace

int run_command(const RunOptions& options) {
    Scene scene;
    std::unique_ptr<Engine> engine;
    try {
        scene = load_scene_file(options.scene_path, options.overrides);
        if (!scene.fill.from_bed.empty()) {
            auto bed = load_bed(scene);
            scene.phases.settle_max_s = 0.0;  // the bed is settled already
            engine = std::make_unique<Engine>(scene, &bed);
        } else {
            engine = std::make_unique<Engine>(scene);
        }
    } catch (const ConfigError& e) {
        std::string what = e.what();
        if (what.rfind(options.scene_path, 0) != 0) what = options.scene_path + ": " + what;
        std::fprintf(stderr, "repose: scene error: %s\n", what.c_str());
        return 2;
    }
    const std::string hash = scene_hash(engine->scene());
    prepare_out_dir(options.out_dir, hash, options.force);
    if (!options.quiet) print_constants(*engine, stderr);

    SnapshotWriter writer(options.out_dir);
    const AnalysisSpec& an = engine->scene().analysis;
    const AngleMeterSpec meter_spec{an.slice_width_m, {an.column_width_m, an.chord_fraction, an.s_shape_threshold_deg}};
    AngleMeter meter(meter_spec);
    std::vector<SnapshotObserver*> observers;
    if (engine->scene().output.snapshots) observers.push_back(&writer);
    if (an.enabled) observers.push_back(&meter);
    std::unique_ptr<RenderObserver> renderer;
    if (!engine->scene().output.renders.empty()) {
        renderer = std::make_unique<RenderObserver>(render_jobs(engine->scene().output.renders, engine->scene().name),
                                                    options.out_dir, meter_spec);
        observers.push_back(renderer.get());
    }
    const bool show_progress = !options.quiet && ::isatty(STDERR_FILENO);
    std::function<void(const Progress&)> progress;
    if (show_progress) progress = progress_line;

    RunReport report = run_phases(*engine, observers, progress);
    if (show_progress) std::fprintf(stderr, "\r\033[K");

    nlohmann::json outputs = {{"snapshots", writer.count()}};
    if (writer.count()) outputs["snapshot_index"] = "snapshots.pvd";
    nlohmann::json render_cost = nullptr;
    if (renderer) {
        nlohmann::json r = renderer->outputs();
        outputs["renders"] = r["renders"];
        render_cost = {{"render_seconds", r["render_seconds"]}, {"engine_wait_seconds", r["engine_wait_seconds"]}};
    }
    if (report.settle_ran && engine->scene().output.settled_bed) {
        write_snapshot_vtp(report.settled_bed, options.out_dir + "/settled_bed.vtp");
        outputs["settled_bed"] = "settled_bed.vtp";
    }

    nlohmann::json derived = derived_json(*engine);
    derived["fill_level"] = report.fill_level;
    derived["settled"] = report.settle_ran ? nlohmann::json(report.settled) : nlohmann::json(nullptr);
    derived["settle_rms_speed_m_s"] = report.settle_rms_speed_m_s;

    nlohmann::json wall = nlohmann::json::object(), steps = nlohmann::json::object();
    for (const auto& p : report.phases) {
        wall[p.name] = p.wall_seconds;
        steps[p.name] = p.steps;
    }
    nlohmann::json result = {
        {"repose_version", REPOSE_VERSION},
        {"git_revision", REPOSE_GIT_REVISION},
        {"scene_hash", hash},
        {"scene", scene_to_json(engine->scene())},
        {"derived", derived},
        {"observed",
         {{"max_overlap_pair_fraction", engine->max_pair_overlap()},
          {"max_overlap_wall_fraction", engine->max_wall_overlap()},
          {"simulated_s", engine->time_s()},
          {"steps", engine->steps()}}},
        {"outputs", outputs},
        // Everything that depends on the machine's speed lives here, apart from the physics.
        {"cost",
         {{"wall_seconds", wall},
          {"steps", steps},
          {"particle_steps_per_second", report.particle_steps_per_second},
          {"neighbour_rebuilds", engine->neighbour_rebuilds()},
          {"rendering", render_cost}}},
    };
    if (an.enabled) {
        nlohmann::json angles = meter.results();
        for (auto it = angles.begin(); it != angles.end(); ++it) result[it.key()] = it.value();
        write_file_atomic(options.out_dir + "/theta_profile.csv", AngleMeter::profile_csv(angles));
        result["outputs"]["theta_profile_csv"] = "theta_profile.csv";
    }
    write_file_atomic(options.out_dir + "/result.json", result.dump(2) + "\n");

    if (!options.quiet) {
        std::fprintf(stderr, "repose: fill level %.3f%s; %zu snapshots; %.3g particle-steps/s; max overlap %.3g %% (pairs), %.3g %% (walls)\n",
                     report.fill_level, report.settle_ran && !report.settled ? " (settle hit settle_max_s before rest)" : "",
                     writer.count(), report.particle_steps_per_second, 100 * engine->max_pair_overlap(),
                     100 * engine->max_wall_overlap());
        if (an.enabled && result.contains("theta_middle_deg")) {
            auto show = [](const nlohmann::json& e) {
                char buf[64];
                if (e["value"].is_null()) return std::string("n/a");
                std::snprintf(buf, sizeof buf, "%.2f +- %.2f deg", e["value"].get<double>(),
                              e["err"].is_null() ? 0.0 : e["err"].get<double>());
                return std::string(buf);
            };
            std::fprintf(stderr, "repose: Theta end caps %s, middle %s, regime %s\n",
                         show(result["theta_endcap_deg"]).c_str(), show(result["theta_middle_deg"]).c_str(),
                         result["regime"].get<std::string>().c_str());
        }
        std::fprintf(stderr, "repose: wrote %s/result.json\n", options.out_dir.c_str());
    }
    return 0;
}

}  // namespace repose
