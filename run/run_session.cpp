#include "run_session.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "analysis/angle_meter.hpp"
#include "analysis/run_length.hpp"
#include "analysis/window_meter.hpp"
#include "scene/json_reader.hpp"
#include "scene/resolve_scene.hpp"
#include "scene/run_estimate.hpp"
#include "scene/scene_json.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/out_dir_guard.hpp"
#include "io/snapshot_vtp.hpp"
#include "io/snapshot_writer.hpp"
#include "render/render_observer.hpp"
#include "results/json_numbers.hpp"
#include "results/run_result.hpp"
#include "run/describe.hpp"
#include "run/preset_report.hpp"
#include "io/drum_geometry.hpp"
#include "run/thread_wait.hpp"
#include "version.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

// A scene given as a document, with the overrides applied and checked as a file's would be.
nlohmann::json scene_document_with(const RunSessionOptions& o) {
    nlohmann::json document = o.scene_document;
    const std::string where = o.scene_path.empty() ? "the scene" : o.scene_path;
    try {
        for (const auto& change : o.overrides) apply_override(document, change);
        parse_scene(document);
    } catch (const ConfigError& e) {
        throw ConfigError(where + ": " + e.what());
    }
    return document;
}

std::vector<InitialGrain> load_bed(const Scene& scene) {
    Snapshot bed;
    try {
        bed = read_snapshot_vtp(scene.fill.from_bed);
    } catch (const std::exception& e) {
        throw ConfigError(std::string("fill.from_bed = \"") + scene.fill.from_bed + "\": " + e.what());
    }
    // A bed repose wrote proves it is still what it wrote; a bed of one's own is taken as it is.
    const fs::path bed_path(scene.fill.from_bed);
    const RunManifest owner = RunManifest::read(bed_path.parent_path().empty() ? "." : bed_path.parent_path().string());
    if (owner.present() && owner.owned(bed_path.filename().string()) == RunManifest::Owned::changed)
        throw ConfigError("fill.from_bed = \"" + scene.fill.from_bed +
                          "\": the bed was changed after repose wrote it (its directory's manifest records another "
                          "content); settle it again, or copy it elsewhere to use it as a bed of your own");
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
    if (scene.phases.accuracy_driven())
        throw ConfigError(key + ": the run's length is accuracy-driven (phases.length \"accuracy\"): its measurement " +
                          "ends when its errors reach their targets, by phases.measure_max_rev at the latest; a new " +
                          "floor would change what the rules decided");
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

std::string checkpoint_file(const std::string& dir) { return (fs::path(dir) / "checkpoint" / "state.ckpt").string(); }

// A resumed scene: a bed read from a file was settled already.
Scene resumed_scene(const nlohmann::json& doc) {
    Scene s = parse_scene(doc);
    if (!s.fill.from_bed.empty()) s.phases.settle_max_s = 0.0;
    return s;
}

}  // namespace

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
    char buf[240];
    std::snprintf(buf, sizeof buf, "[%s] %.4g / %s%.4g s simulated (%.1f %%), %.0f steps/s, phase ETA %s%s", p.phase,
                  p.phase_time_s, p.at_most ? "at most " : "", p.phase_duration_s,
                  p.phase_duration_s > 0 ? 100 * p.phase_time_s / p.phase_duration_s : 0.0, p.steps_per_second,
                  p.at_most ? "at most " : "", duration_text(p.eta_s).c_str());
    return buf;
}

const char* phase_name(int phase) {
    static const char* names[] = {"settle", "transient", "measure", "done"};
    return names[std::clamp(phase, 0, 3)];
}

// The observers of one run, in the order they see each snapshot.
struct RunSession::Observers {
    std::unique_ptr<SnapshotWriter> writer;
    std::unique_ptr<AngleMeter> meter;
    std::unique_ptr<AngleMeter> transient_meter;  // an accuracy-driven run's transient (its stationarity)
    MeasureRule measure_rule;                     // and its measurement's rule
    std::vector<std::unique_ptr<WindowMeter>> windows;
    std::unique_ptr<RenderObserver> renderer;
    std::vector<SnapshotObserver*> all;
};

