// H.264 MP4 through Debian's ffmpeg program: frames go down a pipe as raw RGB and ffmpeg
// (libx264) writes a temporary file beside the target, renamed into place only when the
// encoder exits cleanly, so a failed or interrupted video never looks complete.
// Why the program and not libavcodec: its command line is stable across Debian releases
// while the libraries' API is not; it encodes in its own process, in parallel with the
// rendering, with no threading code here; and an encoder crash cannot take a long
// simulation down with it. The cost is one copy of each frame through a pipe (2.7 MB at
// 1280x720), a millisecond or so.
#pragma once
#include <string>
#include <sys/types.h>

#include "render/image.hpp"

namespace repose {

class VideoEncoder {
public:
    // Throws RenderError if ffmpeg is missing or will not start.
    VideoEncoder(std::string path, int width_px, int height_px, double fps);
    ~VideoEncoder();  // unfinished: stops ffmpeg and removes the temporary file
    VideoEncoder(const VideoEncoder&) = delete;
    VideoEncoder& operator=(const VideoEncoder&) = delete;

    void add_frame(const Image& frame);  // the size given at construction
    void finish();                       // waits for ffmpeg; throws with its messages on failure
    int frames() const { return frames_; }

private:
    void abandon();
    std::string path_, temporary_, log_;
    int width_, height_, frames_ = 0;
    int pipe_fd_ = -1;
    pid_t pid_ = -1;
};

// ffmpeg's path, or empty when it is not installed.
std::string find_ffmpeg();

}  // namespace repose
