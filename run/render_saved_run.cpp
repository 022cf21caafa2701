// `repose render`, `repose video` and `repose bench-render` as library code: images and
// videos of a saved run's snapshots, and the renderer's speed.
#include "render_saved_run.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "analysis/angle_meter.hpp"
#include "analysis/slice_angle.hpp"
#include "io/run_directory.hpp"
#include "io/snapshot_vtp.hpp"
#include "render/offscreen_canvas.hpp"
#include "render/synthetic_snapshot.hpp"
#include "render/video_encoder.hpp"
#include "render/views.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

struct Size {
    int width = 0, height = 0;
};

Size parse_size(const std::string& text, bool even) {
    Size s;
    char extra = 0;
    if (std::sscanf(text.c_str(), "%dx%d%c", &s.width, &s.height, &extra) != 2 || s.width < 16 || s.height < 16 ||
        s.width > 8192 || s.height > 8192)
        throw std::invalid_argument("--size " + text +
                                    ": expected WIDTHxHEIGHT in pixels, each 16-8192 (e.g. 1280x720)");
    if (even && (s.width % 2 || s.height % 2))
        throw std::invalid_argument("--size " + text + ": H.264 video needs an even number of pixels each way");
    return s;
}

// The output file must have the right extension and a writable directory; it is written
// atomically, so nothing is left behind on failure.
void check_out_path(const std::string& path, const char* extension) {
    const fs::path p(path);
    if (p.extension() != extension)
        throw std::invalid_argument("--out " + path + ": expected a file name ending in " + extension);
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (!fs::is_directory(dir))
        throw std::invalid_argument("--out " + path + ": the directory " + dir.string() + " does not exist");
    if (::access(dir.c_str(), W_OK) != 0)
        throw std::invalid_argument("--out " + path + ": the directory " + dir.string() + " is not writable");
}

// The style a run was measured with: its scene's name and analysis settings.
ViewStyle style_for(const SavedRunRender& o, Size size) {
    ViewStyle st;
    st.width_px = size.width;
    st.height_px = size.height;
    st.caption = !o.no_caption;
    const nlohmann::json scene = run_scene(o.path);
    st.scene_name = scene.value("name", fs::path(o.path).stem().string());
    st.mirror_axis = scene.value("drum", nlohmann::json::object()).value("axial_boundary", "caps") == "mirror";
    if (scene.contains("analysis")) {
        const auto& a = scene["analysis"];
        st.slice_width_m = a.value("slice_width_m", 0.0);
        st.slice.column_width_m = a.value("column_width_m", 0.0);
        st.slice.chord_fraction = a.value("chord_fraction", 0.6);
        st.slice.s_shape_threshold_deg = a.value("s_shape_threshold_deg", 5.0);
    }
    return st;
}

Snapshot read_checked(const std::string& file) {
    Snapshot s = read_snapshot_vtp(file);
    if (s.size() == 0) throw std::runtime_error(file + ": the snapshot has no grains");
    const std::string why = gravity_problem(s);
    if (!why.empty()) throw std::runtime_error(file + ": " + why);
    return s;
}

