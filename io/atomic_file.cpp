#include "atomic_file.hpp"

#include "io/run_manifest.hpp"

#include <atomic>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace repose {

std::string temporary_path_for(const std::string& path) {
    static std::atomic<int> counter{0};  // the renderer's thread writes files too
    std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    manifest_note_temporary(tmp);  // before it exists: a kill while writing leaves it owned
    return tmp;
}

void commit_temporary(const std::string& temporary, const std::string& path) {
    try {
        manifest_note_commit(temporary, path);
    } catch (...) {
        std::remove(temporary.c_str());
        throw;
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
        std::string why = std::strerror(errno);
        std::remove(temporary.c_str());
        throw std::runtime_error(path + ": cannot move the finished file into place (" + why + ")");
    }
}

void write_file_atomic(const std::string& path, const std::string& contents) {
    const std::string tmp = temporary_path_for(path);
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error(path + ": cannot open for writing (" + std::strerror(errno) + ")");
        out.write(contents.data(), std::streamsize(contents.size()));
        out.flush();
        if (!out) {
            std::remove(tmp.c_str());
            throw std::runtime_error(path + ": write failed (" + std::strerror(errno) + ")");
        }
    }
    commit_temporary(tmp, path);
}

}  // namespace repose
