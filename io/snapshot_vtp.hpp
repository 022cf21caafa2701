// Snapshots as VTK XML PolyData (.vtp) that ParaView opens directly, and the .pvd index
// that makes a directory of them a time series. Points are grain centres (m); point data
// id, diameter (m), velocity (m/s); field data describe the drum, so one file stands alone.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "engine/snapshot.hpp"

namespace repose {

void write_snapshot_vtp(const Snapshot& snapshot, const std::string& path);  // atomic
// Throws std::runtime_error naming the file and what is missing or wrong.
Snapshot read_snapshot_vtp(const std::string& path);
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& time_and_file);

}  // namespace repose
