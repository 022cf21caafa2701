#include "snapshot_writer.hpp"

#include <cstdio>

#include "snapshot_vtp.hpp"

namespace repose {

std::string SnapshotWriter::file_name(std::size_t index) {
    char name[64];
    std::snprintf(name, sizeof name, "snapshots/snapshot_%05zu.vtp", index);
    return name;
}

void SnapshotWriter::on_snapshot(const Snapshot& snapshot) {
    const std::string name = file_name(entries_.size());
    write_snapshot_vtp(snapshot, out_dir_ + "/" + name, VtpEncoding::appended_raw_zlib, scene_hash_);
    entries_.emplace_back(snapshot.time_s, name);
}

void SnapshotWriter::on_finish() { write_pvd(out_dir_ + "/snapshots.pvd", entries_); }

}  // namespace repose
