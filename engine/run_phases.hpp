// The phases of a drum run: settle (no rotation, until the bed is at rest), transient
// (spinning, revolutions discarded) and measure (spinning, snapshots published to the
// observers at the interval the caller gives: the scene's output.snapshot_interval_s).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "engine.hpp"
#include "snapshot.hpp"

namespace repose {

struct PhaseCost {
    std::string name;
    double wall_seconds = 0;
    // CPU seconds of the process (all its threads) while it worked on the phase: the core
    // time it had, which a paused or descheduled process does not add to, unlike its wall
    // time. NaN when unknown (a phase resumed from a checkpoint that predates the count).
    double cpu_seconds = 0;
    double simulated_s = 0;
    std::uint64_t steps = 0;
    // Why a rotating phase ended: "length" (its fixed length), "stationary" or "target" (the
    // accuracy rules, RunHooks::phase_done) or "ceiling" (its longest); with the rule's words.
    // Empty for the settle phase, and in checkpoints of builds before it was recorded.
    std::string ended, ended_why;
};

struct RunReport {
    std::vector<PhaseCost> phases;  // the phases finished
    bool settle_ran = false;
    bool settled = false;             // rms speed fell below the threshold before settle_max_s
    double settle_rms_speed_m_s = 0;  // at the end of the settle phase
    double fill_level = 0;            // measured after settling (or at the start)
    std::size_t snapshots = 0;
    double particle_steps_per_second = 0;  // over transient + measure (the rotating phases)
    bool interrupted = false;              // stopped between two steps by RunHooks::at_boundary
};

// Where a run stands between two steps. With the engine's state it is all a checkpoint
// needs: a run continued from both takes exactly the steps the uninterrupted run takes.
struct RunCursor {
    enum Phase { settle = 0, transient = 1, measure = 2, done = 3 };
    int phase = settle;
    std::uint64_t phase_step = 0;  // steps taken in the current phase
    double phase_start_s = 0;      // simulated time when it began
    double phase_wall_s = 0;       // wall seconds it used before a resume
    double phase_cpu_s = 0;        // CPU seconds likewise (NaN: unknown, see PhaseCost)
    // Steady-clock seconds when this process took the phase up, 0 while none works on it
    // (not saved): a checkpoint written mid-phase records phase_wall_s plus the time since,
    // so a run killed after it and resumed still counts every process that worked on it.
    double phase_taken_up_s = 0;
    double phase_taken_up_cpu_s = 0;  // the process's CPU clock then
    double settle_peak_rms_m_s = 0;
    double next_snapshot_s = 0;
    RunReport report;
};

struct Progress {
    const char* phase;
    double phase_time_s, phase_duration_s;  // an accuracy-driven phase's duration is its ceiling
    double steps_per_second;
    double eta_s;
    bool at_most = false;  // accuracy-driven: the phase ends when its rule holds, by the ceiling at the latest
};

// The wall seconds the current phase has used so far, across resumes: what a checkpoint saves.
double phase_wall_so_far_s(const RunCursor& cursor);
// The CPU seconds likewise (NaN when unknown).
double phase_cpu_so_far_s(const RunCursor& cursor);
// This process's CPU clock (all threads), in seconds.
double process_cpu_s();

// Throws ConfigError when a cursor read from a checkpoint cannot belong to `engine`'s state:
// a clock that disagrees with the step count, a snapshot time far from now (a snapshot
// every step), a non-finite or negative number anywhere.
void check_cursor(const RunCursor& cursor, const Engine& engine, double snapshot_interval_s);

// One revolution in seconds; a scene at omega = 0 counts a "revolution" as one second.
double revolution_s(double omega_rpm);
// The snapshot interval a scene that names none gets: a tenth of a revolution.
double default_snapshot_interval_s(double omega_rpm);

struct RunHooks {
    std::function<void(const Progress&)> progress;
    std::function<void(const Snapshot&)> on_settled;  // the bed as it stood when settling ended
    // Called between steps, before the step is taken; true stops the run there.
    std::function<bool(const RunCursor&)> at_boundary;
    // An accuracy-driven run (PhaseSpec::accuracy_driven): the transient's snapshots, published
    // at the snapshot interval or 50 a revolution, whichever is finer; and, after each snapshot of a phase
    // past its floor, whether the phase is done (with why, in words).
    std::function<void(const Snapshot&)> on_transient_snapshot;
    std::function<bool(int phase, std::string& why)> phase_done;
};

// Runs (or continues, from `cursor`) the phases; on_finish goes to the observers only when
// the run completes.
RunReport run_phases(Engine& engine, const std::vector<SnapshotObserver*>& observers, const RunHooks& hooks,
                     RunCursor& cursor, double snapshot_interval_s);
// A whole run from the start, a snapshot every snapshot_interval_s (0: a tenth of a revolution).
RunReport run_phases(Engine& engine, const std::vector<SnapshotObserver*>& observers,
                     const std::function<void(const Progress&)>& progress, double snapshot_interval_s = 0);

}  // namespace repose
