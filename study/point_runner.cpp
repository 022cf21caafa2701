#include "point_runner.hpp"

#include "results/cached_result.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <tuple>

#include "io/atomic_file.hpp"
#include "io/dir_lock.hpp"
#include "io/run_manifest.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

std::string log_tail(const std::string& path, std::size_t lines) {
    std::ifstream in(path);
    std::deque<std::string> tail;
    std::string line;
    while (std::getline(in, line)) {
        // The progress line of a tty never reaches the log; keep only what a reader needs.
        tail.push_back(line);
        if (tail.size() > lines) tail.pop_front();
    }
    std::string out;
    for (const auto& l : tail) out += l + "\n";
    return out;
}

// The last line of the child's log that says what went wrong.
std::string failure_line(const std::string& tail) {
    std::istringstream in(tail);
    std::string line, best;
    while (std::getline(in, line))
        if (line.find("error") != std::string::npos || line.find("stopped") != std::string::npos) best = line;
    if (best.empty()) {
        std::istringstream again(tail);
        while (std::getline(again, line))
            if (!line.empty()) best = line;
    }
    return best;
}

struct Running {
    std::size_t job;
    DirLock claim;  // the cache point's: one figure or calibration session runs it
    std::chrono::steady_clock::time_point start;
};

// A cache point written before run directories carried a manifest: its files, by the names a
// runner and its run write there, become the manifest's records (once; the cache is repose's
// own tree), so that the run that repeats it may replace them.
void adopt_unrecorded_point(const std::string& dir) {
    std::error_code ec;
    if (RunManifest::read(dir).present() || fs::is_empty(dir, ec)) return;
    open_manifest(dir);
    for (const char* name : {"scene.json", "result.json", "theta_profile.csv", "settled_bed.vtp", "snapshots.pvd",
                             "failed.json", "rejected_result.json"})
        if (fs::is_regular_file(fs::path(dir) / name)) manifest_note_file((fs::path(dir) / name).string());
    if (fs::is_regular_file(fs::path(dir) / "log.txt")) manifest_note_growing(dir + "/log.txt");
    for (const char* sub : {"snapshots", "windows", "checkpoint"})
        if (fs::is_directory(fs::path(dir) / sub) && !fs::is_symlink(fs::path(dir) / sub))
            for (const auto& e : fs::recursive_directory_iterator(fs::path(dir) / sub, ec))
                if (e.is_regular_file() && !e.is_symlink()) manifest_note_file(e.path().string());
    close_manifest(dir);
}

pid_t start_child(const RunJob& job, const RunnerOptions& o) {
    const std::string ckpt = job.dir + "/checkpoint/state.ckpt";
    std::vector<std::string> args = {o.program, "run"};
    if (fs::exists(ckpt)) {
        args.insert(args.end(), {"--resume", job.dir});
    } else {
        args.insert(args.end(), {job.dir + "/scene.json", "--out", job.dir});
    }
    char minutes[32];
    std::snprintf(minutes, sizeof minutes, "%g", o.checkpoint_every_minutes);
    args.insert(args.end(), {"--threads", "1", "--checkpoint-every-minutes", minutes});
    if (o.progress_every_minutes > 0) {  // its log's progress lines are what the session reports
        std::snprintf(minutes, sizeof minutes, "%g", o.progress_every_minutes);
        args.insert(args.end(), {"--progress-every-minutes", minutes});
    }
    // Everything the child needs is built before fork: between fork and exec only
    // async-signal-safe calls (the parent may have other threads).
    const std::string log_path = job.dir + "/log.txt";
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid > 0) return pid;
    // The child: die (with a checkpoint) when the figure process dies, log to the run directory.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(143);
    const int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (log >= 0) {
        ::dup2(log, STDOUT_FILENO);
        ::dup2(log, STDERR_FILENO);
        ::close(log);
    }
    ::execv(o.program.c_str(), argv.data());
    static const char msg[] = "repose: cannot start the repose program (execv failed)\n";
    [[maybe_unused]] auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
}

}  // namespace

int default_jobs(int local_ranks) {
    cpu_set_t set;
    CPU_ZERO(&set);
    int usable = int(std::thread::hardware_concurrency());
    if (::sched_getaffinity(0, sizeof set, &set) == 0) usable = CPU_COUNT(&set);
    const int all = int(std::thread::hardware_concurrency());
    // A rank bound to its own cores uses them all; unbound ranks on one node share.
    if (usable >= all && local_ranks > 1) usable = all / local_ranks;
    return std::max(1, usable);
}

