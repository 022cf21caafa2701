#include "run_directory.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace repose {

std::vector<std::string> snapshot_files(const std::string& path) {
    if (fs::is_regular_file(path)) return {path};
    if (!fs::is_directory(path)) throw std::runtime_error(path + ": no such run directory or snapshot file");
    std::vector<std::string> files;
    const fs::path dir = fs::path(path) / "snapshots";
    if (fs::is_directory(dir))
        for (const auto& e : fs::directory_iterator(dir))
            if (e.path().extension() == ".vtp") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());  // names carry the zero-padded snapshot index
    if (files.empty()) throw std::runtime_error(path + ": no snapshots/*.vtp in this run directory");
    return files;
}

nlohmann::json run_scene(const std::string& path) {
    const fs::path result = fs::path(path) / "result.json";
    if (!fs::is_directory(path) || !fs::exists(result)) return nlohmann::json::object();
    try {
        std::ifstream in(result);
        auto j = nlohmann::json::parse(in);
        if (j.contains("scene") && j["scene"].is_object()) return j["scene"];
    } catch (...) {}
    return nlohmann::json::object();
}

}  // namespace repose
