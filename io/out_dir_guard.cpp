#include "out_dir_guard.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "io/dir_lock.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

bool is_temporary(const std::string& rel) {
    return fs::path(rel).filename().string().find(".tmp.") != std::string::npos;
}

// snapshot_NNNNN.vtp -> NNNNN; -1 for any other name.
long snapshot_index(const fs::path& p) {
    const std::string name = p.filename().string();
    if (name.size() != 18 || name.rfind("snapshot_", 0) != 0 || p.extension() != ".vtp") return -1;
    const std::string digits = name.substr(9, 5);
    if (digits.find_first_not_of("0123456789") != std::string::npos) return -1;
    return std::strtol(digits.c_str(), nullptr, 10);
}

const char* kOwnedDirs[] = {"snapshots", "renders", "windows", "checkpoint"};

// Whether a run would write at `rel` (relative to its directory): a file of another origin
// there would be overwritten or deleted, so it is refused even with --force.
bool where_a_run_writes(const std::string& rel) {
    const fs::path p(rel);
    const std::string first = p.begin()->string();
    if (rel == "result.json" || rel == "snapshots.pvd" || rel == "settled_bed.vtp" || rel == "theta_profile.csv" ||
        rel == "drum.vtp")
        return true;
    if (first == "snapshots") return snapshot_index(p) >= 0 || is_temporary(rel);
    return first == "windows" || first == "renders" || first == "checkpoint";
}

std::string listed(const std::vector<std::string>& names) {
    std::string list;
    for (std::size_t k = 0; k < names.size() && k < 5; ++k) list += (k ? ", " : "") + names[k];
    if (names.size() > 5) list += ", ... (" + std::to_string(names.size()) + " in all)";
    return list;
}

}  // namespace

bool is_bookkeeping_file(const std::string& path) {
    const std::string name = fs::path(path).filename().string();
    if (name == kManifestName || name.rfind(std::string(kManifestName) + ".tmp.", 0) == 0)
        return is_manifest_file(path);
    return (name == kRunLockName || name == ".lock") && is_repose_lock_file(path);
}

namespace {

void refuse_links(const std::string& dir) {
    const fs::path root(dir);
    if (fs::is_symlink(root / "result.json") || fs::is_symlink(root / "checkpoint"))
        throw std::runtime_error(
            "--out " + dir + ": result.json or checkpoint/ is a symbolic link; repose does not write through links");
    for (const char* d : kOwnedDirs)
        if (fs::is_symlink(root / d))
            throw std::runtime_error("--out " + dir + ": " + d +
                                     "/ is a symbolic link; repose does not follow links out of its run directory "
                                     "(remove the link, or choose another --out)");
}

// Every file of the directory, by its record: repose's, changed since repose wrote it, or
// never repose's (the bookkeeping and the run's own scene file aside).
struct FilesByRecord {
    std::vector<std::string> ours, foreign, changed;
    bool has(const std::string& rel) const { return std::find(ours.begin(), ours.end(), rel) != ours.end(); }
};

FilesByRecord files_by_record(const fs::path& root, const RunManifest& m, const std::string& scene_path) {
    FilesByRecord out;
    std::error_code ec;
    if (!fs::is_directory(root)) return out;
    for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
        if (it->is_directory() && !it->is_symlink()) continue;
        const std::string rel = fs::relative(it->path(), root).string();
        if (is_bookkeeping_file(it->path().string())) continue;
        if (!scene_path.empty() && fs::equivalent(it->path(), scene_path, ec)) continue;
        switch (m.owned(rel)) {
            case RunManifest::Owned::intact:
            case RunManifest::Owned::any_content: out.ours.push_back(rel); break;
            case RunManifest::Owned::changed: out.changed.push_back(rel); break;
            case RunManifest::Owned::no: out.foreign.push_back(rel); break;
        }
    }
    std::sort(out.foreign.begin(), out.foreign.end());
    std::sort(out.changed.begin(), out.changed.end());
    return out;
}

