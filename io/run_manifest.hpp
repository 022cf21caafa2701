// What repose wrote in a run directory, by record rather than by name (as a build system's
// output records are): DIR/.repose-manifest holds a header line, then one JSON record a line:
//
//   {"format": "repose run directory manifest", "version": 1}
//   {"run": "5f0c...", "scene_hash": "...", "started_utc": "..."}   a run started here
//   {"tmp": "snapshots/snapshot_00003.vtp.tmp.412.7"}                 a temporary is being written
//   {"file": "snapshots/snapshot_00003.vtp", "size": 81234, "crc32": "1c291ca3", "adler32": "..."}
//   {"growing": "log.txt"}                                            appended to by a process
//   {"gone": "result.json"}                                           removed by repose
//
// A file is repose's when its content on disk is one a record names (size, CRC-32 and
// Adler-32: a checkpoint ends with its own CRC-32, which makes its CRC-32 a constant), or a
// record calls it a temporary or a growing log; clean-up and overwrite touch nothing else.
// Records are appended (one write each, O_APPEND), so a process killed at any moment leaves a
// manifest that still names every file it had begun; a torn last line is ignored, which can
// only make a file look foreign (kept), never owned.
//
// While a directory is open (open_manifest), every file io/atomic_file commits under it from
// this process is recorded: the record is appended before the rename, so no file can be in
// place without one.
#pragma once
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace repose {

inline constexpr const char* kManifestName = ".repose-manifest";

class RunManifest {
public:
    // DIR's manifest; without one, present() is false and nothing is owned. Throws naming
    // the file when it exists but is not a repose manifest.
    static RunManifest read(const std::string& dir);

    bool present() const { return present_; }
    const std::string& run_id() const { return run_id_; }  // the last run started here, or ""
    const std::string& scene_hash() const { return scene_hash_; }

    enum class Owned {
        no,          // no record names it: a file repose did not write
        changed,     // recorded, but its content is none that repose wrote (edited, replaced)
        intact,      // its content is one repose wrote
        any_content  // a temporary or a growing log of repose's
    };
    // `relative`: a path inside the directory, as recorded ("snapshots/snapshot_00000.vtp").
    Owned owned(const std::string& relative) const;
    bool is_repose(const std::string& relative) const {
        const Owned o = owned(relative);
        return o == Owned::intact || o == Owned::any_content;
    }
    // Every path a record names (whether or not it is still there).
    std::vector<std::string> recorded_paths() const;

private:
    struct Content {
        std::uint64_t size;
        std::uint32_t crc32, adler32;
        bool operator<(const Content& o) const {
            return std::tie(size, crc32, adler32) < std::tie(o.size, o.crc32, o.adler32);
        }
    };
    bool present_ = false;
    std::string dir_, run_id_, scene_hash_;
    std::map<std::string, std::set<Content>> files_;
    std::set<std::string> any_content_;
};

// A new run id: 16 hex digits from the system's random source.
std::string new_run_id();
// CRC-32 (and Adler-32) and size of a file; false when it cannot be read.
bool file_crc32(const std::string& path, std::uint64_t& size, std::uint32_t& crc32);
bool file_sums(const std::string& path, std::uint64_t& size, std::uint32_t& crc32, std::uint32_t& adler32);
std::string crc32_hex(std::uint32_t crc32);
std::uint32_t crc32_of_bytes(const std::string& bytes);

// Opens DIR for recording in this process (creating the manifest if there is none). Calls
// nest: each open needs a close.
void open_manifest(const std::string& dir);
void close_manifest(const std::string& dir);
// Appends a run record: the run this directory now holds (its checkpoints must carry this id).
void manifest_start_run(const std::string& dir, const std::string& run_id, const std::string& scene_hash);
// Records of files this process handles outside io/atomic_file; `path` may lie in no open
// directory (then nothing is recorded).
void manifest_note_temporary(const std::string& path);
void manifest_note_file(const std::string& path);  // its current content (after a rename into place)
void manifest_note_growing(const std::string& path);
void manifest_note_removed(const std::string& path);
// io/atomic_file's commit of `temporary` to `path`: records the content, before the rename.
void manifest_note_commit(const std::string& temporary, const std::string& path);
// Rewrites DIR's manifest with only what is still there and still repose's (a finished run).
void compact_manifest(const std::string& dir);
// Whether `path` is a repose manifest or the temporary of one (by its header line).
bool is_manifest_file(const std::string& path);

}  // namespace repose
