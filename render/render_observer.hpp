// The renderer as an observer of the snapshot stream: snapshots are copied into a bounded
// queue and drawn on a thread of their own, so rendering overlaps stepping; when the queue is
// full the engine waits (memory stays bounded, and the wait is measured). Each job makes PNGs
// (of every snapshot or of the last) and/or an MP4 under DIR/renders/.
#pragma once
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "analysis/angle_meter.hpp"
#include "engine/snapshot.hpp"
#include "render/views.hpp"

namespace repose {

struct RenderJob {
    View view = View::endcap;
    ViewStyle style;
    bool every_image = false, last_image = true, video = false;
    double fps = 10;
    std::string name;  // file stem under renders/
};

class RenderObserver : public SnapshotObserver {
public:
    RenderObserver(std::vector<RenderJob> jobs, std::string out_dir, AngleMeterSpec profile_meter,
                   std::size_t queue_capacity = 3);
    ~RenderObserver() override;
    void on_snapshot(const Snapshot& snapshot) override;  // rethrows a rendering error
    void on_finish() override;                            // drains the queue, closes the videos
    // The files made, for result.json (after on_finish).
    nlohmann::json outputs() const;
    double engine_wait_seconds() const { return wait_s_; }

private:
    void work();
    void draw(const Snapshot& s, std::size_t index);
    void close_outputs();
    void stop(bool drain);

    struct Output;
    std::vector<RenderJob> jobs_;
    std::vector<std::unique_ptr<Output>> outputs_;
    std::string out_dir_;
    AngleMeter meter_;
    bool needs_meter_ = false;
    std::size_t capacity_;
    std::deque<Snapshot> queue_;
    std::mutex mutex_;
    std::condition_variable not_full_, not_empty_;
    bool closing_ = false, finished_ = false, abandoned_ = false;
    std::exception_ptr error_;
    double wait_s_ = 0, render_s_ = 0;
    std::size_t frames_ = 0;
    std::thread thread_;
};

// Jobs from the scene's output.renders (names unique: a repeated view gets _2, _3, ...).
std::vector<RenderJob> render_jobs(const std::vector<struct RenderRequest>& requests, const std::string& scene_name);

}  // namespace repose
