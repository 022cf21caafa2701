// What a scene asks the renderer to make during a run: plain data, read by
// render/render_observer.hpp; the scene parser checks the view against view_names().
#pragma once
#include <string>
#include <vector>

namespace repose {

// An image series or video that the renderer makes from the snapshot stream during the
// run (render/render_observer.hpp). Plain data: the engine never draws.
struct RenderRequest {
    std::string view = "endcap";  // endcap, middle, 3d, profile
    int width_px = 1280, height_px = 720;
    std::string images = "last";  // "every" snapshot, the "last" one, or "none"
    bool video = false;           // an H.264 MP4 of every snapshot
    double fps = 10;
    bool caption = true;
};

// The views a render request may name, in the order the docs list them.
inline const std::vector<std::string>& render_view_names() {
    static const std::vector<std::string> names = {"endcap", "middle", "3d", "profile"};
    return names;
}

}  // namespace repose
