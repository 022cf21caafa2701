#include "run_manifest.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>

#include "io/utc_time.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

const char* kFormat = "repose run directory manifest";

nlohmann::json header_record() { return {{"format", kFormat}, {"version", 1}}; }

bool is_header(const std::string& line) {
    try {
        const auto j = nlohmann::json::parse(line);
        return j.is_object() && j.value("format", "") == kFormat;
    } catch (...) {
        return false;
    }
}

std::string manifest_path(const std::string& dir) { return (fs::path(dir) / kManifestName).string(); }

std::string canonical(const std::string& path) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    if (ec) p = fs::absolute(path).lexically_normal();
    return p.string();
}

// The record of a file's content: its size, its CRC-32 and (since a file that ends with its
// own CRC-32, as a checkpoint does, has the same CRC-32 whatever it holds) its Adler-32.
bool content_record(const std::string& path, const std::string& relative, nlohmann::json& record) {
    std::uint64_t size = 0;
    std::uint32_t crc = 0, adler = 0;
    if (!file_sums(path, size, crc, adler)) return false;
    record = {{"file", relative}, {"size", size}, {"crc32", crc32_hex(crc)}, {"adler32", crc32_hex(adler)}};
    return true;
}

void append_line(const std::string& dir, const nlohmann::json& record) {
    const std::string path = manifest_path(dir);
    const std::string line = record.dump() + "\n";
    const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
        throw std::runtime_error(path + ": cannot record a file in the manifest (" + std::strerror(errno) + ")");
    const ssize_t n = ::write(fd, line.data(), line.size());
    const int err = errno;
    ::close(fd);
    if (n != ssize_t(line.size()))
        throw std::runtime_error(path + ": cannot record a file in the manifest (" +
                                 (n < 0 ? std::strerror(err) : "the disk is full") + ")");
}

// The open directories of this process (canonical path -> opens), and a lock for the
// renderer's thread, which commits files too.
std::mutex g_mutex;
std::map<std::string, int> g_open;

// The open directory `path` lies in and its path inside it; false when it lies in none.
bool locate(const std::string& path, std::string& dir, std::string& relative) {
    if (g_open.empty()) return false;
    const std::string c = canonical(path);
    for (const auto& [d, n] : g_open)
        if (c.size() > d.size() + 1 && c.compare(0, d.size(), d) == 0 && c[d.size()] == '/') {
            dir = d;
            relative = c.substr(d.size() + 1);
            return true;
        }
    return false;
}

void note(const std::string& path, const char* kind) {
    std::lock_guard<std::mutex> hold(g_mutex);
    std::string dir, rel;
    if (locate(path, dir, rel)) append_line(dir, {{kind, rel}});
}

}  // namespace

std::string crc32_hex(std::uint32_t crc) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%08x", crc);
    return buf;
}

std::uint32_t crc32_of_bytes(const std::string& bytes) {
    return std::uint32_t(crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), uInt(bytes.size())));
}

bool file_crc32(const std::string& path, std::uint64_t& size, std::uint32_t& crc32_out) {
    std::uint32_t adler = 0;
    return file_sums(path, size, crc32_out, adler);
}

bool file_sums(const std::string& path, std::uint64_t& size, std::uint32_t& crc32_out, std::uint32_t& adler32_out) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    uLong crc = crc32(0L, Z_NULL, 0), adler = adler32(0L, Z_NULL, 0);
    std::vector<char> buf(1 << 16);
    size = 0;
    while (in) {
        in.read(buf.data(), std::streamsize(buf.size()));
        const auto n = in.gcount();
        if (n <= 0) break;
        crc = crc32(crc, reinterpret_cast<const Bytef*>(buf.data()), uInt(n));
        adler = adler32(adler, reinterpret_cast<const Bytef*>(buf.data()), uInt(n));
        size += std::uint64_t(n);
    }
    if (in.bad()) return false;
    crc32_out = std::uint32_t(crc);
    adler32_out = std::uint32_t(adler);
    return true;
}

std::string new_run_id() {
    std::random_device source;
    std::uint64_t v = (std::uint64_t(source()) << 32) ^ source();
    char buf[20];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
    return buf;
}

RunManifest RunManifest::read(const std::string& dir) {
    RunManifest m;
    m.dir_ = dir;
    const std::string path = manifest_path(dir);
    std::error_code ec;
    if (!fs::exists(path, ec)) return m;
    if (!fs::is_regular_file(path, ec) || fs::is_symlink(path, ec))
        throw std::runtime_error(path + ": not a repose manifest (not a regular file)");
    std::ifstream in(path);
    std::string line;
    bool header = false;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        if (!header) {
            if (!is_header(line))
                throw std::runtime_error(path +
                                         ": not a repose manifest (its first line is not the manifest header); "
                                         "repose keeps it and will not write in this directory");
            header = true;
            continue;
        }
        nlohmann::json r;
        try {
            r = nlohmann::json::parse(line);
        } catch (...) {
            continue;  // a torn record: its file stays foreign
        }
        if (!r.is_object()) continue;
        auto text = [&](const char* k) { return r.contains(k) && r[k].is_string() ? r[k].get<std::string>() : ""; };
        if (!text("run").empty()) {
            m.run_id_ = text("run");
            m.scene_hash_ = text("scene_hash");
        } else if (!text("file").empty()) {
            const std::string crc = text("crc32"), adler = text("adler32");
            const bool hex = crc.size() == 8 && adler.size() == 8 &&
                             (crc + adler).find_first_not_of("0123456789abcdef") == std::string::npos;
            if (!r.contains("size") || !r["size"].is_number_unsigned() || !hex) continue;
            m.files_[text("file")].insert({r["size"].get<std::uint64_t>(), std::uint32_t(std::stoul(crc, nullptr, 16)),
                                           std::uint32_t(std::stoul(adler, nullptr, 16))});
        } else if (!text("tmp").empty()) {
            m.any_content_.insert(text("tmp"));
        } else if (!text("growing").empty()) {
            m.any_content_.insert(text("growing"));
        } else if (!text("gone").empty()) {
            m.files_.erase(text("gone"));
            m.any_content_.erase(text("gone"));
        }
    }
    m.present_ = header;
    return m;
}

