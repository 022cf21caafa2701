// One writer per directory: an advisory lock (flock(2)) on a file in it, which holds who took
// it (pid, host, start time, command) so that a refusal can name the holder. The kernel drops
// the lock when its process dies, so a lock file left by a killed writer is stale, not held:
// the next writer takes it over and says so.
#pragma once
#include <stdexcept>
#include <string>

namespace repose {

// A second writer, refused: the message names the directory and the holder.
struct LockBusy : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class DirLock {
public:
    DirLock() = default;
    // Takes DIR/file_name (creating DIR), or throws LockBusy when another process holds it
    // (wait: block until it is free instead). `command` is what the holder says it is doing.
    static DirLock acquire(const std::string& dir, const std::string& file_name, const std::string& command, bool wait);
    DirLock(DirLock&& other) noexcept;
    DirLock& operator=(DirLock&& other) noexcept;
    DirLock(const DirLock&) = delete;
    DirLock& operator=(const DirLock&) = delete;
    ~DirLock();

    bool held() const { return fd_ >= 0; }
    // "pid 123 on host h, since 2026-12-25T08:00:00Z (repose run)" of a stale lock taken over, or "".
    const std::string& stale_holder() const { return stale_; }
    void release();

private:
    int fd_ = -1;
    std::string path_, stale_;
};

// The holder a lock file names, in words ("pid 123 on host h since ... (repose run)"), or
// "an unknown process" when the file says nothing readable.
std::string lock_holder_text(const std::string& lock_path);
// Whether the file is a repose lock file (its content says so): a lock file is repose's by
// what it holds, not by its name.
bool is_repose_lock_file(const std::string& path);

}  // namespace repose
