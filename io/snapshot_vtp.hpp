// Snapshots as VTK XML PolyData (.vtp) that ParaView opens directly, and the .pvd index
// that makes a directory of them a time series. Points are grain centres (m); point data
// id, diameter (m), velocity (m/s); field data describe the drum, so one file stands alone.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "engine/snapshot.hpp"

namespace repose {

// How the arrays are stored. repose writes appended raw zlib blocks; the others are what
// VTK's own writer makes (its default, and ParaView's, is appended base64 with zlib), kept
// here so that exports and the reader's tests use VTK's writer itself.
enum class VtpEncoding {
    appended_raw_zlib,
    appended_raw,
    appended_base64_zlib,
    appended_base64,
    inline_base64_zlib,
    inline_base64,
    ascii
};

void write_snapshot_vtp(const Snapshot& snapshot, const std::string& path,
                        VtpEncoding encoding = VtpEncoding::appended_raw_zlib);  // atomic
// Throws std::runtime_error naming the file and what is missing or wrong.
Snapshot read_snapshot_vtp(const std::string& path);
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& time_and_file);

}  // namespace repose