RunSession::RunSession(const RunSessionOptions& options) : options_(options) {
    resumed_ = !options.resume_dir.empty();
    dir_ = resumed_ ? options.resume_dir : options.out_dir;
    if (resumed_) {
        Checkpoint ck;
        if (!fs::exists(checkpoint_file(dir_)) && fs::exists(fs::path(dir_) / "result.json"))
            throw ConfigError("--resume " + dir_ +
                              ": the run there is complete (result.json); there is nothing to resume. "
                              "To run it again, use repose run SCENE --out " +
                              dir_ + " --force");
        try {
            ck = read_checkpoint(checkpoint_file(dir_));
        } catch (const std::exception& e) {
            throw ConfigError(std::string("--resume ") + dir_ + ": " + e.what());
        }
        document_ = ck.header.at("scene");
        run_id_ = ck.header.value("run_id", "");
        scene_ = resumed_scene(document_);
        const Grains& g = ck.engine.grains;
        check_saved_grains(g, scene_);
        std::vector<InitialGrain> grains(g.size());
        for (std::size_t i = 0; i < g.size(); ++i)
            grains[i] = {g.id[i], g.position[i], g.velocity[i], 2.0 * g.radius[i]};
        engine_ = std::make_unique<Engine>(scene_, &grains);
        resolve_derived_defaults(scene_, engine_->mean_diameter_m());
        if (scene_hash(scene_) != ck.header.value("scene_hash", ""))
            throw ConfigError("--resume " + dir_ +
                              ": the checkpoint's scene resolves differently in this build of repose "
                              "(scene_hash " +
                              scene_hash(scene_) + ", checkpoint " + ck.header.value("scene_hash", "") + ")");
        check_saved_state(ck.engine, *engine_);
        engine_->restore(ck.engine);
        cursor_ = cursor_from_json(ck.header.at("cursor"));
        check_cursor(cursor_, *engine_, scene_.output.snapshot_interval_s);
        threads_history_ = ck.header.value("threads_history", nlohmann::json::array());
        resume_observers_ = ck.header.value("observers", nlohmann::json::object());
        amendments_ = ck.header.value("amendments", nlohmann::json::array());
        amendments_carried_ = amendments_.size();
        if (options.measure_rev > 0) {
            for (const auto& change : amend_measure_rev(document_, resume_observers_, scene_, cursor_,
                                                        engine_->time_s(), options.measure_rev, dir_))
                amendments_.push_back(change);
            scene_ = resumed_scene(document_);
            engine_ = std::make_unique<Engine>(scene_, &grains);
            resolve_derived_defaults(scene_, engine_->mean_diameter_m());
            engine_->restore(ck.engine);
        }
    } else {
        document_ = options.scene_document.is_null() ? load_scene_document(options.scene_path, options.overrides)
                                                     : scene_document_with(options);
        scene_ = parse_scene(document_);
        // Before anything is allocated: a drum of 1e30 m would fill until memory runs out.
        const RunEstimate estimate = estimate_run(scene_);
        check_run_limits(scene_, estimate, options.unlimited);
        if (options.note) options.note(estimate_text(scene_, estimate));
        if (!scene_.fill.from_bed.empty()) {
            auto bed = load_bed(scene_);
            scene_.phases.settle_max_s = 0.0;  // the bed is settled already
            engine_ = std::make_unique<Engine>(scene_, &bed);
        } else {
            engine_ = std::make_unique<Engine>(scene_);
        }
        resolve_derived_defaults(scene_, engine_->mean_diameter_m());
    }
    // The scene as it is echoed: every default that depends on the grains filled in.
    hash_ = scene_hash(scene_);
}

RunSession::~RunSession() {
    if (manifest_open_) close_manifest(dir_);
}

std::string RunSession::checkpoint_path() const { return checkpoint_file(dir_); }

std::vector<std::string> RunSession::new_amendments() const {
    std::vector<std::string> out;
    for (std::size_t i = amendments_carried_; i < amendments_.size(); ++i) out.push_back(amendments_[i]);
    return out;
}

