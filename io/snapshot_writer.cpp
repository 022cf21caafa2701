#include "snapshot_writer.hpp"

#include <cstdio>

#include "snapshot_vtp.hpp"

namespace repose {

void SnapshotWriter::on_snapshot(const Snapshot& snapshot) {
    char name[64];
    std::snprintf(name, sizeof name, "snapshots/snapshot_%05zu.vtp", entries_.size());
    write_snapshot_vtp(snapshot, out_dir_ + "/" + name);
    entries_.emplace_back(snapshot.time_s, name);
}

void SnapshotWriter::on_finish() { write_pvd(out_dir_ + "/snapshots.pvd", entries_); }

}  // namespace repose
