// `repose run`: a scene (or a checkpoint, with --resume) through the phases, with the
// observers, checkpoints, signals and the watchdog; result.json last.
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "commands.hpp"
#include "describe.hpp"
#include "preset_report.hpp"
#include "analysis/angle_meter.hpp"
#include "analysis/window_meter.hpp"
#include "engine/engine.hpp"
#include "engine/json_reader.hpp"
#include "engine/run_phases.hpp"
#include "engine/scene_json.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "report/run_result.hpp"
#include "engine/run_estimate.hpp"
#include "io/out_dir_guard.hpp"
#include "io/snapshot_vtp.hpp"
#include "io/snapshot_writer.hpp"
#include "render/render_observer.hpp"
#include "version.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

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

// --resume DIR --measure-rev N: the checkpoint's scene with a measurement N revolutions
// long. Only phases.measure_rev and the windows change, nothing the engine steps by, so the
// run goes on along the same trajectory and ends where a run of the amended scene from the
// start would have ended. A window that reached past N now ends with the run; one that would
// start after it is dropped (with its saved state). Returns what changed, in words.
std::vector<std::string> amend_measure_rev(nlohmann::json& document, nlohmann::json& saved_observers,
                                           const Scene& scene, const RunCursor& cursor, double time_s,
                                           double measure_rev, const std::string& dir) {
    char buf[400];
    const double rev = revolution_s(scene.drum.omega_rpm);
    const double measured_rev = cursor.phase == RunCursor::measure ? (time_s - cursor.phase_start_s) / rev : 0.0;
    std::snprintf(buf, sizeof buf, " --measure-rev %g", measure_rev);
    const std::string key = "--resume " + dir + buf;
    if (measured_rev > measure_rev * (1 + 1e-9)) {
        std::snprintf(buf, sizeof buf, ": the run has measured %.6g revolutions already; expected at least that",
                      measured_rev);
        throw ConfigError(key + buf);
    }
    std::vector<std::string> changes;
    std::snprintf(buf, sizeof buf, "phases.measure_rev %g -> %g (resumed at %.6g revolutions of measurement)",
                  scene.phases.measure_rev, measure_rev, measured_rev);
    changes.push_back(buf);
    if (!document.contains("phases") || !document["phases"].is_object()) document["phases"] = nlohmann::json::object();
    document["phases"]["measure_rev"] = measure_rev;
    const auto& windows = scene.analysis.windows;
    for (std::size_t k = windows.size(); k-- > 0;) {
        const AnalysisWindow& w = windows[k];
        nlohmann::json& list = document["analysis"]["windows"];
        if (w.skip_rev >= measure_rev * (1 - 1e-9)) {
            list.erase(k);
            if (saved_observers.contains("windows") && saved_observers["windows"].size() > k)
                saved_observers["windows"].erase(k);
            std::snprintf(buf, sizeof buf, "window %s dropped: it starts after %g revolutions of measurement",
                          w.name.c_str(), w.skip_rev);
            changes.push_back(buf);
        } else if (w.window_rev > 0 && w.skip_rev + w.window_rev > measure_rev * (1 + 1e-9)) {
            // To 12 digits, as a config would write it (4 - 1 is 3, 0.06 - 0.04 is 0.02).
            std::snprintf(buf, sizeof buf, "%.12g", measure_rev - w.skip_rev);
            const double window_rev = std::strtod(buf, nullptr);
            list[k]["window_rev"] = window_rev;
            std::snprintf(buf, sizeof buf, "window %s: window_rev %g -> %g (it ends with the measurement)",
                          w.name.c_str(), w.window_rev, window_rev);
            changes.push_back(buf);
        }
    }
    return changes;
}

std::string checkpoint_path(const std::string& dir) { return (fs::path(dir) / "checkpoint" / "state.ckpt").string(); }

// "h:mm:ss" (or "m:ss" under an hour): a paper-scale phase runs for hours.
std::string duration_text(double seconds) {
    const long t = long(seconds + 0.5);
    char buf[48];
    if (t >= 3600)
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    else
        std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
    return buf;
}

