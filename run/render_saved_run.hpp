// `repose render`, `repose video` and `repose bench-render` as library code
// (run/render_saved_run.cpp). Bad requests throw std::invalid_argument naming the option.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace repose {

struct SavedRunRender {
    std::string path;  // a run directory or one snapshot .vtp
    std::string view = "endcap";
    std::string size = "1280x720";
    std::string out_path;  // .png (render) or .mp4 (video)
    bool no_caption = false;
    long index = -1;  // render: which snapshot of a run (default the last)
    double fps = 10;  // video
    bool quiet = false;
};
// One snapshot (or, for the profile view, the whole run's window) as a PNG, written atomically.
void render_saved_image(const SavedRunRender& request);
// Every snapshot of the run as a frame of an H.264 video.
void render_saved_video(const SavedRunRender& request);

struct RenderBenchSettings {
    long grains = 30000;
    std::string size = "1280x720";
    int frames = 10;
};
// Frames per second of each view and of the video path, on a synthetic bed.
nlohmann::json bench_render(const RenderBenchSettings& settings);

}  // namespace repose
