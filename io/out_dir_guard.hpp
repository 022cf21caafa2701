// What `repose run` may do to its --out directory before it writes there. A run owns only
// the files it writes (result.json, snapshots.pvd, snapshots/snapshot_NNNNN.vtp,
// settled_bed.vtp, theta_profile.csv, windows/*.json, renders/*, checkpoint/, its
// temporaries name.tmp.*, and a figure-set runner's scene.json, log.txt, failed.json, .lock); it
// never deletes anything else, and never follows a link out of the directory.
//  - a directory holding other files is refused unless --force (and even then only
//    repose's own files are removed);
//  - an interrupted run (a checkpoint) is never discarded by a fresh start: --resume it, or
//    --force to discard it;
//  - results of another scene are refused unless --force;
//  - what is removed is said.
#pragma once
#include <string>
#include <vector>

namespace repose {

struct OutDirCleanup {
    std::vector<std::string> removed;  // relative paths, for the message
};

// Throws std::runtime_error naming the directory, what it holds and the way out.
// scene_path: the scene file of this run (it may lie in the directory); keep: with resume,
// the snapshots already published, which stay.
OutDirCleanup prepare_out_dir(const std::string& dir, const std::string& scene_path, const std::string& scene_hash,
                              bool force, bool resume, std::size_t keep);

}  // namespace repose
