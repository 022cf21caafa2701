// `repose render`, `repose video` and `repose bench-render`: run/render_saved_run, and the
// render bench's numbers printed.
#include <cstdio>

#include "commands.hpp"
#include "run/render_saved_run.hpp"

namespace repose {

// A run directory or snapshot that cannot be drawn (missing, damaged, of no surface), or a
// view that does not exist, is bad input: exit 2, as docs/long-runs.md says.
int render_command(const RenderOptions& o) {
    try {
        render_saved_image(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "repose: error: %s\n", e.what());
        return 2;
    }
    return 0;
}

int video_command(const RenderOptions& o) {
    try {
        render_saved_video(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "repose: error: %s\n", e.what());
        return 2;
    }
    return 0;
}

int render_bench_command(const RenderBenchOptions& o) {
    const nlohmann::json out = bench_render(o);
    const auto& views = out["views"];
    const auto& video = out["video_path"];
    if (o.json) {
        std::printf("%s\n", out.dump().c_str());
    } else {
        std::printf("render bench: %zu grains (synthetic bed), %dx%d, %d frames per view\n",
                    out["particles"].get<std::size_t>(), out["width_px"].get<int>(), out["height_px"].get<int>(),
                    o.frames);
        for (auto it = views.begin(); it != views.end(); ++it)
            std::printf("  %-8s %6.1f frames/s  (first frame %.2f s, PNG %.3f s)\n", it.key().c_str(),
                        it.value()["frames_per_second"].get<double>(), it.value()["first_frame_seconds"].get<double>(),
                        it.value()["png_encode_seconds"].get<double>());
        for (auto it = video.begin(); it != video.end(); ++it)
            std::printf("  video path, %-6s (render + ffmpeg H.264, start to finished file): %.1f frames/s\n",
                        it.key().c_str(), it.value()["frames_per_second"].get<double>());
    }
    return 0;
}

}  // namespace repose