void RunSession::claim_directory() {
    lock_ = DirLock::acquire(dir_, kRunLockName, resumed_ ? "repose run --resume" : "repose run", options_.wait);
    if (!lock_.stale_holder().empty() && options_.note)
        options_.note("took over the lock of " + lock_.stale_holder() + ", which stopped without releasing it");
    // A writer waited for (--wait) may have finished the run meanwhile.
    if (resumed_ && !fs::exists(checkpoint_file(dir_)) && fs::exists(fs::path(dir_) / "result.json"))
        throw std::runtime_error("--resume " + dir_ +
                                 ": the run there is complete (result.json, finished by the process this one waited "
                                 "for); there is nothing to resume");
    if (resumed_) check_checkpoint_owner();
    OutDirCleanup cleanup = prepare_out_dir(dir_, resumed_ ? std::string() : options_.scene_path, hash_, options_.force,
                                            resumed_, cursor_.report.snapshots);
    manifest_open_ = true;
    manifest_ = std::move(cleanup.manifest);
    if (!resumed_) {
        run_id_ = new_run_id();
        manifest_start_run(dir_, run_id_, hash_);
    }
    if (!cleanup.removed.empty() && options_.note) {
        std::string list;
        for (std::size_t k = 0; k < cleanup.removed.size() && k < 4; ++k) list += (k ? ", " : "") + cleanup.removed[k];
        options_.note("removed " + std::to_string(cleanup.removed.size()) + " file(s) of an earlier run in " + dir_ +
                      " (" + list + (cleanup.removed.size() > 4 ? ", ..." : "") + ")");
    }
    const int threads = options_.threads;
    engine_->set_threads(threads);
    if (threads_history_.empty() || threads_history_.back().value("threads", 0) != threads) {
        if (resumed_ && !threads_history_.empty() && options_.note)
            options_.note("warning: resuming with --threads " + std::to_string(threads) + " where the run had " +
                          std::to_string(threads_history_.back().value("threads", 0)) +
                          ": the result will not be bit-identical to an uninterrupted run with either count "
                          "(cost.threads_history records it)");
        threads_history_.push_back({{"threads", threads}, {"from_step", engine_->steps()}});
    }
}

// Before anything in the directory is touched: the checkpoint must be the one this
// directory's run wrote (a checkpoint copied in from another run would resume that run here,
// beside this one's snapshots).
void RunSession::check_checkpoint_owner() const {
    const RunManifest m = RunManifest::read(dir_);
    const std::string start_again = "; start again here with `repose run SCENE --out " + dir_ + " --force`";
    if (!m.present())
        throw std::runtime_error("--resume " + dir_ + ": the directory has no manifest (" + kManifestName +
                                 "), so nothing proves its checkpoint is its own run's (a run of a build before "
                                 "2026-12-25 resumes with that build)" +
                                 start_again + " after moving checkpoint/ away");
    if (run_id_.empty() || run_id_ != m.run_id())
        throw std::runtime_error("--resume " + dir_ + ": checkpoint/state.ckpt is of another run (run id " +
                                 (run_id_.empty() ? std::string("none") : run_id_) +
                                 "; this directory's manifest records run " + m.run_id() +
                                 "): it was copied here from another run directory. Resume it in its own directory" +
                                 start_again + " after moving it away");
    if (m.owned("checkpoint/state.ckpt") != RunManifest::Owned::intact)
        throw std::runtime_error("--resume " + dir_ +
                                 ": checkpoint/state.ckpt is not the checkpoint repose wrote here (changed or replaced "
                                 "since: its manifest records another content)" +
                                 start_again);
}

namespace {
// result.json's run_length: each rotating phase's revolutions and why it ended.
RunResult::RunLength run_length_record(const Scene& sc, const RunReport& report) {
    RunResult::RunLength l;
    const PhaseSpec& p = sc.phases;
    l.mode = p.accuracy_driven() ? "accuracy" : "fixed";
    if (p.accuracy_driven()) {
        l.target_error_deg = sc.analysis.target_error_deg;
        l.target_error_zeta_rel = sc.analysis.target_error_zeta_rel;
        if (sc.analysis.target_error_endcap_deg > 0) l.target_error_endcap_deg = sc.analysis.target_error_endcap_deg;
    }
    const double rev = revolution_s(sc.drum.omega_rpm);
    for (const auto& phase : report.phases) {
        if (phase.name == "settle") continue;
        const bool transient = phase.name == "transient";
        l.phases.push_back({phase.name, phase.ended, phase.ended_why, phase.simulated_s / rev,
                            transient ? p.transient_rev : p.measure_rev,
                            transient ? p.transient_max_rev : p.measure_max_rev});
    }
    return l;
}
}  // namespace

