// The observer that writes the snapshot stream to DIR/snapshots/*.vtp and DIR/snapshots.pvd.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "engine/snapshot.hpp"

namespace repose {

class SnapshotWriter : public SnapshotObserver {
public:
    explicit SnapshotWriter(std::string out_dir) : out_dir_(std::move(out_dir)) {}
    void on_snapshot(const Snapshot& snapshot) override;
    void on_finish() override;  // writes the .pvd index
    std::size_t count() const { return entries_.size(); }

private:
    std::string out_dir_;
    std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace repose