RunManifest::Owned RunManifest::owned(const std::string& relative) const {
    if (any_content_.count(relative)) return Owned::any_content;
    const auto it = files_.find(relative);
    if (it == files_.end()) return Owned::no;
    const std::string path = (fs::path(dir_) / relative).string();
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    if (ec) return Owned::changed;
    bool size_known = false;
    for (const auto& c : it->second) size_known = size_known || c.size == size;
    if (!size_known) return Owned::changed;
    std::uint64_t n = 0;
    std::uint32_t crc = 0, adler = 0;
    if (!file_sums(path, n, crc, adler)) return Owned::changed;
    return it->second.count({n, crc, adler}) ? Owned::intact : Owned::changed;
}

std::vector<std::string> RunManifest::recorded_paths() const {
    std::vector<std::string> out;
    for (const auto& [p, c] : files_) out.push_back(p);
    for (const auto& p : any_content_) out.push_back(p);
    return out;
}

void open_manifest(const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    RunManifest::read(dir);  // throws on a file that is not one
    const std::string path = manifest_path(dir);
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
        const std::string line = header_record().dump() + "\n";
        const bool ok = ::write(fd, line.data(), line.size()) == ssize_t(line.size());
        ::close(fd);
        if (!ok) throw std::runtime_error(path + ": cannot start the manifest (" + std::strerror(errno) + ")");
    } else if (errno != EEXIST) {
        throw std::runtime_error(path + ": cannot start the manifest (" + std::strerror(errno) + ")");
    }
    std::lock_guard<std::mutex> hold(g_mutex);
    ++g_open[canonical(dir)];
}

void close_manifest(const std::string& dir) {
    std::lock_guard<std::mutex> hold(g_mutex);
    const auto it = g_open.find(canonical(dir));
    if (it != g_open.end() && --it->second <= 0) g_open.erase(it);
}

void manifest_start_run(const std::string& dir, const std::string& run_id, const std::string& scene_hash) {
    std::lock_guard<std::mutex> hold(g_mutex);
    append_line(dir, {{"run", run_id}, {"scene_hash", scene_hash}, {"started_utc", utc_now_text()}});
}

void manifest_note_temporary(const std::string& path) { note(path, "tmp"); }
void manifest_note_growing(const std::string& path) { note(path, "growing"); }
void manifest_note_removed(const std::string& path) { note(path, "gone"); }

void manifest_note_file(const std::string& path) {
    std::lock_guard<std::mutex> hold(g_mutex);
    std::string dir, rel;
    if (!locate(path, dir, rel)) return;
    nlohmann::json record;
    if (!content_record(path, rel, record)) throw std::runtime_error(path + ": cannot read it back to record it");
    append_line(dir, record);
}

// io/atomic_file's commit: the record of `path`'s new content first, then the rename.
void manifest_note_commit(const std::string& temporary, const std::string& path) {
    std::lock_guard<std::mutex> hold(g_mutex);
    std::string dir, rel;
    if (!locate(path, dir, rel)) return;
    nlohmann::json record;
    if (!content_record(temporary, rel, record))
        throw std::runtime_error(temporary + ": cannot read it back to record it");
    append_line(dir, record);
}

void compact_manifest(const std::string& dir) {
    const RunManifest m = RunManifest::read(dir);
    if (!m.present()) return;
    std::string text = header_record().dump() + "\n";
    if (!m.run_id().empty()) text += nlohmann::json{{"run", m.run_id()}, {"scene_hash", m.scene_hash()}}.dump() + "\n";
    std::error_code ec;
    for (const std::string& rel : m.recorded_paths()) {
        const std::string path = (fs::path(dir) / rel).string();
        if (!fs::exists(path, ec)) continue;
        const RunManifest::Owned o = m.owned(rel);
        if (o == RunManifest::Owned::any_content) {
            text += nlohmann::json{{"growing", rel}}.dump() + "\n";
        } else if (o == RunManifest::Owned::intact) {
            nlohmann::json record;
            if (content_record(path, rel, record)) text += record.dump() + "\n";
        }
    }
    std::lock_guard<std::mutex> hold(g_mutex);
    const std::string target = manifest_path(dir);
    const std::string tmp = target + ".tmp." + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        if (!out.flush()) {
            std::remove(tmp.c_str());
            throw std::runtime_error(target + ": cannot rewrite the manifest (" + std::strerror(errno) + ")");
        }
    }
    if (std::rename(tmp.c_str(), target.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error(target + ": cannot rewrite the manifest (" + std::strerror(errno) + ")");
    }
}

bool is_manifest_file(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    return std::getline(in, line) && is_header(line);
}

}  // namespace repose