// result.json (with theta_profile.csv and windows/*.json beside it), written last: its
// presence is what marks the run complete.
nlohmann::json RunSession::write_results(const RunReport& report, const Observers& o, bool& no_angle) const {
    const Scene& sc = scene_;
    const std::string& dir = dir_;
    const AnalysisSpec& an = sc.analysis;
    RunResult result;
    result.repose_version = REPOSE_VERSION;
    result.git_revision = REPOSE_GIT_REVISION;
    result.scene_hash = hash_;
    result.run_id = run_id_;
    result.scene = scene_to_json(sc);
    result.preset = preset_json(sc);
    result.model = model_json(sc);
    result.derived = derived_json(*engine_);
    result.derived["fill_level"] = report.fill_level;
    result.derived["settled"] = report.settle_ran ? nlohmann::json(report.settled) : nlohmann::json(nullptr);
    result.derived["settle_rms_speed_m_s"] = report.settle_rms_speed_m_s;

    result.max_overlap_pair_fraction = engine_->max_pair_overlap();
    result.max_overlap_wall_fraction = engine_->max_wall_overlap();
    result.simulated_s = engine_->time_s();
    result.steps = std::int64_t(engine_->steps());

    result.outputs.snapshots = sc.output.snapshots ? o.writer->count() : 0;
    if (sc.output.snapshots && o.writer->count()) result.outputs.snapshot_index = "snapshots.pvd";
    if (sc.output.snapshots && fs::exists(dir + "/drum.vtp")) result.outputs.drum_geometry = "drum.vtp";
    if (report.settle_ran && sc.output.settled_bed && fs::exists(dir + "/settled_bed.vtp"))
        result.outputs.settled_bed = "settled_bed.vtp";
    RunResult::Cost& cost = result.cost;
    if (o.renderer) {
        const nlohmann::json r = o.renderer->outputs();
        result.outputs.has_renders = true;
        result.renders = read_result_renders(r["renders"]);
        cost.rendering =
            RunResult::Cost::Rendering{r["render_seconds"].get<double>(), r["engine_wait_seconds"].get<double>()};
    }

    cost.wall_seconds.emplace();
    cost.cpu_seconds.emplace();
    cost.steps.emplace();
    for (const auto& p : report.phases) {
        (*cost.wall_seconds)[p.name] = p.wall_seconds;
        (*cost.cpu_seconds)[p.name] = p.cpu_seconds;
        (*cost.steps)[p.name] = std::int64_t(p.steps);
    }
    cost.particle_steps_per_second = report.particle_steps_per_second;
    cost.neighbour_rebuilds = engine_->neighbour_rebuilds();
    cost.resumed = resumed_;
    cost.threads = options_.threads;
    cost.force_kernel = kernel_name(engine_->kernel());
    cost.omp_wait_policy = thread_wait_text();
    for (const auto& change : amendments_) cost.amended_on_resume.push_back(change.get<std::string>());
    result.run_length = run_length_record(sc, report);
    if (threads_history_.size() > 1)
        for (const auto& t : threads_history_)
            cost.threads_history.push_back({t.at("threads").get<int>(), t.at("from_step").get<std::int64_t>()});

    auto periodic_patch = [&](nlohmann::json& angles) {
        if (!sc.drum.periodic_axis) return;  // a slab of an endless drum has no end caps to measure
        angles["theta_endcap_deg"] = nullptr;
        angles["fit"] = {{"ok", false}, {"zeta_note", "a periodic axis has no end caps: no end-cap profile to fit"}};
        angles["warnings"].push_back("periodic axis: theta_endcap_deg and the profile fit do not apply");
    };
    if (an.enabled) {
        nlohmann::json angles = o.meter->results();
        periodic_patch(angles);
        // No angle at all (no snapshot measured, or none had a surface): no regime either, and
        // the run says so with its exit status (5) rather than a label that reads like a result.
        auto has_value = [](const nlohmann::json& e) {
            return e.is_object() && e.contains("value") && e["value"].is_number();
        };
        if (!has_value(angles.value("theta_middle_deg", nlohmann::json())) &&
            !has_value(angles.value("theta_endcap_deg", nlohmann::json()))) {
            no_angle = true;
            angles["regime"] = nullptr;
            angles["warnings"].push_back("no angle was measured: the run has no regime and exits with status 5");
        }
        const std::string csv = AngleMeter::profile_csv(angles);
        write_file_atomic(dir + "/theta_profile.csv", csv);
        result.outputs.theta_profile_csv = "theta_profile.csv";
        result.outputs.checksums["theta_profile.csv"] = crc32_hex(crc32_of_bytes(csv));
        result.analysis = std::move(angles);
    }
    if (an.enabled && !o.windows.empty()) {
        fs::create_directories(fs::path(dir) / "windows");
        for (const auto& w : o.windows) {
            nlohmann::json r = w->results(engine_->size());
            periodic_patch(r);
            r["scene"] = result.scene;
            r["scene_hash"] = hash_;
            const std::string text = r.dump(2) + "\n";
            write_file_atomic(dir + "/windows/" + w->name() + ".json", text);
            result.outputs.windows.push_back("windows/" + w->name() + ".json");
            result.outputs.checksums["windows/" + w->name() + ".json"] = crc32_hex(crc32_of_bytes(text));
        }
    }
    nlohmann::json document = run_result_json(result);
    document["checksum"] = result_checksum(document);
    write_file_atomic(dir + "/result.json", document.dump(2) + "\n");
    return document;
}

