// The observer that writes the snapshot stream to DIR/snapshots/*.vtp and DIR/snapshots.pvd.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "engine/snapshot.hpp"

namespace repose {

class SnapshotWriter : public SnapshotObserver {
public:
    // scene_hash: written into every snapshot (field data), so that a file says whose it is.
    explicit SnapshotWriter(std::string out_dir, std::string scene_hash = {})
        : out_dir_(std::move(out_dir)), scene_hash_(std::move(scene_hash)) {}
    void on_snapshot(const Snapshot& snapshot) override;
    void on_finish() override;  // writes the .pvd index
    std::size_t count() const { return entries_.size(); }
    // Takes a snapshot already on disk (a resumed run) into the index without writing it.
    void adopt(double time_s) { entries_.emplace_back(time_s, file_name(entries_.size())); }
    static std::string file_name(std::size_t index);  // "snapshots/snapshot_00042.vtp"
    const std::string& directory() const { return out_dir_; }

private:
    std::string out_dir_, scene_hash_;
    std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace repose