std::string progress_text(const Progress& p) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "[%s] %.4g / %.4g s simulated (%.1f %%), %.0f steps/s, phase ETA %s", p.phase,
                  p.phase_time_s, p.phase_duration_s,
                  p.phase_duration_s > 0 ? 100 * p.phase_time_s / p.phase_duration_s : 0.0, p.steps_per_second,
                  duration_text(p.eta_s).c_str());
    return buf;
}

void progress_line(const Progress& p) {
    std::fprintf(stderr, "\r\033[K%s", progress_text(p).c_str());
    std::fflush(stderr);
}

// Without a terminal (a log file, a batch job): a plain line every `every_minutes` instead.
std::function<void(const Progress&)> progress_log(double every_minutes) {
    using Clock = std::chrono::steady_clock;
    return [every_minutes, last = Clock::now()](const Progress& p) mutable {
        if (std::chrono::duration<double>(Clock::now() - last).count() < 60.0 * every_minutes) return;
        last = Clock::now();
        std::fprintf(stderr, "repose: %s\n", progress_text(p).c_str());
        std::fflush(stderr);
    };
}

const char* phase_name(int phase) {
    static const char* names[] = {"settle", "transient", "measure", "done"};
    return names[std::clamp(phase, 0, 3)];
}

}  // namespace

