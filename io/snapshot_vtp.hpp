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

// Atomic. `scene_hash` (else the snapshot's own) is written as field data "scene_hash": the
// scene the state came from.
void write_snapshot_vtp(const Snapshot& snapshot, const std::string& path,
                        VtpEncoding encoding = VtpEncoding::appended_raw_zlib, const std::string& scene_hash = {});
// Throws std::runtime_error naming the file and what is missing or wrong.
// Refused as damaged: drum lengths outside 1e-6 - 1e3 m, non-finite numbers, a diameter not
// below the drum's, a grain more than a diameter outside the drum.
Snapshot read_snapshot_vtp(const std::string& path);
// Throws unless `s` can be a later snapshot of the run `first` came from (the same drum and
// grain count): a series measured or rendered as one must be one.
void check_same_series(const Snapshot& first, const Snapshot& s, const std::string& first_path,
                       const std::string& path);
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& time_and_file);
// A .pvd index's datasets, (timestep, file) in its order (files relative to the index, as
// written); throws naming the file when it cannot be read or a dataset lacks either.
std::vector<std::pair<double, std::string>> read_pvd(const std::string& path);

}  // namespace repose