// The accuracy rules' hooks: the transient's snapshots into its meter, and each phase's
// decision (analysis/run_length.hpp) after each snapshot past its floor.
void RunSession::add_run_length_hooks(RunHooks& hooks, Observers& o) const {
    const AnalysisSpec& an = scene_.analysis;
    RunLengthTargets targets;
    targets.error_deg = an.target_error_deg;
    targets.endcap_error_deg = an.target_error_endcap_deg;
    targets.zeta_rel = an.target_error_zeta_rel;
    targets.profile = an.needs_profile;
    targets.theta_middle = an.needs_theta_middle || an.needs_profile;
    targets.theta_endcap =
        !scene_.drum.periodic_axis && (an.needs_theta_endcap || an.needs_profile || an.needs_both_caps);
    AngleMeter* transient = o.transient_meter.get();
    AngleMeter* meter = o.meter.get();
    MeasureRule* rule = &o.measure_rule;
    hooks.on_transient_snapshot = [transient](const Snapshot& s) { transient->on_snapshot(s); };
    hooks.phase_done = [transient, meter, rule, targets](int phase, std::string& why) {
        PhaseDecision d;
        if (phase == RunCursor::transient)
            d = transient_decision(*transient, targets);
        else if (worth_asking(meter->snapshots()))
            d = rule->decide(*meter, targets);
        if (!d.why.empty()) why = d.why;
        return d.done;
    };
}

// The observers of a run: its snapshot writer (into snapshot_dir), its angle meter and
// windows, its renderer.
void RunSession::build_observers(Observers& o, const std::string& snapshot_dir) const {
    const Scene& sc = scene_;
    const std::string& dir = dir_;
    const AnalysisSpec& an = sc.analysis;
    o.writer = std::make_unique<SnapshotWriter>(snapshot_dir, hash_);
    if (sc.output.snapshots)  // the drum beside the snapshots, for ParaView
        write_drum_vtp({sc.drum.radius_m, sc.drum.length_m, !sc.drum.periodic_axis,
                        !sc.drum.periodic_axis && !sc.drum.mirror_axis},
                       dir + "/drum.vtp");
    AngleMeterSpec meter_spec{an.slice_width_m, {an.column_width_m, an.chord_fraction, an.s_shape_threshold_deg}};
    meter_spec.mirror = sc.drum.mirror_axis;
    meter_spec.periodic = sc.drum.periodic_axis;
    o.meter = std::make_unique<AngleMeter>(meter_spec);
    if (sc.phases.accuracy_driven()) o.transient_meter = std::make_unique<AngleMeter>(meter_spec);
    for (const auto& w : an.windows) {
        AngleMeterSpec spec = meter_spec;
        if (w.slice_width_m > 0) spec.slice_width_m = w.slice_width_m;
        o.windows.push_back(std::make_unique<WindowMeter>(w.name, RevolutionWindow{w.skip_rev, w.window_rev}, spec,
                                                          revolution_s(sc.drum.omega_rpm),
                                                          sc.output.snapshot_interval_s));
    }
    if (!sc.output.renders.empty())
        o.renderer = std::make_unique<RenderObserver>(render_jobs(sc.output.renders, sc.name), dir, meter_spec);
}