JobOutcome outcome_on_disk(const RunJob& job, bool retry_failed) {
    JobOutcome o;
    const std::string& dir = job.dir;
    if (fs::exists(dir + "/result.json")) {
        const std::string problem = cached_result_file_problem(dir + "/result.json", job.document);
        if (problem.empty() && !job.product.empty() && !fs::exists(dir + "/" + job.product)) {
            o.cost_recorded = true;
            o.message = "its " + job.product +
                        " is not kept (a kept study leaves its beds out of git): made again "
                        "when a point needs it";
            return o;  // not_run, or not_needed when its points are done (outcomes_on_disk)
        }
        if (problem.empty()) {
            o.status = JobOutcome::cached;
            return o;
        }
        o.message = "its cached result.json cannot be used: " + problem;
        return o;  // not_run: run again (the failure it may hold is not believed either)
    }
    if (!retry_failed && fs::exists(dir + "/failed.json")) {
        o.status = JobOutcome::failed;
        try {
            std::ifstream in(dir + "/failed.json");
            o.message = nlohmann::json::parse(in).value("message", "failed before");
        } catch (...) {
            o.message = "failed before (failed.json unreadable)";
        }
        o.message += " (an earlier session; --retry-failed runs it again)";
    }
    return o;
}

std::vector<JobOutcome> outcomes_on_disk(const std::vector<RunJob>& jobs, bool retry_failed) {
    std::vector<JobOutcome> out(jobs.size());
    for (std::size_t k = 0; k < jobs.size(); ++k) out[k] = outcome_on_disk(jobs[k], retry_failed);
    std::vector<std::size_t> dependents(jobs.size(), 0), unfinished(jobs.size(), 0);
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        const int dep = jobs[k].depends;
        if (dep < 0) continue;
        ++dependents[std::size_t(dep)];
        unfinished[std::size_t(dep)] += out[k].status != JobOutcome::cached;
    }
    for (std::size_t k = 0; k < jobs.size(); ++k)
        if (dependents[k] > 0 && unfinished[k] == 0 && out[k].status == JobOutcome::not_run) {
            out[k].status = JobOutcome::not_needed;
            out[k].message = "not needed: every point that starts from it is done";
        }
    return out;
}

namespace {

// A session's jobs: their outcomes so far, which still wait to start, and how many are done.
struct JobBook {
    const std::vector<RunJob>& jobs;
    const RunnerOptions& o;
    std::vector<JobOutcome> out;
    std::vector<bool> pending, awaited;  // awaited: some other job depends on it (a bed)
    std::size_t done = 0;
    // The runs finished in this session: their estimated cost and their wall time, which
    // give the pace the session's ETA assumes.
    double ran_cost = 0, ran_wall_s = 0;
    template <class... Args>
    void say(const char* fmt, Args... args) const {
        if (o.quiet) return;
        char line[1024];
        std::snprintf(line, sizeof line, fmt, args...);
        std::fprintf(stderr, "%s%s: %s", o.prefix.c_str(), o.command.c_str(),
                     line);  // one write: ranks' lines do not interleave
        std::fflush(stderr);
    }
};

// Of the jobs that can start: the highest priority, then those others wait for (beds), then
// the costliest, so that the longest run does not start last; jobs.size() for none. A job
// whose bed failed or is missing fails here.
std::size_t next_job(JobBook& b, const std::vector<bool>& busy) {
    const std::vector<RunJob>& jobs = b.jobs;
    std::vector<JobOutcome>& out = b.out;
    std::size_t next = jobs.size();
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        if (!b.pending[k] || busy[k]) continue;
        const int dep = jobs[k].depends;
        if (dep >= 0 && (out[dep].status == JobOutcome::failed)) {
            b.pending[k] = false;
            out[k].status = JobOutcome::failed;
            out[k].message = "its settled bed failed: " + out[dep].message;
            ++b.done;
            b.say("[%zu/%zu] FAILED %s: %s\n", b.done, jobs.size(), jobs[k].label.c_str(), out[k].message.c_str());
            continue;
        }
        if (dep >= 0 && out[dep].status != JobOutcome::ran && out[dep].status != JobOutcome::cached) continue;
        if (!jobs[k].needs_file.empty() && !fs::exists(jobs[k].needs_file)) {
            b.pending[k] = false;
            out[k].status = JobOutcome::failed;
            out[k].message = "its settled bed is missing: " + jobs[k].needs_file;
            ++b.done;
            continue;
        }
        if (next == jobs.size() || std::make_tuple(jobs[k].priority, b.awaited[k], jobs[k].cost_estimate) >
                                       std::make_tuple(jobs[next].priority, b.awaited[next], jobs[next].cost_estimate))
            next = k;
    }
    return next;
}

