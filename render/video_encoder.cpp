#include "video_encoder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/run_manifest.hpp"
#include "render/offscreen_canvas.hpp"

extern char** environ;

namespace repose {

std::string find_ffmpeg() {
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "/usr/bin:/bin");
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
        const std::string candidate = (dir.empty() ? "." : dir) + "/ffmpeg";
        if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    return {};
}

VideoEncoder::VideoEncoder(std::string path, int width_px, int height_px, double fps)
    : path_(std::move(path)), width_(width_px), height_(height_px) {
    const std::string ffmpeg = find_ffmpeg();
    if (ffmpeg.empty()) throw RenderError("ffmpeg is not installed (Debian package ffmpeg); cannot write " + path_);
    if (width_px % 2 || height_px % 2)
        throw RenderError("video size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                          ": H.264 needs an even number of pixels each way");
    temporary_ = temporary_path_for(path_);
    log_ = temporary_ + ".log";
    manifest_note_temporary(log_);  // ffmpeg's messages, removed with the temporary
    // A dead encoder must show up as an error from write(), not kill the whole run.
    ::signal(SIGPIPE, SIG_IGN);

    int fds[2];
    if (::pipe(fds) != 0) throw RenderError(std::string("cannot open a pipe to ffmpeg: ") + std::strerror(errno));
    ::fcntl(fds[1], F_SETFD, FD_CLOEXEC);
    char size[32], rate[32];
    std::snprintf(size, sizeof size, "%dx%d", width_px, height_px);
    std::snprintf(rate, sizeof rate, "%.6g", fps);
    std::vector<std::string> args = {ffmpeg,    "-hide_banner", "-loglevel",  "error",  "-nostdin", "-y",
                                     "-f",      "rawvideo",     "-pix_fmt",   "rgb24",  "-s",       size,
                                     "-r",      rate,           "-i",         "pipe:0", "-an",      "-c:v",
                                     "libx264", "-preset",      "veryfast",   "-crf",   "20",       "-pix_fmt",
                                     "yuv420p", "-movflags",    "+faststart", "-f",     "mp4",      temporary_};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    // "-nostdin" keeps ffmpeg from reading keys; the frames arrive through pipe:0.
    const int rc = posix_spawn(&pid_, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[0]);
    if (rc != 0) {
        ::close(fds[1]);
        pid_ = -1;
        throw RenderError("cannot start " + ffmpeg + ": " + std::strerror(rc));
    }
    pipe_fd_ = fds[1];
}

void VideoEncoder::add_frame(const Image& frame) {
    if (pipe_fd_ < 0) throw RenderError(path_ + ": the encoder is closed");
    if (frame.width != width_ || frame.height != height_)
        throw RenderError(path_ + ": frame of " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                          " px in a " + std::to_string(width_) + "x" + std::to_string(height_) + " video");
    const char* p = reinterpret_cast<const char*>(frame.rgb.data());
    std::size_t left = frame.rgb.size();
    while (left > 0) {
        const ssize_t n = ::write(pipe_fd_, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            std::ifstream in(log_);
            std::string messages((std::istreambuf_iterator<char>(in)), {});
            abandon();
            throw RenderError(path_ + ": ffmpeg stopped taking frames" + (messages.empty() ? "" : ": " + messages));
        }
        p += n;
        left -= std::size_t(n);
    }
    ++frames_;
}

void VideoEncoder::finish() {
    if (pipe_fd_ < 0) throw RenderError(path_ + ": the encoder is closed");
    ::close(pipe_fd_);
    pipe_fd_ = -1;
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {}
    pid_ = -1;
    std::ifstream in(log_);
    std::string messages((std::istreambuf_iterator<char>(in)), {});
    std::error_code ec;
    std::filesystem::remove(log_, ec);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || frames_ == 0) {
        std::filesystem::remove(temporary_, ec);
        throw RenderError(path_ + ": ffmpeg failed" + (frames_ == 0 ? " (no frames)" : "") +
                          (messages.empty() ? "" : ": " + messages));
    }
    commit_temporary(temporary_, path_);
}

void VideoEncoder::abandon() {
    if (pipe_fd_ >= 0) ::close(pipe_fd_);
    pipe_fd_ = -1;
    if (pid_ > 0) {
        ::kill(pid_, SIGTERM);
        int status;
        ::waitpid(pid_, &status, 0);
        pid_ = -1;
    }
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
    std::filesystem::remove(log_, ec);
}

VideoEncoder::~VideoEncoder() {
    if (pipe_fd_ >= 0 || pid_ > 0) abandon();
}

}  // namespace repose
