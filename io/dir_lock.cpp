#include "dir_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/utc_time.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

constexpr const char* kMarker = "repose_lock";

std::string read_small_file(int fd) {
    std::string text(4096, '\0');
    const ssize_t n = ::pread(fd, text.data(), text.size(), 0);
    text.resize(n > 0 ? std::size_t(n) : 0);
    return text;
}

std::string holder_words(const std::string& text) {
    try {
        const auto j = nlohmann::json::parse(text);
        if (!j.is_object() || !j.contains(kMarker)) return "";
        std::ostringstream s;
        s << "pid " << j.value("pid", 0L) << " on host " << j.value("host", std::string("?")) << " since "
          << j.value("started_utc", std::string("?")) << " (" << j.value("command", std::string("?")) << ")";
        return s.str();
    } catch (...) {
        return "";
    }
}

}  // namespace

DirLock DirLock::acquire(const std::string& dir, const std::string& file_name, const std::string& command, bool wait) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    const std::string path = (fs::path(dir) / file_name).string();
    for (;;) {
        const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC | O_NOFOLLOW, 0644);
        if (fd < 0)
            throw std::runtime_error(dir + ": cannot create the lock file " + file_name + " (" + std::strerror(errno) +
                                     ")");
        if (::flock(fd, LOCK_EX | (wait ? 0 : LOCK_NB)) != 0) {
            const int err = errno;
            const std::string holder = holder_words(read_small_file(fd));
            ::close(fd);
            if (err == EINTR) continue;
            if (err != EWOULDBLOCK)
                throw std::runtime_error(dir + ": cannot lock " + file_name + " (" + std::strerror(err) + ")");
            throw LockBusy(dir + " is being written by another repose process: " +
                           (holder.empty() ? std::string("one that is starting") : holder));
        }
        // The holder before us may have removed the file as it let go: then this lock is on a
        // name no one else will open. Take the file that is there now instead.
        struct stat held {
        }, named{};
        if (::fstat(fd, &held) != 0 || ::stat(path.c_str(), &named) != 0 || held.st_ino != named.st_ino ||
            held.st_dev != named.st_dev) {
            ::close(fd);
            continue;
        }
        DirLock lock;
        lock.fd_ = fd;
        lock.path_ = path;
        lock.stale_ = holder_words(read_small_file(fd));
        char host[256] = "?";
        ::gethostname(host, sizeof host - 1);
        const std::string text = nlohmann::json{{kMarker, 1},
                                                {"pid", long(::getpid())},
                                                {"host", std::string(host)},
                                                {"started_utc", utc_now_text()},
                                                {"command", command}}
                                     .dump() +
                                 "\n";
        if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) != ssize_t(text.size()))
            throw std::runtime_error(path + ": cannot write the lock's holder (" + std::strerror(errno) + ")");
        return lock;
    }
}

DirLock::DirLock(DirLock&& other) noexcept { *this = std::move(other); }

DirLock& DirLock::operator=(DirLock&& other) noexcept {
    if (this != &other) {
        release();
        fd_ = other.fd_;
        path_ = std::move(other.path_);
        stale_ = std::move(other.stale_);
        other.fd_ = -1;
    }
    return *this;
}

DirLock::~DirLock() { release(); }

void DirLock::release() {
    if (fd_ < 0) return;
    // Removed while still held, so that no one takes a lock on a file about to vanish.
    ::unlink(path_.c_str());
    ::close(fd_);
    fd_ = -1;
}

std::string lock_holder_text(const std::string& lock_path) {
    std::ifstream in(lock_path);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const std::string words = holder_words(text);
    return words.empty() ? "an unknown process" : words;
}

bool is_repose_lock_file(const std::string& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) > 4096) return false;
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    return text.empty() || !holder_words(text).empty();
}

}  // namespace repose
