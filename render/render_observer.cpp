#include "render_observer.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

#include "io/vtk_lock.hpp"
#include "render/render_request.hpp"
#include "render/offscreen_canvas.hpp"
#include "render/video_encoder.hpp"

namespace repose {

struct RenderObserver::Output {
    std::unique_ptr<OffscreenCanvas> canvas;
    std::unique_ptr<VideoEncoder> encoder;
    Image last;
    bool style_fixed = false;
    int images = 0;
    std::vector<std::string> files;
};

std::vector<RenderJob> render_jobs(const std::vector<RenderRequest>& requests, const std::string& scene_name) {
    std::vector<RenderJob> jobs;
    std::map<std::string, int> seen;
    for (const auto& q : requests) {
        RenderJob j;
        j.view = parse_view(q.view);
        j.style.width_px = q.width_px;
        j.style.height_px = q.height_px;
        j.style.caption = q.caption;
        j.style.scene_name = scene_name;
        j.every_image = q.images == "every";
        j.last_image = q.images == "last";
        j.video = q.video;
        j.fps = q.fps;
        const int n = ++seen[q.view];
        j.name = n == 1 ? q.view : q.view + "_" + std::to_string(n);
        jobs.push_back(j);
    }
    return jobs;
}

RenderObserver::RenderObserver(std::vector<RenderJob> jobs, std::string out_dir, AngleMeterSpec profile_meter,
                               std::size_t queue_capacity)
    : jobs_(std::move(jobs)),
      out_dir_(std::move(out_dir)),
      meter_(profile_meter),
      capacity_(std::max<std::size_t>(1, queue_capacity)) {
    for (auto& j : jobs_) {
        outputs_.push_back(std::make_unique<Output>());
        needs_meter_ = needs_meter_ || j.view == View::profile;
        // Every view reads slices as the run's angle meter does.
        j.style.slice_width_m = profile_meter.slice_width_m;
        j.style.slice = profile_meter.slice;
        j.style.mirror_axis = profile_meter.mirror;
    }
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(out_dir_) / "renders", ec);
    if (ec) throw RenderError(out_dir_ + "/renders: cannot create the directory (" + ec.message() + ")");
    thread_ = std::thread([this] { work(); });
}

// Without on_finish (the run failed), nothing more is drawn and the videos are abandoned:
// no output of an unfinished run may look complete.
RenderObserver::~RenderObserver() { stop(false); }

void RenderObserver::stop(bool drain) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        closing_ = true;
        if (!drain) abandoned_ = true, queue_.clear();
    }
    not_empty_.notify_all();
    not_full_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void RenderObserver::on_snapshot(const Snapshot& snapshot) {
    const auto t0 = std::chrono::steady_clock::now();
    std::unique_lock<std::mutex> lock(mutex_);
    not_full_.wait(lock, [&] { return queue_.size() < capacity_ || error_ || closing_; });
    wait_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (error_) std::rethrow_exception(error_);
    queue_.push_back(snapshot);
    lock.unlock();
    not_empty_.notify_one();
}

void RenderObserver::work() {
    std::size_t index = 0;
    for (;;) {
        Snapshot s;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            not_empty_.wait(lock, [&] { return !queue_.empty() || closing_; });
            if (queue_.empty()) break;  // closing, and nothing left to draw
            s = std::move(queue_.front());
            queue_.pop_front();
        }
        not_full_.notify_one();
        try {
            draw(s, index++);
        } catch (...) {
            std::lock_guard<std::mutex> lock(mutex_);
            error_ = std::current_exception();
            queue_.clear();
            closing_ = true;
        }
        not_full_.notify_all();
        if (error_) break;
    }
    if (error_ || abandoned_) return;
    try {
        close_outputs();
    } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::current_exception();
    }
}

void RenderObserver::draw(const Snapshot& s, std::size_t index) {
    const auto t0 = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> vtk(vtk_mutex());
    if (needs_meter_) meter_.on_snapshot(s);
    const std::string dir = out_dir_ + "/renders/";
    for (std::size_t k = 0; k < jobs_.size(); ++k) {
        RenderJob& job = jobs_[k];
        Output& out = *outputs_[k];
        if (!out.style_fixed) {  // colour ranges and slices stay fixed for the whole series
            job.style = resolved_style(job.style, s);
            out.style_fixed = true;
        }
        if (!out.canvas) out.canvas = std::make_unique<OffscreenCanvas>(job.style.width_px, job.style.height_px);
        FrameInput in;
        if (job.view == View::profile) {
            in.profile = meter_.results();
            char text[96];
            std::snprintf(text, sizeof text, "t = %.3f - %.3f s (%zu snapshots)", meter_.first_time_s(), s.time_s,
                          meter_.snapshots());
            in.window_text = text;
        } else {
            in = prepare_frame(job.view, s, job.style);
        }
        Image image = render_view(*out.canvas, job.view, in, job.style);
        if (job.every_image) {
            char name[64];
            std::snprintf(name, sizeof name, "_%05zu.png", index);
            write_png(image, dir + job.name + name);
            ++out.images;
        }
        if (job.video) {
            if (!out.encoder)
                out.encoder = std::make_unique<VideoEncoder>(dir + job.name + ".mp4", job.style.width_px,
                                                             job.style.height_px, job.fps);
            out.encoder->add_frame(image);
        }
        if (job.last_image) out.last = std::move(image);
    }
    ++frames_;
    render_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void RenderObserver::close_outputs() {
    std::lock_guard<std::mutex> vtk(vtk_mutex());
    const std::string dir = out_dir_ + "/renders/";
    for (std::size_t k = 0; k < jobs_.size(); ++k) {
        Output& out = *outputs_[k];
        if (jobs_[k].last_image && !out.last.rgb.empty()) {
            write_png(out.last, dir + jobs_[k].name + ".png");
            out.files.push_back("renders/" + jobs_[k].name + ".png");
        }
        if (jobs_[k].every_image && out.images) out.files.push_back("renders/" + jobs_[k].name + "_*.png");
        if (out.encoder) {
            out.encoder->finish();
            out.files.push_back("renders/" + jobs_[k].name + ".mp4");
        }
    }
}

void RenderObserver::on_finish() {
    if (finished_) return;
    finished_ = true;
    stop(true);
    if (error_) std::rethrow_exception(error_);
}

nlohmann::json RenderObserver::outputs() const {
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t k = 0; k < jobs_.size(); ++k) {
        const Output& out = *outputs_[k];
        list.push_back({{"view", view_name(jobs_[k].view)},
                        {"files", out.files},
                        {"frames", frames_},
                        {"video_frames", out.encoder ? out.encoder->frames() : 0},
                        {"width_px", jobs_[k].style.width_px},
                        {"height_px", jobs_[k].style.height_px}});
    }
    return {{"renders", list}, {"render_seconds", render_s_}, {"engine_wait_seconds", wait_s_}};
}

}  // namespace repose