int run_command(const RunOptions& options) {
    const bool resume = !options.resume_dir.empty();
    const std::string dir = resume ? options.resume_dir : options.out_dir;
    nlohmann::json document;
    Scene scene;
    std::unique_ptr<Engine> engine;
    RunCursor cursor;
    nlohmann::json resume_observers;                      // the meters' state a checkpoint carries
    nlohmann::json amendments = nlohmann::json::array();  // what resumes changed in the scene (--measure-rev), in words
    std::size_t amendments_carried = 0;                   // of those, made by earlier resumes
    // The thread counts the run's sessions used, from the step each began: the sum of forces
    // is bit-identical for one count, so a run resumed with another matches neither.
    nlohmann::json threads_history = nlohmann::json::array();
    const std::string source = resume ? checkpoint_path(dir) : options.scene_path;
    try {
        if (resume) {
            Checkpoint ck;
            if (!fs::exists(checkpoint_path(dir)) && fs::exists(fs::path(dir) / "result.json"))
                throw ConfigError("--resume " + dir +
                                  ": the run there is complete (result.json); there is nothing to resume. "
                                  "To run it again, use repose run SCENE --out " +
                                  dir + " --force");
            try {
                ck = read_checkpoint(checkpoint_path(dir));
            } catch (const std::exception& e) {
                throw ConfigError(std::string("--resume ") + dir + ": " + e.what());
            }
            document = ck.header.at("scene");
            auto resumed_scene = [](const nlohmann::json& doc) {
                Scene s = parse_scene(doc);
                if (!s.fill.from_bed.empty()) s.phases.settle_max_s = 0.0;
                return s;
            };
            scene = resumed_scene(document);
            const Grains& g = ck.engine.grains;
            check_saved_grains(g, scene);
            std::vector<InitialGrain> grains(g.size());
            for (std::size_t i = 0; i < g.size(); ++i)
                grains[i] = {g.id[i], g.position[i], g.velocity[i], 2.0 * g.radius[i]};
            engine = std::make_unique<Engine>(scene, &grains);
            if (scene_hash(engine->scene()) != ck.header.value("scene_hash", ""))
                throw ConfigError("--resume " + dir +
                                  ": the checkpoint's scene resolves differently in this build of repose "
                                  "(scene_hash " +
                                  scene_hash(engine->scene()) + ", checkpoint " + ck.header.value("scene_hash", "") +
                                  ")");
            check_saved_state(ck.engine, *engine);
            engine->restore(ck.engine);
            cursor = cursor_from_json(ck.header.at("cursor"));
            check_cursor(cursor, *engine);
            threads_history = ck.header.value("threads_history", nlohmann::json::array());
            resume_observers = ck.header.value("observers", nlohmann::json::object());
            amendments = ck.header.value("amendments", nlohmann::json::array());
            amendments_carried = amendments.size();
            if (options.measure_rev > 0) {
                for (const auto& change : amend_measure_rev(document, resume_observers, engine->scene(), cursor,
                                                            engine->time_s(), options.measure_rev, dir))
                    amendments.push_back(change);
                scene = resumed_scene(document);
                engine = std::make_unique<Engine>(scene, &grains);
                engine->restore(ck.engine);
            }
        } else {
            document = load_scene_document(options.scene_path, options.overrides);
            scene = parse_scene(document);
            // Before anything is allocated: a drum of 1e30 m would fill until memory runs out.
            const RunEstimate estimate = estimate_run(scene);
            check_run_limits(scene, estimate, options.unlimited);
            if (!options.quiet) std::fprintf(stderr, "repose: %s\n", estimate_text(scene, estimate).c_str());
            if (!scene.fill.from_bed.empty()) {
                auto bed = load_bed(scene);
                scene.phases.settle_max_s = 0.0;  // the bed is settled already
                engine = std::make_unique<Engine>(scene, &bed);
            } else {
                engine = std::make_unique<Engine>(scene);
            }
        }
    } catch (const ConfigError& e) {
        std::string what = e.what();
        if (what.rfind(source, 0) != 0 && what.rfind("--resume", 0) != 0) what = source + ": " + what;
        std::fprintf(stderr, "repose: %s: %s\n", resume ? "error" : "scene error", what.c_str());
        return 2;
    } catch (const std::exception& e) {
        if (resume)
            std::fprintf(stderr, "repose: error: --resume %s: %s\n", dir.c_str(), e.what());
        else
            std::fprintf(stderr, "repose: error: %s: %s\n", options.scene_path.c_str(), e.what());
        return 2;
    }
    engine->set_threads(options.threads);
    if (threads_history.empty() || threads_history.back().value("threads", 0) != options.threads) {
        if (resume && !threads_history.empty() && !options.quiet)
            std::fprintf(stderr,
                         "repose: warning: resuming with --threads %d where the run had %d: the result will not be "
                         "bit-identical "
                         "to an uninterrupted run with either count (cost.threads_history records it)\n",
                         options.threads, threads_history.back().value("threads", 0));
        threads_history.push_back({{"threads", options.threads}, {"from_step", engine->steps()}});
    }
    const Scene& sc = engine->scene();
    const std::string hash = scene_hash(sc);
    const OutDirCleanup cleanup = prepare_out_dir(dir, resume ? std::string() : options.scene_path, hash, options.force,
                                                  resume, cursor.report.snapshots);
    if (!cleanup.removed.empty() && !options.quiet) {
        std::string list;
        for (std::size_t k = 0; k < cleanup.removed.size() && k < 4; ++k) list += (k ? ", " : "") + cleanup.removed[k];
        std::fprintf(stderr, "repose: removed %zu file(s) of an earlier run in %s (%s%s)\n", cleanup.removed.size(),
                     dir.c_str(), list.c_str(), cleanup.removed.size() > 4 ? ", ..." : "");
    }
    const nlohmann::json preset = preset_json(sc), model = model_json(sc);
    if (!options.quiet) {
        print_constants(*engine, stderr);
        print_preset_and_model(preset, model, stderr);
    }
    if (resume && !options.quiet) {
        // Only this resume's changes: earlier ones were printed when they were made.
        for (std::size_t i = amendments_carried; i < amendments.size(); ++i)
            std::fprintf(stderr, "repose: resumed with %s\n", amendments[i].get<std::string>().c_str());
        std::fprintf(stderr, "repose: resuming at step %llu (t = %.6g s, %s phase, %zu snapshots so far)\n",
                     static_cast<unsigned long long>(engine->steps()), engine->time_s(), phase_name(cursor.phase),
                     cursor.report.snapshots);
    }

    // A checkpoint carries the meters' state; only the renderer rebuilds its state (its
    // video frames) from the snapshots published so far, so a scene with renders and
    // checkpoints but no snapshots of its own keeps them in checkpoint/ until the run ends.
    const bool checkpoints = options.checkpoint_every_steps > 0 || options.checkpoint_every_minutes > 0;
    const AnalysisSpec& an = sc.analysis;
    const nlohmann::json saved = resume ? resume_observers : nlohmann::json::object();
    const bool legacy_replay = resume && an.enabled && !saved.contains("angle_meter");
    const bool keep_snapshots = sc.output.snapshots || (checkpoints && (!sc.output.renders.empty() || legacy_replay));
    const std::string snapshot_dir = sc.output.snapshots ? dir : dir + "/checkpoint";
    if (keep_snapshots) fs::create_directories(fs::path(snapshot_dir) / "snapshots");
    SnapshotWriter writer(snapshot_dir);
    AngleMeterSpec meter_spec{an.slice_width_m, {an.column_width_m, an.chord_fraction, an.s_shape_threshold_deg}};
    meter_spec.mirror = sc.drum.mirror_axis;
    AngleMeter meter(meter_spec);
    std::vector<std::unique_ptr<WindowMeter>> windows;
    for (const auto& w : an.windows) {
        AngleMeterSpec spec = meter_spec;
        if (w.slice_width_m > 0) spec.slice_width_m = w.slice_width_m;
        windows.push_back(std::make_unique<WindowMeter>(w.name, RevolutionWindow{w.skip_rev, w.window_rev}, spec,
                                                        revolution_s(sc.drum.omega_rpm),
                                                        sc.output.snapshot_interval_s));
    }
    std::unique_ptr<RenderObserver> renderer;
    if (!sc.output.renders.empty())
        renderer = std::make_unique<RenderObserver>(render_jobs(sc.output.renders, sc.name), dir, meter_spec);
    std::vector<SnapshotObserver*> meters;
    if (an.enabled) {
        meters.push_back(&meter);
        for (auto& w : windows) meters.push_back(w.get());
    }
    // Observers that rebuild their state from saved snapshots on resume: the renderer, and
    // the meters of a checkpoint written before checkpoints carried them.
    std::vector<SnapshotObserver*> replay;
    if (resume && an.enabled) {
        if (!legacy_replay) {
            try {
                meter.restore(saved["angle_meter"]);
                const auto& w_saved = saved.value("windows", nlohmann::json::array());
                if (w_saved.size() != windows.size()) throw std::runtime_error("it saved another number of windows");
                for (std::size_t k = 0; k < windows.size(); ++k) windows[k]->restore(w_saved[k]);
            } catch (const std::exception& e) {
                std::fprintf(stderr, "repose: error: --resume %s: the checkpoint's measurements: %s\n", dir.c_str(),
                             e.what());
                return 2;
            }
        } else {
            replay = meters;
        }
    }
    if (renderer) replay.push_back(renderer.get());
    std::vector<SnapshotObserver*> observers = meters;
    if (renderer) observers.push_back(renderer.get());
    if (keep_snapshots) observers.insert(observers.begin(), &writer);
    for (std::size_t k = 0; resume && keep_snapshots && k < cursor.report.snapshots; ++k) {
        const std::string file = snapshot_dir + "/" + SnapshotWriter::file_name(k);
        if (replay.empty()) {  // only the writer's index needs the time
            writer.adopt(read_snapshot_vtp(file).time_s);
            continue;
        }
        const Snapshot s = read_snapshot_vtp(file);
        writer.adopt(s.time_s);
        for (auto* o : replay) o->on_snapshot(s);
    }
    if (resume && !replay.empty() && !keep_snapshots) {
        std::fprintf(
            stderr,
            "repose: error: --resume %s: the checkpoint needs its snapshots replayed, and this run keeps none\n",
            dir.c_str());
        return 2;
    }

    RunHooks hooks;
    const bool tty_progress = !options.quiet && ::isatty(STDERR_FILENO);
    if (tty_progress)
        hooks.progress = progress_line;
    else if (!options.quiet)
        hooks.progress = progress_log(options.progress_every_minutes);
    hooks.on_settled = [&](const Snapshot& bed) {
        if (sc.output.settled_bed) write_snapshot_vtp(bed, dir + "/settled_bed.vtp");
    };
    using Clock = std::chrono::steady_clock;
    auto last_checkpoint = Clock::now();
    std::uint64_t last_checkpoint_step = resume ? engine->steps() : ~0ull;
    std::string last_good;  // "step N, t = ..." of the newest checkpoint
    auto write_state = [&](const RunCursor& c) {
        engine->check_finite();  // never replace a good checkpoint with a broken state
        nlohmann::json header = {{"format", "repose checkpoint"},
                                 {"repose_version", REPOSE_VERSION},
                                 {"git_revision", REPOSE_GIT_REVISION},
                                 {"scene_hash", hash},
                                 {"scene", document},
                                 {"cursor", cursor_to_json(c)},
                                 {"step", engine->steps()},
                                 {"time_s", engine->time_s()}};
        if (!amendments.empty()) header["amendments"] = amendments;
        header["threads_history"] = threads_history;
        if (an.enabled) {
            nlohmann::json w_state = nlohmann::json::array();
            for (const auto& w : windows) w_state.push_back(w->state());
            header["observers"] = {{"angle_meter", meter.state()}, {"windows", w_state}};
        }
        fs::create_directories(fs::path(dir) / "checkpoint");
        write_checkpoint(checkpoint_path(dir), header, engine->state());
        last_checkpoint = Clock::now();
        last_checkpoint_step = engine->steps();
        char buf[96];
        std::snprintf(buf, sizeof buf, "step %llu, t = %.6g s", static_cast<unsigned long long>(engine->steps()),
                      engine->time_s());
        last_good = buf;
    };
    hooks.at_boundary = [&](const RunCursor& c) {
        const bool stop = g_stop_signal != 0;
        bool due = stop;
        const std::uint64_t step = engine->steps();
        if (!due && options.checkpoint_every_steps > 0 && step % std::uint64_t(options.checkpoint_every_steps) == 0)
            due = true;
        if (!due && options.checkpoint_every_minutes > 0 && (step & 63) == 0 &&
            std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >=
                60.0 * options.checkpoint_every_minutes)
            due = true;
        if (due && step != last_checkpoint_step) write_state(c);
        return stop;
    };
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);

    RunReport report;
    try {
        report = run_phases(*engine, observers, hooks, cursor);
    } catch (const SimulationError& e) {
        if (tty_progress) std::fprintf(stderr, "\r\033[K");
        std::fprintf(stderr, "repose: simulation stopped: %s\n", e.what());
        if (!last_good.empty())
            std::fprintf(stderr, "repose: the last good checkpoint (%s) is %s\n", last_good.c_str(),
                         checkpoint_path(dir).c_str());
        else if (fs::exists(checkpoint_path(dir)))
            std::fprintf(stderr, "repose: the last good checkpoint is %s (from before this session)\n",
                         checkpoint_path(dir).c_str());
        return 3;
    }
    if (tty_progress) std::fprintf(stderr, "\r\033[K");
    if (report.interrupted) {
        const int sig = g_stop_signal;
        std::fprintf(stderr,
                     "repose: stopped by %s at step %llu (t = %.6g s, %s phase); checkpoint %s\n"
                     "repose: continue with: repose run --resume %s\n",
                     sig == SIGTERM ? "SIGTERM" : "SIGINT", static_cast<unsigned long long>(engine->steps()),
                     engine->time_s(), phase_name(cursor.phase), checkpoint_path(dir).c_str(), dir.c_str());
        return 128 + sig;
    }

    nlohmann::json outputs = {{"snapshots", sc.output.snapshots ? writer.count() : 0}};
    if (sc.output.snapshots && writer.count()) outputs["snapshot_index"] = "snapshots.pvd";
    nlohmann::json render_cost = nullptr;
    if (renderer) {
        nlohmann::json r = renderer->outputs();
        outputs["renders"] = r["renders"];
        render_cost = {{"render_seconds", r["render_seconds"]}, {"engine_wait_seconds", r["engine_wait_seconds"]}};
    }
    if (report.settle_ran && sc.output.settled_bed && fs::exists(dir + "/settled_bed.vtp"))
        outputs["settled_bed"] = "settled_bed.vtp";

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
        {"result_version", kResultVersion},  // report/run_result.hpp reads it
        {"repose_version", REPOSE_VERSION},
        {"git_revision", REPOSE_GIT_REVISION},
        {"scene_hash", hash},
        {"scene", scene_to_json(sc)},
        {"preset", preset},
        {"model", model},
        {"derived", derived},
        {"observed",
         {{"max_overlap_pair_fraction", engine->max_pair_overlap()},
          {"max_overlap_wall_fraction", engine->max_wall_overlap()},
          {"simulated_s", engine->time_s()},
          {"steps", engine->steps()}}},
        {"outputs", outputs},
        // Everything that depends on the machine's speed (or on how the run was split into
        // sessions) lives here, apart from the physics.
        {"cost",
         {{"wall_seconds", wall},
          {"steps", steps},
          {"particle_steps_per_second", report.particle_steps_per_second},
          {"neighbour_rebuilds", engine->neighbour_rebuilds()},
          {"resumed", resume},
          {"threads", options.threads},
          {"omp_wait_policy", std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "libgomp default"},
          {"rendering", render_cost}}},
    };
    if (!amendments.empty()) result["cost"]["amended_on_resume"] = amendments;
    if (threads_history.size() > 1) result["cost"]["threads_history"] = threads_history;
    auto periodic_patch = [&](nlohmann::json& angles) {
        if (!sc.drum.periodic_axis) return;  // a slab of an endless drum has no end caps to measure
        angles["theta_endcap_deg"] = nullptr;
        angles["fit"] = {{"ok", false}, {"zeta_note", "a periodic axis has no end caps: no end-cap profile to fit"}};
        angles["warnings"].push_back("periodic axis: theta_endcap_deg and the profile fit do not apply");
    };
    bool measured_no_angle = false;
    if (an.enabled) {
        nlohmann::json angles = meter.results();
        periodic_patch(angles);
        // No angle at all (no snapshot measured, or none had a surface): no regime either, and
        // the run says so with its exit status (5) rather than a label that reads like a result.
        auto has_value = [](const nlohmann::json& e) {
            return e.is_object() && e.contains("value") && e["value"].is_number();
        };
        if (!has_value(angles.value("theta_middle_deg", nlohmann::json())) &&
            !has_value(angles.value("theta_endcap_deg", nlohmann::json()))) {
            measured_no_angle = true;
            angles["regime"] = nullptr;
            angles["warnings"].push_back("no angle was measured: the run has no regime and exits with status 5");
        }
        for (auto it = angles.begin(); it != angles.end(); ++it) result[it.key()] = it.value();
        write_file_atomic(dir + "/theta_profile.csv", AngleMeter::profile_csv(angles));
        result["outputs"]["theta_profile_csv"] = "theta_profile.csv";
    }
    if (an.enabled && !windows.empty()) {
        fs::create_directories(fs::path(dir) / "windows");
        nlohmann::json names = nlohmann::json::array();
        for (const auto& w : windows) {
            nlohmann::json r = w->results(engine->size());
            periodic_patch(r);
            r["scene"] = result["scene"];
            r["scene_hash"] = hash;
            write_file_atomic(dir + "/windows/" + w->name() + ".json", r.dump(2) + "\n");
            names.push_back("windows/" + w->name() + ".json");
        }
        result["outputs"]["windows"] = names;
    }
    write_file_atomic(dir + "/result.json", result.dump(2) + "\n");
    std::error_code ec;
    fs::remove_all(fs::path(dir) / "checkpoint", ec);  // a complete run needs none

    if (!options.quiet) {
        std::fprintf(stderr,
                     "repose: fill level %.3f%s; %zu snapshots; %.3g particle-steps/s; max overlap %.3g %% (pairs), "
                     "%.3g %% (walls)\n",
                     report.fill_level,
                     report.settle_ran && !report.settled ? " (settle hit settle_max_s before rest)" : "",
                     writer.count(), report.particle_steps_per_second, 100 * engine->max_pair_overlap(),
                     100 * engine->max_wall_overlap());
        if (an.enabled && result.contains("theta_middle_deg")) {
            auto show = [](const nlohmann::json& e) {
                char buf[64];
                if (e.is_null() || e["value"].is_null()) return std::string("n/a");
                std::snprintf(buf, sizeof buf, "%.2f +- %.2f deg", e["value"].get<double>(),
                              e["err"].is_null() ? 0.0 : e["err"].get<double>());
                return std::string(buf);
            };
            std::fprintf(stderr, "repose: Theta end caps %s, middle %s, regime %s\n",
                         show(result["theta_endcap_deg"]).c_str(), show(result["theta_middle_deg"]).c_str(),
                         result["regime"].is_string() ? result["regime"].get<std::string>().c_str() : "none");
        }
        std::fprintf(stderr, "repose: wrote %s/result.json\n", dir.c_str());
    }
    if (measured_no_angle) {
        std::fprintf(
            stderr, "repose: warning: no angle was measured (%s); exit status 5\n",
            result.value("snapshots", 0) == 0 ? "no snapshot was measured" : "no snapshot showed a free surface");
        return 5;
    }
    return 0;
}

}  // namespace repose
