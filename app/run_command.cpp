// `repose run`: the command line around a RunSession (run/run_session.hpp): what it prints,
// the signals that stop it with a checkpoint, and its exit codes (0 done, 2 a bad scene or
// checkpoint or directory (another run's files, a second writer), 3 the simulation stopped, 5 no angle measured, 128 + signal interrupted).
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "commands.hpp"
#include "scene/json_reader.hpp"
#include "run/describe.hpp"
#include "run/preset_report.hpp"
#include "run/run_session.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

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

void print_summary(const RunSession& session, const RunSessionOutcome& done) {
    const Engine& engine = session.engine();
    const RunReport& report = done.report;
    const nlohmann::json& result = done.result;
    std::fprintf(stderr,
                 "repose: fill level %.3f%s; %zu snapshots; %.3g particle-steps/s; max overlap %.3g %% (pairs), "
                 "%.3g %% (walls)\n",
                 report.fill_level,
                 report.settle_ran && !report.settled ? " (settle hit settle_max_s before rest)" : "",
                 done.snapshots_written, report.particle_steps_per_second, 100 * engine.max_pair_overlap(),
                 100 * engine.max_wall_overlap());
    if (session.scene().phases.accuracy_driven())
        for (const PhaseCost& p : report.phases)
            if (!p.ended.empty())
                std::fprintf(stderr, "repose: %s ended after %.3g revolutions (%s%s%s)\n", p.name.c_str(),
                             p.simulated_s / revolution_s(session.scene().drum.omega_rpm), p.ended.c_str(),
                             p.ended_why.empty() ? "" : ": ", p.ended_why.c_str());
    if (session.scene().analysis.enabled && result.contains("theta_middle_deg")) {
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
        const nlohmann::json slip =
            result.value("wall_slip", nlohmann::json::object()).value("speed_ratio", nlohmann::json());
        if (slip.is_object() && slip["value"].is_number())
            std::fprintf(stderr, "repose: grains at the cylinder wall move at %.3f +- %.3f of its speed (wall_slip)\n",
                         slip["value"].get<double>(), slip["err"].is_null() ? 0.0 : slip["err"].get<double>());
    }
    std::fprintf(stderr, "repose: wrote %s/result.json\n", session.dir().c_str());
}

}  // namespace

namespace {

// The session's options from the command line's, with the progress lines and notes it prints.
RunSessionOptions session_options(const RunOptions& options, bool tty_progress) {
    RunSessionOptions so;
    so.scene_path = options.scene_path;
    so.overrides = options.overrides;
    so.out_dir = options.out_dir;
    so.resume_dir = options.resume_dir;
    so.measure_rev = options.measure_rev;
    so.force = options.force;
    so.wait = options.wait;
    so.unlimited = options.unlimited;
    so.threads = options.threads;
    so.checkpoint_every_steps = options.checkpoint_every_steps;
    so.checkpoint_every_minutes = options.checkpoint_every_minutes;
    if (tty_progress)
        so.progress = progress_line;
    else if (!options.quiet)
        so.progress = progress_log(options.progress_every_minutes);
    if (!options.quiet) so.note = [](const std::string& line) { std::fprintf(stderr, "repose: %s\n", line.c_str()); };
    so.stop_request = &g_stop_signal;

    return so;
}

// The exit status of a run that did not finish with a result (and what it prints), or -1.
int unfinished_status(const RunSession& session, const RunSessionOutcome& done, const std::string& dir) {
    const std::string checkpoint = session.checkpoint_path();
    switch (done.status) {
        case RunSessionOutcome::bad_checkpoint:
            std::fprintf(stderr, "repose: error: --resume %s: %s\n", dir.c_str(), done.message.c_str());
            return 2;
        case RunSessionOutcome::simulation_stopped:
            std::fprintf(stderr, "repose: simulation stopped: %s\n", done.message.c_str());
            if (!done.last_checkpoint.empty())
                std::fprintf(stderr, "repose: the last good checkpoint (%s) is %s\n", done.last_checkpoint.c_str(),
                             checkpoint.c_str());
            else if (fs::exists(checkpoint))
                std::fprintf(stderr, "repose: the last good checkpoint is %s (from before this session)\n",
                             checkpoint.c_str());
            return 3;
        case RunSessionOutcome::interrupted: {
            const int sig = g_stop_signal;
            std::fprintf(stderr,
                         "repose: stopped by %s at step %llu (t = %.6g s, %s phase); checkpoint %s\n"
                         "repose: continue with: repose run --resume %s\n",
                         sig == SIGTERM ? "SIGTERM" : "SIGINT",
                         static_cast<unsigned long long>(session.engine().steps()), session.engine().time_s(),
                         phase_name(session.cursor().phase), checkpoint.c_str(), dir.c_str());
            return 128 + sig;
        }
        case RunSessionOutcome::complete:
        case RunSessionOutcome::no_angle: break;
    }
    return -1;
}

}  // namespace

int run_command(const RunOptions& options) {
    const bool resume = !options.resume_dir.empty();
    const std::string dir = resume ? options.resume_dir : options.out_dir;
    const bool tty_progress = !options.quiet && ::isatty(STDERR_FILENO);
    const RunSessionOptions so = session_options(options, tty_progress);
    std::unique_ptr<RunSession> session;
    const std::string source = resume ? (fs::path(dir) / "checkpoint" / "state.ckpt").string() : options.scene_path;
    try {
        session = std::make_unique<RunSession>(so);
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
    try {
        session->claim_directory();
    } catch (const LockBusy& e) {
        std::fprintf(stderr, "repose: error: %s; it is refused (exit 2): wait for it, or pass --wait\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "repose: error: %s\n", e.what());
        return 2;
    }
    const Scene& sc = session->scene();
    if (!options.quiet) {
        print_constants(session->engine(), stderr);
        print_preset_and_model(preset_json(sc), model_json(sc), stderr);
    }
    if (resume && !options.quiet) {
        // Only this resume's changes: earlier ones were printed when they were made.
        for (const auto& change : session->new_amendments())
            std::fprintf(stderr, "repose: resumed with %s\n", change.c_str());
        std::fprintf(stderr, "repose: resuming at step %llu (t = %.6g s, %s phase, %zu snapshots so far)\n",
                     static_cast<unsigned long long>(session->engine().steps()), session->engine().time_s(),
                     phase_name(session->cursor().phase), session->cursor().report.snapshots);
    }

    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);

    const RunSessionOutcome done = session->run();
    if (tty_progress && done.status != RunSessionOutcome::bad_checkpoint) std::fprintf(stderr, "\r\033[K");
    if (const int status = unfinished_status(*session, done, dir); status >= 0) return status;
    if (!options.quiet) print_summary(*session, done);
    if (done.status == RunSessionOutcome::no_angle) {
        std::fprintf(
            stderr, "repose: warning: no angle was measured (%s); exit status 5\n",
            done.result.value("snapshots", 0) == 0 ? "no snapshot was measured" : "no snapshot showed a free surface");
        return 5;
    }
    return 0;
}

}  // namespace repose