// A resumed run's snapshots before its checkpoint: into the writer's index, and through the
// observers that rebuild their state from them; why not, or "".
std::string RunSession::replay_snapshots(Observers& o, const std::vector<SnapshotObserver*>& replay,
                                         const std::string& snapshot_dir) const {
    const std::string& dir = dir_;
    for (std::size_t k = 0; k < cursor_.report.snapshots; ++k) {
        const std::string file = snapshot_dir + "/" + SnapshotWriter::file_name(k);
        const std::string rel = fs::relative(file, dir).string();
        if (!manifest_.is_repose(rel)) {
            return rel + " is not the snapshot this run published (" +
                   (fs::exists(file) ? "changed since repose wrote it" : "missing") +
                   "); the checkpoint needs the snapshots before it";
        }
        if (replay.empty()) {  // only the writer's index needs the time
            o.writer->adopt(read_snapshot_vtp(file).time_s);
            continue;
        }
        const Snapshot s = read_snapshot_vtp(file);
        if (!s.scene_hash.empty() && s.scene_hash != hash_) {
            return rel + " is of another scene (scene_hash " + s.scene_hash + ", this run's " + hash_ + ")";
        }
        o.writer->adopt(s.time_s);
        for (auto* r : replay) r->on_snapshot(s);
    }
    return "";
}

// The checkpoint's header: the scene, its hash and run id, the cursor, the meters' state.
nlohmann::json RunSession::checkpoint_header(const RunCursor& c, const Observers& o) const {
    nlohmann::json header = {{"format", "repose checkpoint"},
                             {"repose_version", REPOSE_VERSION},
                             {"git_revision", REPOSE_GIT_REVISION},
                             {"scene_hash", hash_},
                             {"run_id", run_id_},
                             {"scene", document_},
                             {"cursor", cursor_to_json(c)},
                             {"step", engine_->steps()},
                             {"time_s", engine_->time_s()}};
    if (!amendments_.empty()) header["amendments"] = amendments_;
    header["threads_history"] = threads_history_;
    if (scene_.analysis.enabled) {
        nlohmann::json w_state = nlohmann::json::array();
        for (const auto& w : o.windows) w_state.push_back(w->state());
        header["observers"] = {{"angle_meter", o.meter->state()}, {"windows", w_state}};
        if (o.transient_meter) {
            header["observers"]["transient_meter"] = o.transient_meter->state();
            header["observers"]["measure_rule"] = {{"passing_since", o.measure_rule.passing_since}};
        }
    }
    return header;
}

// The angle meter and windows as the checkpoint saved them; why not, or "".
std::string RunSession::restore_meters(Observers& o, const nlohmann::json& saved) const {
    try {
        o.meter->restore(saved["angle_meter"]);
        if (o.transient_meter) {
            if (!saved.contains("transient_meter")) throw std::runtime_error("it saved no transient meter");
            o.transient_meter->restore(saved["transient_meter"]);
            o.measure_rule.passing_since = saved.at("measure_rule").at("passing_since").get<std::size_t>();
        }
        const auto& w_saved = saved.value("windows", nlohmann::json::array());
        if (w_saved.size() != o.windows.size()) throw std::runtime_error("it saved another number of windows");
        for (std::size_t k = 0; k < o.windows.size(); ++k) o.windows[k]->restore(w_saved[k]);
    } catch (const std::exception& e) {
        return std::string("the checkpoint's measurements: ") + e.what();
    }
    return "";
}

// The run's end: stopped on request (its checkpoint written), or complete: result.json
// written, the checkpoint removed, the manifest compacted.
void RunSession::finish(RunSessionOutcome& outcome, const Observers& o) {
    const std::string& dir = dir_;
    outcome.snapshots_written = o.writer->count();
    if (outcome.report.interrupted) {
        outcome.status = RunSessionOutcome::interrupted;
        return;
    }
    bool no_angle = false;
    outcome.result = write_results(outcome.report, o, no_angle);
    outcome.status = no_angle ? RunSessionOutcome::no_angle : RunSessionOutcome::complete;
    remove_own_files(dir, "checkpoint");  // a complete run needs none
    compact_manifest(dir);
}

