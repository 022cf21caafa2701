// What `repose run` may do to its --out directory before it writes there. A run owns only
// the files its directory's manifest records as repose's (io/run_manifest.hpp: by record,
// name, size and checksum, never by name alone); it never deletes anything else, and never
// follows a link out of the directory.
//  - a directory holding files repose did not write is refused unless --force (and even then
//    those files are kept);
//  - a file repose did not write (or one changed since it wrote it) where a run writes
//    (result.json, snapshots/, checkpoint/, ...) is refused even with --force: it is named,
//    and kept;
//  - an interrupted run (a checkpoint of repose's) is never discarded by a fresh start:
//    --resume it, or --force to discard it;
//  - results of another scene are refused unless --force;
//  - what is removed is said, and recorded.
#pragma once
#include <string>
#include <vector>

#include "io/run_manifest.hpp"

namespace repose {

struct OutDirCleanup {
    std::vector<std::string> removed;  // relative paths, for the message
    RunManifest manifest;              // as it was before the clean-up (the run it records)
};

// Throws std::runtime_error naming the directory, what it holds and the way out. On success
// the directory is open for recording (open_manifest): the caller closes it when it stops
// writing there. scene_path: the scene file of this run (it may lie in the directory); keep:
// with resume, the snapshots already published, which stay.
OutDirCleanup prepare_out_dir(const std::string& dir, const std::string& scene_path, const std::string& scene_hash,
                              bool force, bool resume, std::size_t keep);

// Removes what the manifest records as repose's under DIR/sub (and the folders left
// empty), nothing else: a finished run's checkpoint/.
void remove_own_files(const std::string& dir, const std::string& sub);

// The files of a run directory that are its bookkeeping, not its output: the manifest (and
// its temporary) and lock files (repose's by what they hold).
bool is_bookkeeping_file(const std::string& path);

inline constexpr const char* kRunLockName = ".repose-run.lock";

}  // namespace repose