// A job's directory made ready for its run, under its claim: its files recorded from now on,
// a result.json that cannot be used set aside (kept: it may be the only copy of something a
// user wants to look at), an earlier failure forgotten, its scene written.
void prepare_job_dir(JobBook& b, std::size_t next) {
    const RunJob& job = b.jobs[next];
    adopt_unrecorded_point(job.dir);
    open_manifest(job.dir);  // what this session writes there is recorded (closed when the run ends)
    std::error_code ec;
    if (fs::exists(job.dir + "/result.json")) {
        fs::rename(job.dir + "/result.json", job.dir + "/rejected_result.json", ec);
        if (ec) throw std::runtime_error(job.dir + "/result.json: cannot set it aside (" + ec.message() + ")");
        manifest_note_file(job.dir + "/rejected_result.json");
        manifest_note_removed(job.dir + "/result.json");
        b.say("%s; set aside as rejected_result.json, running %s again\n", b.out[next].message.c_str(),
              job.label.c_str());
        b.out[next].message.clear();
    }
    if (fs::remove(job.dir + "/failed.json", ec)) manifest_note_removed(job.dir + "/failed.json");
    write_file_atomic(job.dir + "/scene.json", job.document.dump(2) + "\n");
    manifest_note_growing(job.dir + "/log.txt");
}

// A job's child exited with `code`: ran (0, or 5: no angle, which its result.json says),
// interrupted by the session's signal, or failed (failed.json keeps why, and the log's tail).
void job_finished(JobBook& b, std::size_t k, int code) {
    const RunJob& job = b.jobs[k];
    JobOutcome& o = b.out[k];
    if ((code == 0 || code == 5) && fs::exists(job.dir + "/result.json")) {
        o.status = JobOutcome::ran;
        ++b.done;
        b.ran_cost += job.cost_estimate;
        b.ran_wall_s += o.wall_s;
        b.say("[%zu/%zu] done in %.0f s: %s\n", b.done, b.jobs.size(), o.wall_s, job.label.c_str());
    } else if (g_signal && (code == 130 || code == 143 || code == 128 + SIGTERM || code == 128 + SIGINT)) {
        o.status = JobOutcome::interrupted;
    } else {
        o.status = JobOutcome::failed;
        const std::string tail = log_tail(job.dir + "/log.txt", 30);
        o.message = failure_line(tail);
        if (o.message.empty()) o.message = "exit status " + std::to_string(code);
        write_file_atomic(
            job.dir + "/failed.json",
            nlohmann::json{{"exit_status", code}, {"message", o.message}, {"log_tail", tail}}.dump(2) + "\n");
        ++b.done;
        b.say("[%zu/%zu] FAILED (exit %d) %s: %s (log: %s/log.txt)\n", b.done, b.jobs.size(), code, job.label.c_str(),
              o.message.c_str(), job.dir.c_str());
    }
    close_manifest(job.dir);
}

// The last progress line a run wrote to its log ("[measure] 1.2 / 3 s simulated (40.0 %), ..."),
// or "" before its first.
std::string last_progress(const std::string& log_path) {
    std::ifstream in(log_path);
    std::string line, last;
    while (std::getline(in, line))
        if (line.rfind("repose: [", 0) == 0) last = line.substr(8);
    return last;
}

using Clock = std::chrono::steady_clock;

std::string duration_words(double s) {
    char buf[32];
    if (s < 120)
        std::snprintf(buf, sizeof buf, "%.0f s", s);
    else if (s < 7200)
        std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
    else
        std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
    return buf;
}

// Each running run's progress, and the session's ETA at the pace of the runs it finished: their
// estimated cost per wall second, each running run's elapsed time counted as done at that pace.
void report_progress(const JobBook& b, const std::map<pid_t, Running>& running) {
    const double pace = b.ran_wall_s > 0 ? b.ran_cost / b.ran_wall_s : 0;  // cost per second per run
    double left = 0;
    std::size_t left_runs = 0;
    for (std::size_t k = 0; k < b.jobs.size(); ++k)
        if (b.pending[k]) left += b.jobs[k].cost_estimate, ++left_runs;
    for (const auto& [pid, r] : running) {
        const double elapsed = std::chrono::duration<double>(Clock::now() - r.start).count();
        const std::string p = last_progress(b.jobs[r.job].dir + "/log.txt");
        b.say("running %s: %s (%.0f s so far)\n", b.jobs[r.job].label.c_str(), p.empty() ? "starting" : p.c_str(),
              elapsed);
        left += std::max(0.0, b.jobs[r.job].cost_estimate - pace * elapsed);
        ++left_runs;
    }
    const double lanes =
        double(std::min<std::size_t>(std::size_t(std::max(1, b.o.jobs)), std::max<std::size_t>(1, left_runs)));
    if (pace > 0)
        b.say("[%zu/%zu] done; %zu to go, about %s at the pace of this session's finished runs\n", b.done,
              b.jobs.size(), left_runs, duration_words(left / (pace * lanes)).c_str());
    else
        b.say("[%zu/%zu] done; %zu to go (the session's ETA follows the first run it finishes)\n", b.done,
              b.jobs.size(), left_runs);
}