// What keeps a run out of the directory: another scene's results, an interrupted run, files
// of another origin (unless --force or a resume), and such files where a run writes (always).
void refuse_what_is_not_ours(const std::string& dir, const FilesByRecord& files, const std::string& hash, bool force,
                             bool resume) {
    const fs::path root(dir);
    if (files.has("result.json")) {
        std::string old_hash;
        try {
            std::ifstream in(root / "result.json");
            old_hash = nlohmann::json::parse(in).value("scene_hash", "");
        } catch (...) {}
        if (old_hash != hash && !force)
            throw std::runtime_error("--out " + dir + " holds the results of another scene (scene_hash " + old_hash +
                                     "); choose another directory or pass --force");
    }
    if (!resume && files.has("checkpoint/state.ckpt") && !force)
        throw std::runtime_error(
            "--out " + dir +
            " holds an interrupted run (checkpoint/state.ckpt): continue it with `repose run --resume " + dir +
            "`, or pass --force to discard it and start again");
    // Anything repose did not write stays, and keeps a fresh run out unless --force.
    if (!files.foreign.empty() && !force && !resume)
        throw std::runtime_error("--out " + dir + " holds files repose did not write (" + listed(files.foreign) +
                                 "): choose an empty or new directory, or pass --force (repose then removes only its "
                                 "own files, never these)");
    if (!files.changed.empty() && !force && !resume)
        throw std::runtime_error("--out " + dir + " holds files changed since repose wrote them (" +
                                 listed(files.changed) +
                                 "): they are kept; choose another directory, or pass --force to run beside them");
    std::vector<std::string> in_the_way;
    for (const auto* list : {&files.foreign, &files.changed})
        for (const auto& rel : *list)
            if (where_a_run_writes(rel)) in_the_way.push_back(rel);
    if (!in_the_way.empty()) {
        const bool many = in_the_way.size() > 1;
        throw std::runtime_error("--out " + dir + ": " + listed(in_the_way) + (many ? " lie" : " lies") +
                                 " where a run writes, and the directory's manifest (" + kManifestName +
                                 ") does not record " + (many ? "them" : "it") +
                                 " as repose's own (not written by repose, or changed since); repose keeps " +
                                 (many ? "them" : "it") + ": move them away, or choose another directory");
    }
}

// Whether a file of repose's goes before a run: a stale result.json (an interrupted rerun
// would look complete), snapshots of an earlier run or after the checkpoint, a checkpoint a
// fresh start discards, a killed run's temporaries, an earlier run's windows and renders.
bool goes_before_a_run(const std::string& rel, bool resume, std::size_t keep) {
    const fs::path p(rel);
    const std::string first = p.begin()->string();
    const long index = snapshot_index(p);
    const bool snapshot = index >= 0 && (first == "snapshots" || rel.rfind("checkpoint/snapshots/", 0) == 0);
    if (rel == "result.json") return true;
    if (snapshot) return !resume || std::size_t(index) >= keep;
    if (!resume && first == "checkpoint") return true;
    return is_temporary(rel) || first == "windows" || first == "renders";
}

}  // namespace

OutDirCleanup prepare_out_dir(const std::string& dir, const std::string& scene_path, const std::string& hash,
                              bool force, bool resume, std::size_t keep) {
    OutDirCleanup out;
    const fs::path root(dir);
    refuse_links(dir);
    try {
        out.manifest = RunManifest::read(dir);
    } catch (const std::exception& e) {
        throw std::runtime_error("--out " + dir + ": " + e.what());
    }
    const FilesByRecord files = files_by_record(root, out.manifest, scene_path);
    refuse_what_is_not_ours(dir, files, hash, force, resume);

    std::error_code ec;
    fs::create_directories(root / "snapshots", ec);
    if (ec) throw std::runtime_error("--out " + dir + ": cannot create the directory (" + ec.message() + ")");
    if (::access(dir.c_str(), W_OK) != 0) throw std::runtime_error("--out " + dir + ": directory is not writable");
    open_manifest(dir);
    for (const std::string& rel : files.ours)
        if (goes_before_a_run(rel, resume, keep) && fs::remove(root / rel, ec)) {
            manifest_note_removed((root / rel).string());
            out.removed.push_back(rel);
        }
    std::sort(out.removed.begin(), out.removed.end());
    return out;
}

void remove_own_files(const std::string& dir, const std::string& sub) {
    const fs::path root(dir);
    if (!fs::is_directory(root / sub) || fs::is_symlink(root / sub)) return;
    const RunManifest m = RunManifest::read(dir);
    std::error_code ec;
    std::vector<fs::path> folders;
    for (auto it = fs::recursive_directory_iterator(root / sub, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
        if (it->is_directory() && !it->is_symlink()) {
            folders.push_back(it->path());
            continue;
        }
        const std::string rel = fs::relative(it->path(), root).string();
        if (m.is_repose(rel) && fs::remove(it->path(), ec)) manifest_note_removed(it->path().string());
    }
    folders.push_back(root / sub);
    std::sort(folders.rbegin(), folders.rend());      // the deepest first
    for (const auto& f : folders) fs::remove(f, ec);  // only when empty
}

}  // namespace repose
