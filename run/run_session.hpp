// One run of a scene as library code: a scene (or a checkpoint) in, the observers wired
// (snapshot writer, angle meter, measurement windows, renderer), checkpoints written on
// schedule or on a stop request, and result.json out. `repose run` is argument parsing,
// printing and exit codes around it (app/run_command.cpp); a program built in this tree can
// drive a run the same way. (Not installed: it links the renderer, whose GL shim must sit in
// each executable; examples/ build on the engine, analysis and io libraries instead.)
//
//     RunSession session(options);   // reads the scene or the checkpoint: throws ConfigError
//     session.claim_directory();     // threads, --out checks and clean-up: throws runtime_error
//     RunSessionOutcome done = session.run();
#pragma once
#include <csignal>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/engine.hpp"
#include "engine/run_phases.hpp"
#include "io/dir_lock.hpp"
#include "io/run_manifest.hpp"
#include "scene/scene.hpp"

namespace repose {

struct RunSessionOptions {
    // A new run of a scene file (with "key.path=JSON value" overrides) into out_dir ...
    std::string scene_path;
    std::vector<std::string> overrides;
    // ... or of this scene document (not null: scene_path only names it in messages) ...
    nlohmann::json scene_document;
    std::string out_dir;
    // ... or the run in resume_dir continued from its checkpoint; measure_rev > 0 ends its
    // measurement after that many revolutions (the scene amended, the trajectory the same).
    std::string resume_dir;
    double measure_rev = 0;
    bool force = false;      // --out may hold another run's results or a checkpoint: discard them
    bool wait = false;       // another process writing the directory: wait for it (else refused)
    bool unlimited = false;  // run past the size limits (engine/run_estimate.hpp)
    int threads = 1;
    long checkpoint_every_steps = 0;       // 0: off
    double checkpoint_every_minutes = 10;  // wall-clock; 0: off
    std::function<void(const Progress&)> progress;
    // Lines for the user (what was estimated, removed, amended); none when empty.
    std::function<void(const std::string&)> note;
    // Non-zero (a signal number, say): write a checkpoint and stop at the next step boundary.
    const volatile std::sig_atomic_t* stop_request = nullptr;
    // The caller's own observers (the Python module's, say): after repose's, on every snapshot
    // of the measure phase this session steps through (a resume does not replay earlier ones).
    std::vector<SnapshotObserver*> observers;
};

struct RunSessionOutcome {
    enum Status {
        complete,            // result.json written, an angle measured (or no analysis asked for)
        no_angle,            // result.json written, but no angle was measured (no snapshot, no surface)
        interrupted,         // stopped on request, a checkpoint written
        bad_checkpoint,      // the checkpoint's saved measurements or snapshots do not fit: nothing ran
        simulation_stopped,  // the engine refused a state (SimulationError)
    } status = complete;
    std::string message;                // why, for bad_checkpoint and simulation_stopped
    std::string last_checkpoint;        // simulation_stopped: "step N, t = ... s" of this session's, or ""
    nlohmann::json result;              // result.json as written (complete, no_angle)
    RunReport report;                   // what run_phases measured
    std::size_t snapshots_written = 0;  // by this run's writer, all sessions
};

class RunSession {
public:
    explicit RunSession(const RunSessionOptions& options);
    ~RunSession();
    RunSession(const RunSession&) = delete;
    RunSession& operator=(const RunSession&) = delete;

    // Sets the threads, records them in the run's history, and claims the directory: its lock
    // (io/dir_lock.hpp: one writer; LockBusy names the holder), whose checkpoint it is (a
    // resume), and what may be removed (io/out_dir_guard.hpp: refuses another run's files
    // unless force, says what it removes). Throws std::runtime_error naming the cause.
    void claim_directory();
    RunSessionOutcome run();

    bool resumed() const { return resumed_; }
    const std::string& dir() const { return dir_; }
    std::string checkpoint_path() const;
    const Engine& engine() const { return *engine_; }
    // The scene the run echoes and hashes: as given, with the defaults its grains decide filled in.
    const Scene& scene() const { return scene_; }
    const RunCursor& cursor() const { return cursor_; }
    // The scene amendments this session made (--measure-rev), in words.
    std::vector<std::string> new_amendments() const;

private:
    struct Observers;
    void check_checkpoint_owner() const;
    void build_observers(Observers& o, const std::string& snapshot_dir) const;
    void add_run_length_hooks(RunHooks& hooks, Observers& o) const;
    std::string replay_snapshots(Observers& o, const std::vector<SnapshotObserver*>& replay,
                                 const std::string& snapshot_dir) const;
    nlohmann::json checkpoint_header(const RunCursor& c, const Observers& o) const;
    std::string restore_meters(Observers& o, const nlohmann::json& saved) const;
    void finish(RunSessionOutcome& outcome, const Observers& o);
    nlohmann::json write_results(const RunReport& report, const Observers& o, bool& no_angle) const;

    RunSessionOptions options_;
    bool resumed_ = false;
    std::string dir_;
    std::string run_id_;  // this run's (a resume: the checkpoint's), in its manifest and checkpoints
    DirLock lock_;
    bool manifest_open_ = false;
    RunManifest manifest_;     // the directory's, as claimed
    nlohmann::json document_;  // the scene as given (amended on resume), what a checkpoint stores
    Scene scene_;
    std::unique_ptr<Engine> engine_;
    RunCursor cursor_;
    std::string hash_;
    nlohmann::json resume_observers_;                      // the meters' state a checkpoint carries
    nlohmann::json amendments_ = nlohmann::json::array();  // what resumes changed in the scene, in words
    std::size_t amendments_carried_ = 0;                   // of those, made by earlier resumes
    // The thread counts the run's sessions used, from the step each began: the sum of forces
    // is bit-identical for one count, so a run resumed with another matches neither.
    nlohmann::json threads_history_ = nlohmann::json::array();
};

// "h:mm:ss" (or "m:ss" under an hour) and the progress line a run prints.
std::string duration_text(double seconds);
std::string progress_text(const Progress& p);
const char* phase_name(int phase);

}  // namespace repose