// The next child to exit, its pid (-1: a signal came first, when the children are still to
// be told), reporting the running runs' progress every o.progress_every_minutes meanwhile.
pid_t wait_for_child(int& status, const JobBook& b, const std::map<pid_t, Running>& running,
                     Clock::time_point& next_report, bool children_told) {
    const auto every = std::chrono::duration<double>(60.0 * b.o.progress_every_minutes);
    for (;;) {
        const pid_t pid = ::waitpid(-1, &status, b.o.progress_every_minutes > 0 ? WNOHANG : 0);
        if (pid > 0) return pid;
        if (pid < 0) {
            if (errno == EINTR) return -1;
            throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
        }
        if (g_signal && !children_told) return -1;
        if (Clock::now() >= next_report) {
            report_progress(b, running);
            next_report = Clock::now() + std::chrono::duration_cast<Clock::duration>(every);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
}

}  // namespace

std::vector<JobOutcome> run_jobs(const std::vector<RunJob>& jobs, const RunnerOptions& o, int& stop_signal) {
    JobBook b{jobs, o, outcomes_on_disk(jobs, o.retry_failed), std::vector<bool>(jobs.size(), false),
              std::vector<bool>(jobs.size(), false)};
    std::size_t not_needed = 0;
    for (std::size_t k = 0; k < jobs.size(); ++k) {
        not_needed += b.out[k].status == JobOutcome::not_needed;
        if (b.out[k].status == JobOutcome::not_run)
            b.pending[k] = true;
        else
            ++b.done;
    }
    if (b.done) b.say("%zu of %zu runs done before this session (cache)\n", b.done, jobs.size());
    if (not_needed)
        b.say("%zu settled bed(s) not settled again: every point that starts from them is done\n", not_needed);

    g_signal = 0;
    struct sigaction action {
    }, old_int{}, old_term{};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int);  // no SA_RESTART: waitpid returns on a signal
    sigaction(SIGTERM, &action, &old_term);

    for (const auto& j : jobs)
        if (j.depends >= 0) b.awaited[std::size_t(j.depends)] = true;
    std::map<pid_t, Running> running;
    bool told_children = false;
    Clock::time_point next_report = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                       std::chrono::duration<double>(60.0 * o.progress_every_minutes));
    for (;;) {
        if (g_signal && !told_children) {
            for (auto& [pid, r] : running) ::kill(pid, SIGTERM);
            told_children = true;
            b.say("stopping: %zu running runs write a checkpoint\n", running.size());
        }
        bool waiting_for_lock = false;
        std::vector<bool> busy(jobs.size(), false);  // locked by another session this round
        while (!g_signal && int(running.size()) < o.jobs) {
            const std::size_t next = next_job(b, busy);
            if (next == jobs.size()) break;
            const RunJob& job = jobs[next];
            DirLock claim;
            try {
                claim = DirLock::acquire(job.dir, ".lock", o.command + " (" + job.label + ")", false);
            } catch (const LockBusy&) {
                // Another figure session runs it now: leave it and look again later.
                waiting_for_lock = true;
                busy[next] = true;
                continue;
            }
            // Under the lock: it may have finished in another session meanwhile.
            b.out[next] = outcome_on_disk(job, o.retry_failed);
            if (b.out[next].status != JobOutcome::not_run) {
                b.pending[next] = false;
                ++b.done;
                continue;
            }
            prepare_job_dir(b, next);
            const bool resume = fs::exists(job.dir + "/checkpoint/state.ckpt");
            const pid_t pid = start_child(job, o);
            b.pending[next] = false;
            running[pid] = {next, std::move(claim), std::chrono::steady_clock::now()};
            b.say("%s %s\n", resume ? "resuming" : "started", job.label.c_str());
        }
        if (running.empty()) {
            bool any = false;
            for (bool p : b.pending) any = any || p;
            if (!any || g_signal) break;
            if (waiting_for_lock) {
                std::this_thread::sleep_for(std::chrono::milliseconds(500));
                continue;
            }
            break;  // nothing can start (cannot happen: dependencies run first)
        }
        int status = 0;
        const pid_t pid = wait_for_child(status, b, running, next_report, told_children);
        if (pid < 0) continue;  // a signal: the loop tells the children
        auto it = running.find(pid);
        if (it == running.end()) continue;
        const std::size_t k = it->second.job;
        b.out[k].wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start).count();
        DirLock claim = std::move(it->second.claim);  // held until the outcome is written
        running.erase(it);
        job_finished(b, k, WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
    }
    stop_signal = g_signal;
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    return b.out;
}

}  // namespace repose