std::string window_text(const AngleMeter& meter, double last_time_s) {
    char text[96];
    std::snprintf(text, sizeof text, "t = %.3f - %.3f s (%zu snapshots)", meter.first_time_s(), last_time_s,
                  meter.snapshots());
    return text;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void render_saved_image(const SavedRunRender& o) {
    const View view = parse_view(o.view);
    const Size size = parse_size(o.size, false);
    check_out_path(o.out_path, ".png");
    const auto files = snapshot_files(o.path);
    if (o.index >= long(files.size()))
        throw std::invalid_argument("--index " + std::to_string(o.index) + ": the run has " +
                                    std::to_string(files.size()) + " snapshots (0-" + std::to_string(files.size() - 1) +
                                    ")");
    ViewStyle style = style_for(o, size);
    OffscreenCanvas canvas(size.width, size.height);
    Image image;
    if (view == View::profile && o.index < 0) {  // the whole window of a run
        Snapshot first = read_checked(files.front());
        style = resolved_style(style, first);
        AngleMeter meter({style.slice_width_m, style.slice, style.mirror_axis});
        meter.on_snapshot(first);
        double last_time = first.time_s;
        for (std::size_t i = 1; i < files.size(); ++i) {
            Snapshot s = read_checked(files[i]);
            check_same_series(first, s, files.front(), files[i]);
            meter.on_snapshot(s);
            last_time = s.time_s;
        }
        FrameInput in;
        in.profile = meter.results();
        in.window_text = window_text(meter, last_time);
        image = render_view(canvas, view, in, style);
    } else {
        const Snapshot s = read_checked(files[o.index < 0 ? files.size() - 1 : std::size_t(o.index)]);
        image = render_view(canvas, view, prepare_frame(view, s, style), style);
    }
    write_png(image, o.out_path);
    if (!o.quiet)
        std::fprintf(stderr, "repose: wrote %s (%s view, %dx%d)\n", o.out_path.c_str(), view_name(view).c_str(),
                     size.width, size.height);
}

void render_saved_video(const SavedRunRender& o) {
    const View view = parse_view(o.view);
    const Size size = parse_size(o.size, true);
    check_out_path(o.out_path, ".mp4");
    if (!(o.fps > 0))
        throw std::invalid_argument("--fps " + std::to_string(o.fps) + ": expected a positive frame rate");
    const auto files = snapshot_files(o.path);
    ViewStyle style = style_for(o, size);
    OffscreenCanvas canvas(size.width, size.height);
    VideoEncoder encoder(o.out_path, size.width, size.height, o.fps);
    std::unique_ptr<AngleMeter> meter;
    const bool tty = !o.quiet && ::isatty(STDERR_FILENO);
    const auto t0 = std::chrono::steady_clock::now();
    Snapshot first;
    for (std::size_t i = 0; i < files.size(); ++i) {
        const Snapshot s = read_checked(files[i]);
        if (i == 0) style = resolved_style(style, s);  // colour ranges fixed for the whole video
        if (i == 0)
            first = s;
        else
            check_same_series(first, s, files.front(), files[i]);
        FrameInput in;
        if (view == View::profile) {  // the profile over the window so far
            if (!meter)
                meter =
                    std::make_unique<AngleMeter>(AngleMeterSpec{style.slice_width_m, style.slice, style.mirror_axis});
            meter->on_snapshot(s);
            in.profile = meter->results();
            in.window_text = window_text(*meter, s.time_s);
        } else {
            in = prepare_frame(view, s, style);
        }
        encoder.add_frame(render_view(canvas, view, in, style));
        if (tty) {
            std::fprintf(stderr, "\r\033[K[video] frame %zu / %zu, %.1f frames/s", i + 1, files.size(),
                         double(i + 1) / seconds_since(t0));
            std::fflush(stderr);
        }
    }
    encoder.finish();
    if (tty) std::fprintf(stderr, "\r\033[K");
    if (!o.quiet)
        std::fprintf(stderr, "repose: wrote %s (%d frames, %dx%d, %.3g fps, %.3g s of video; %.1f frames/s)\n",
                     o.out_path.c_str(), encoder.frames(), size.width, size.height, o.fps, encoder.frames() / o.fps,
                     encoder.frames() / seconds_since(t0));
}

nlohmann::json bench_render(const RenderBenchSettings& o) {
    const Size size = parse_size(o.size, true);
    if (o.frames < 2) throw std::invalid_argument("--frames " + std::to_string(o.frames) + ": expected at least 2");
    SyntheticBed bed;
    bed.length_m = synthetic_length_for(bed, std::size_t(o.grains));
    Snapshot base = synthetic_snapshot(bed);
    // Frames that differ: the grains move along their velocities between frames.
    auto frame_snapshot = [&](int k) {
        Snapshot s = base;
        const double dt = 0.002 * k;
        for (std::size_t i = 0; i < s.size(); ++i) s.position_m[i] += s.velocity_m_s[i] * dt;
        s.time_s += dt;
        return s;
    };
    ViewStyle style;
    style.width_px = size.width;
    style.height_px = size.height;
    style.scene_name = "bench";
    style = resolved_style(style, base);
    OffscreenCanvas canvas(size.width, size.height);
    nlohmann::json views = nlohmann::json::object();
    std::vector<Snapshot> snaps;
    for (int k = 0; k < o.frames; ++k) snaps.push_back(frame_snapshot(k));
    for (View view : {View::endcap, View::middle, View::surface_3d, View::profile}) {
        const auto w0 = std::chrono::steady_clock::now();
        Image first = render_view(canvas, view, prepare_frame(view, snaps[0], style), style);  // shaders compile here
        const double warm_up = seconds_since(w0);
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 1; k < o.frames; ++k)
            render_view(canvas, view, prepare_frame(view, snaps[std::size_t(k)], style), style);
        const double render_s = seconds_since(t0) / (o.frames - 1);
        const auto p0 = std::chrono::steady_clock::now();
        const std::string png = encode_png(first);
        const double png_s = seconds_since(p0);
        views[view_name(view)] = {{"frames_per_second", 1 / render_s},
                                  {"seconds_per_frame", render_s},
                                  {"first_frame_seconds", warm_up},
                                  {"png_encode_seconds", png_s},
                                  {"png_bytes", png.size()}};
    }
    // The whole video path: render, pipe, encode, finish; the lightest and the heaviest view.
    const fs::path dir = fs::temp_directory_path() / ("repose-bench-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    nlohmann::json video = nlohmann::json::object();
    for (View view : {View::endcap, View::surface_3d}) {
        const std::string mp4 = (dir / (view_name(view) + ".mp4")).string();
        const auto v0 = std::chrono::steady_clock::now();
        {
            VideoEncoder encoder(mp4, size.width, size.height, 10);
            for (int k = 0; k < o.frames; ++k)
                encoder.add_frame(render_view(canvas, view, prepare_frame(view, snaps[std::size_t(k)], style), style));
            encoder.finish();
        }
        const double video_s = seconds_since(v0);
        video[view_name(view)] = {{"frames_per_second", o.frames / video_s}, {"mp4_bytes", fs::file_size(mp4)}};
    }
    fs::remove_all(dir);
    nlohmann::json out = {{"particles", base.size()}, {"width_px", size.width}, {"height_px", size.height},
                          {"frames", o.frames},       {"views", views},         {"video_path", video}};
    return out;
}

}  // namespace repose
