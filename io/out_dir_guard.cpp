#include "out_dir_guard.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace fs = std::filesystem;

namespace repose {

namespace {

bool is_temporary(const fs::path& p) { return p.filename().string().find(".tmp.") != std::string::npos; }

// snapshot_NNNNN.vtp -> NNNNN; -1 for any other name.
long snapshot_index(const fs::path& p) {
    const std::string name = p.filename().string();
    if (name.size() != 18 || name.rfind("snapshot_", 0) != 0 || p.extension() != ".vtp") return -1;
    const std::string digits = name.substr(9, 5);
    if (digits.find_first_not_of("0123456789") != std::string::npos) return -1;
    return std::strtol(digits.c_str(), nullptr, 10);
}

const char* kOwnedFiles[] = {
    "result.json", "snapshots.pvd", "settled_bed.vtp", "theta_profile.csv",   "scene.json",
    "log.txt",     "failed.json",   ".lock",           "rejected_result.json"};  // the last five: a figure-set runner's
const char* kOwnedDirs[] = {"snapshots", "renders", "windows", "checkpoint"};

bool owned_top_level(const fs::path& entry, const fs::path& scene) {
    const std::string name = entry.filename().string();
    if (is_temporary(entry)) return true;
    for (const char* f : kOwnedFiles)
        if (name == f) return true;
    for (const char* d : kOwnedDirs)
        if (name == d) return true;
    std::error_code ec;
    return !scene.empty() && fs::equivalent(entry, scene, ec);
}

// Files inside an owned folder that repose did not write there.
bool owned_inside(const std::string& folder, const fs::path& entry) {
    if (is_temporary(entry)) return true;
    if (folder == "snapshots") return snapshot_index(entry) >= 0;
    if (folder == "windows") return entry.extension() == ".json";
    if (folder == "renders") return entry.extension() == ".png" || entry.extension() == ".mp4";
    return true;  // checkpoint/: repose's own tree
}

}  // namespace

OutDirCleanup prepare_out_dir(const std::string& dir, const std::string& scene_path, const std::string& hash,
                              bool force, bool resume, std::size_t keep) {
    OutDirCleanup out;
    const fs::path root(dir);
    std::error_code ec;
    if (fs::is_symlink(root / "result.json") || fs::is_symlink(root / "checkpoint"))
        throw std::runtime_error(
            "--out " + dir + ": result.json or checkpoint/ is a symbolic link; repose does not write through links");
    for (const char* d : kOwnedDirs)
        if (fs::is_symlink(root / d))
            throw std::runtime_error("--out " + dir + ": " + d +
                                     "/ is a symbolic link; repose does not follow links out of its run directory "
                                     "(remove the link, or choose another --out)");

    const fs::path result = root / "result.json";
    if (fs::exists(result)) {
        std::string old_hash;
        try {
            std::ifstream in(result);
            old_hash = nlohmann::json::parse(in).value("scene_hash", "");
        } catch (...) {}
        if (old_hash != hash && !force)
            throw std::runtime_error("--out " + dir + " holds the results of another scene (scene_hash " + old_hash +
                                     "); choose another directory or pass --force");
    }
    if (!resume && fs::exists(root / "checkpoint" / "state.ckpt") && !force)
        throw std::runtime_error(
            "--out " + dir +
            " holds an interrupted run (checkpoint/state.ckpt): continue it with `repose run --resume " + dir +
            "`, or pass --force to discard it and start again");
    // Anything repose did not write stays, and keeps a fresh run out unless --force.
    if (fs::is_directory(root)) {
        std::vector<std::string> foreign;
        for (const auto& entry : fs::directory_iterator(root, ec)) {
            if (!owned_top_level(entry.path(), scene_path)) {
                foreign.push_back(entry.path().filename().string());
                continue;
            }
            for (const char* d : kOwnedDirs)
                if (entry.path().filename() == d && fs::is_directory(entry.path()))
                    for (const auto& inner : fs::recursive_directory_iterator(entry.path(), ec))
                        if (!inner.is_directory() && !owned_inside(d, inner.path()))
                            foreign.push_back(fs::relative(inner.path(), root).string());
        }
        std::sort(foreign.begin(), foreign.end());
        if (!foreign.empty() && !force && !resume) {
            std::string list;
            for (std::size_t k = 0; k < foreign.size() && k < 5; ++k) list += (k ? ", " : "") + foreign[k];
            if (foreign.size() > 5) list += ", ... (" + std::to_string(foreign.size()) + " in all)";
            throw std::runtime_error(
                "--out " + dir + " holds files repose did not write (" + list +
                "): choose an empty or new directory, or pass --force (repose then removes only its own files, "
                "never these)");
        }
    }

    fs::create_directories(root / "snapshots", ec);
    if (ec) throw std::runtime_error("--out " + dir + ": cannot create the directory (" + ec.message() + ")");
    if (::access(dir.c_str(), W_OK) != 0) throw std::runtime_error("--out " + dir + ": directory is not writable");
    auto remove = [&](const fs::path& p) {
        if (fs::remove(p, ec)) out.removed.push_back(fs::relative(p, root).string());
    };
    // A stale result.json would make an interrupted rerun look complete.
    if (fs::exists(result)) remove(result);
    // Old snapshots (of an earlier run, or written after the checkpoint) would mix with the new ones.
    for (const fs::path& sub : {root / "snapshots", root / "checkpoint" / "snapshots"}) {
        if (!fs::is_directory(sub) || fs::is_symlink(sub)) continue;
        for (const auto& entry : fs::directory_iterator(sub)) {
            const long index = snapshot_index(entry.path());
            if (index >= 0 && (!resume || std::size_t(index) >= keep)) remove(entry.path());
        }
    }
    if (!resume && fs::is_directory(root / "checkpoint")) {
        for (const auto& entry : fs::recursive_directory_iterator(root / "checkpoint", ec))
            if (!entry.is_directory()) out.removed.push_back(fs::relative(entry.path(), root).string());
        fs::remove_all(root / "checkpoint", ec);
    }
    // Temporaries of a killed run (files are written under name.tmp.PID.N, then renamed).
    for (const fs::path& sub : {root, root / "snapshots", root / "renders", root / "checkpoint",
                                root / "checkpoint" / "snapshots", root / "windows"}) {
        if (!fs::is_directory(sub) || fs::is_symlink(sub)) continue;
        for (const auto& entry : fs::directory_iterator(sub))
            if (entry.is_regular_file() && is_temporary(entry.path())) remove(entry.path());
    }
    // Windows and renders are written when the run ends: any here are an earlier run's.
    for (const char* d : {"windows", "renders"}) {
        const fs::path sub = root / d;
        if (!fs::is_directory(sub) || fs::is_symlink(sub)) continue;
        for (const auto& entry : fs::directory_iterator(sub))
            if (entry.is_regular_file() && owned_inside(d, entry.path())) remove(entry.path());
    }
    return out;
}

}  // namespace repose