RunSessionOutcome RunSession::run() {
    RunSessionOutcome outcome;
    const Scene& sc = scene_;
    const std::string& dir = dir_;
    // A checkpoint carries the meters' state; only the renderer rebuilds its state (its
    // video frames) from the snapshots published so far, so a scene with renders and
    // checkpoints but no snapshots of its own keeps them in checkpoint/ until the run ends.
    const bool checkpoints = options_.checkpoint_every_steps > 0 || options_.checkpoint_every_minutes > 0;
    const AnalysisSpec& an = sc.analysis;
    const nlohmann::json saved = resumed_ ? resume_observers_ : nlohmann::json::object();
    const bool legacy_replay = resumed_ && an.enabled && !saved.contains("angle_meter");
    const bool keep_snapshots = sc.output.snapshots || (checkpoints && (!sc.output.renders.empty() || legacy_replay));
    const std::string snapshot_dir = sc.output.snapshots ? dir : dir + "/checkpoint";
    if (keep_snapshots) fs::create_directories(fs::path(snapshot_dir) / "snapshots");
    Observers o;
    build_observers(o, snapshot_dir);
    std::vector<SnapshotObserver*> meters;
    if (an.enabled) {
        meters.push_back(o.meter.get());
        for (auto& w : o.windows) meters.push_back(w.get());
    }
    // Observers that rebuild their state from saved snapshots on resume: the renderer, and
    // the meters of a checkpoint written before checkpoints carried them.
    std::vector<SnapshotObserver*> replay;
    if (resumed_ && an.enabled) {
        if (legacy_replay) replay = meters;
        const std::string why = legacy_replay ? std::string() : restore_meters(o, saved);
        if (!why.empty()) {
            outcome.status = RunSessionOutcome::bad_checkpoint;
            outcome.message = why;
            return outcome;
        }
    }
    if (o.renderer) replay.push_back(o.renderer.get());
    o.all = meters;
    if (o.renderer) o.all.push_back(o.renderer.get());
    if (keep_snapshots) o.all.insert(o.all.begin(), o.writer.get());
    o.all.insert(o.all.end(), options_.observers.begin(), options_.observers.end());
    if (resumed_ && keep_snapshots) {
        const std::string why = replay_snapshots(o, replay, snapshot_dir);
        if (!why.empty()) {
            outcome.status = RunSessionOutcome::bad_checkpoint;
            outcome.message = why;
            return outcome;
        }
    }
    if (resumed_ && !replay.empty() && !keep_snapshots) {
        outcome.status = RunSessionOutcome::bad_checkpoint;
        outcome.message = "the checkpoint needs its snapshots replayed, and this run keeps none";
        return outcome;
    }

    RunHooks hooks;
    hooks.progress = options_.progress;
    hooks.on_settled = [&](const Snapshot& bed) {
        if (sc.output.settled_bed)
            write_snapshot_vtp(bed, dir + "/settled_bed.vtp", VtpEncoding::appended_raw_zlib, hash_);
    };
    if (sc.phases.accuracy_driven()) add_run_length_hooks(hooks, o);
    using Clock = std::chrono::steady_clock;
    auto last_checkpoint = Clock::now();
    std::uint64_t last_checkpoint_step = resumed_ ? engine_->steps() : ~0ull;
    auto write_state = [&](const RunCursor& c) {
        engine_->check_finite();  // never replace a good checkpoint with a broken state
        const nlohmann::json header = checkpoint_header(c, o);
        fs::create_directories(fs::path(dir) / "checkpoint");
        write_checkpoint(checkpoint_path(), header, engine_->state());
        last_checkpoint = Clock::now();
        last_checkpoint_step = engine_->steps();
        char buf[96];
        std::snprintf(buf, sizeof buf, "step %llu, t = %.6g s", static_cast<unsigned long long>(engine_->steps()),
                      engine_->time_s());
        outcome.last_checkpoint = buf;
    };
    const volatile std::sig_atomic_t* stop_request = options_.stop_request;
    hooks.at_boundary = [&](const RunCursor& c) {
        const bool stop = stop_request && *stop_request != 0;
        bool due = stop;
        const std::uint64_t step = engine_->steps();
        if (!due && options_.checkpoint_every_steps > 0 && step % std::uint64_t(options_.checkpoint_every_steps) == 0)
            due = true;
        if (!due && options_.checkpoint_every_minutes > 0 && (step & 63) == 0 &&
            std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >=
                60.0 * options_.checkpoint_every_minutes)
            due = true;
        if (due && step != last_checkpoint_step) write_state(c);
        return stop;
    };

    try {
        outcome.report = run_phases(*engine_, o.all, hooks, cursor_, scene_.output.snapshot_interval_s);
    } catch (const SimulationError& e) {
        outcome.status = RunSessionOutcome::simulation_stopped;
        outcome.message = e.what();
        return outcome;
    }
    finish(outcome, o);
    return outcome;
}

}  // namespace repose
