#include "checkpoint.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <sys/stat.h>
#include <zlib.h>

#include "io/atomic_file.hpp"

namespace repose {

namespace {

constexpr char kMagic[8] = {'R', 'E', 'P', 'O', 'S', 'E', 'C', 'K'};
// Format 2 ends with a CRC-32 of everything before it; format 1 (no checksum) is still read.
constexpr std::uint32_t kVersion = 2;
constexpr char kRotationTag[8] = {'R', 'O', 'T', 'A', 'T', 'I', 'O', 'N'};

std::uint32_t crc32_of(const char* data, std::size_t size) {
    uLong crc = crc32(0L, Z_NULL, 0);
    while (size > 0) {
        const auto chunk = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
        crc = crc32(crc, reinterpret_cast<const Bytef*>(data), chunk);
        data += chunk;
        size -= chunk;
    }
    return static_cast<std::uint32_t>(crc);
}

class Writer {
public:
    void raw(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
    template <class T>
    void value(const T& v) {
        raw(&v, sizeof v);
    }
    template <class T>
    void array(const std::vector<T>& v) {
        value(std::uint64_t(v.size()));
        raw(v.data(), v.size() * sizeof(T));
    }
    std::string out_;
};

class Reader {
public:
    Reader(std::string data, std::string path) : data_(std::move(data)), path_(std::move(path)) {}
    void raw(void* p, std::size_t n, const char* what) {
        if (n > data_.size() - at_) throw std::runtime_error(path_ + ": checkpoint cut short (in " + what + ")");
        if (n == 0) return;  // an empty array's data() may be null, which memcpy may not take
        std::memcpy(p, data_.data() + at_, n);
        at_ += n;
    }
    template <class T>
    T value(const char* what) {
        T v;
        raw(&v, sizeof v, what);
        return v;
    }
    template <class T>
    void array(std::vector<T>& v, const char* what) {
        const auto n = value<std::uint64_t>(what);
        if (n > (data_.size() - at_) / sizeof(T))
            throw std::runtime_error(path_ + ": checkpoint cut short (in " + what + ")");
        v.resize(n);
        raw(v.data(), n * sizeof(T), what);
    }
    bool at_end() const { return at_ == data_.size(); }
    // Drops the trailing CRC-32 after checking it against the bytes before it.
    void check_and_drop_checksum() {
        if (data_.size() < at_ + 4) throw std::runtime_error(path_ + ": checkpoint cut short (in its checksum)");
        std::uint32_t stored;
        std::memcpy(&stored, data_.data() + data_.size() - 4, 4);
        if (stored != crc32_of(data_.data(), data_.size() - 4))
            throw std::runtime_error(path_ +
                                     ": the checkpoint is damaged: its CRC-32 checksum does not match its contents "
                                     "(changed or corrupted after it was written); restore the file, or start the run "
                                     "again with --force");
        data_.resize(data_.size() - 4);
    }

private:
    std::string data_, path_;
    std::size_t at_ = 0;
};

}  // namespace

void write_checkpoint(const std::string& path, const nlohmann::json& header, const EngineState& e) {
    Writer w;
    w.raw(kMagic, sizeof kMagic);
    w.value(kVersion);
    const std::string h = header.dump();
    w.value(std::uint64_t(h.size()));
    w.raw(h.data(), h.size());
    for (double d :
         {e.time_s, e.drum_angle_rad, e.omega_rad_s, e.travel_since_build_m, e.max_pair_overlap, e.max_wall_overlap})
        w.value(d);
    w.value(e.steps);
    w.value(e.rebuilds);
    const Grains& g = e.grains;
    w.array(g.position);
    w.array(g.velocity);
    w.array(g.force);
    w.array(g.radius);
    w.array(g.inv_mass);
    w.array(g.id);
    for (const auto& spring : g.wall_spring) w.array(spring);
    w.array(e.list_start);
    w.array(e.list_partner);
    // Grains that rotate (a law with rotation and contact memory): a section of its own, absent
    // for the paper's law, whose checkpoints keep their bytes.
    if (g.rotates()) {
        w.raw(kRotationTag, sizeof kRotationTag);
        w.array(g.angular_velocity);
        w.array(g.torque);
        w.array(g.inv_inertia);
        for (const auto& rolling : g.wall_rolling) w.array(rolling);
        w.array(e.pair_spring);
        w.array(e.pair_rolling);
    }
    const std::uint32_t crc = crc32_of(w.out_.data(), w.out_.size());
    w.value(crc);
    write_file_atomic(path, w.out_);
}

Checkpoint read_checkpoint(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        throw std::runtime_error(path + ": no checkpoint here (was the run started with checkpoints?)");
    // 64 bytes a grain and its neighbours: 16 GiB is some 100 million grains, past any run here.
    if (!S_ISREG(st.st_mode) || std::uint64_t(st.st_size) > (std::uint64_t(16) << 30))
        throw std::runtime_error(path + ": not a checkpoint file (not a regular file, or larger than 16 GiB)");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open the checkpoint");
    std::string data((std::istreambuf_iterator<char>(in)), {});
    Reader r(std::move(data), path);
    char magic[8];
    r.raw(magic, sizeof magic, "the file type");
    if (std::memcmp(magic, kMagic, sizeof magic) != 0) throw std::runtime_error(path + ": not a repose checkpoint");
    const auto version = r.value<std::uint32_t>("the version");
    if (version == kVersion)
        r.check_and_drop_checksum();
    else if (version != 1)
        throw std::runtime_error(path + ": checkpoint format " + std::to_string(version) +
                                 ", this repose reads formats 1 and " + std::to_string(kVersion));
    const auto header_size = r.value<std::uint64_t>("the header");
    if (header_size > (1u << 30)) throw std::runtime_error(path + ": checkpoint header size is implausible");
    std::string header(header_size, '\0');
    r.raw(header.data(), header.size(), "the header");
    Checkpoint c;
    try {
        c.header = nlohmann::json::parse(header);
    } catch (const std::exception& e) {
        throw std::runtime_error(path + ": checkpoint header is not JSON (" + e.what() + ")");
    }
    EngineState& e = c.engine;
    for (double* d : {&e.time_s, &e.drum_angle_rad, &e.omega_rad_s, &e.travel_since_build_m, &e.max_pair_overlap,
                      &e.max_wall_overlap})
        *d = r.value<double>("the engine's scalars");
    e.steps = r.value<std::uint64_t>("the step count");
    e.rebuilds = r.value<std::uint64_t>("the rebuild count");
    Grains& g = e.grains;
    r.array(g.position, "positions");
    r.array(g.velocity, "velocities");
    r.array(g.force, "forces");
    r.array(g.radius, "radii");
    r.array(g.inv_mass, "inverse masses");
    r.array(g.id, "ids");
    for (auto& spring : g.wall_spring) r.array(spring, "wall springs");
    r.array(e.list_start, "the neighbour list");
    r.array(e.list_partner, "the neighbour list");
    if (!r.at_end()) {
        char tag[sizeof kRotationTag];
        r.raw(tag, sizeof tag, "the rotation section");
        if (std::memcmp(tag, kRotationTag, sizeof tag) != 0)
            throw std::runtime_error(path + ": checkpoint has trailing bytes");
        r.array(g.angular_velocity, "angular velocities");
        r.array(g.torque, "torques");
        r.array(g.inv_inertia, "inverse moments of inertia");
        for (auto& rolling : g.wall_rolling) r.array(rolling, "wall rolling springs");
        r.array(e.pair_spring, "contact springs");
        r.array(e.pair_rolling, "contact rolling springs");
    }
    if (!r.at_end()) throw std::runtime_error(path + ": checkpoint has trailing bytes");
    return c;
}

namespace {
// Checkpoints written before the CPU time was counted lack it: unknown (NaN), not zero, so
// that the run's cost falls back on its wall time rather than under-counting.
double cpu_seconds_of(const nlohmann::json& j, const char* key) {
    const auto it = j.find(key);
    return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}
}  // namespace

nlohmann::json cursor_to_json(const RunCursor& c) {
    nlohmann::json phases = nlohmann::json::array();
    for (const auto& p : c.report.phases) {
        phases.push_back({{"name", p.name},
                          {"wall_seconds", p.wall_seconds},
                          {"cpu_seconds", p.cpu_seconds},  // NaN (unknown) writes null
                          {"simulated_s", p.simulated_s},
                          {"steps", p.steps}});
        if (!p.ended.empty()) phases.back()["ended"] = {p.ended, p.ended_why};
    }
    const RunReport& r = c.report;
    return {{"phase", c.phase},
            {"phase_step", c.phase_step},
            {"phase_start_s", c.phase_start_s},
            {"phase_wall_s", phase_wall_so_far_s(c)},
            {"phase_cpu_s", phase_cpu_so_far_s(c)},
            {"settle_peak_rms_m_s", c.settle_peak_rms_m_s},
            {"next_snapshot_s", c.next_snapshot_s},
            {"report",
             {{"phases", phases},
              {"settle_ran", r.settle_ran},
              {"settled", r.settled},
              {"settle_rms_speed_m_s", r.settle_rms_speed_m_s},
              {"fill_level", r.fill_level},
              {"snapshots", r.snapshots}}}};
}

RunCursor cursor_from_json(const nlohmann::json& j) {
    RunCursor c;
    try {
        c.phase = j.at("phase").get<int>();
        if (c.phase < RunCursor::settle || c.phase > RunCursor::done) throw std::runtime_error("phase out of range");
        c.phase_step = j.at("phase_step").get<std::uint64_t>();
        c.phase_start_s = j.at("phase_start_s").get<double>();
        c.phase_wall_s = j.at("phase_wall_s").get<double>();
        c.phase_cpu_s = cpu_seconds_of(j, "phase_cpu_s");
        c.settle_peak_rms_m_s = j.at("settle_peak_rms_m_s").get<double>();
        c.next_snapshot_s = j.at("next_snapshot_s").get<double>();
        const auto& r = j.at("report");
        for (const auto& p : r.at("phases")) {
            c.report.phases.push_back({p.at("name").get<std::string>(), p.at("wall_seconds").get<double>(),
                                       cpu_seconds_of(p, "cpu_seconds"), p.at("simulated_s").get<double>(),
                                       p.at("steps").get<std::uint64_t>()});
            if (p.contains("ended")) {
                c.report.phases.back().ended = p.at("ended").at(0).get<std::string>();
                c.report.phases.back().ended_why = p.at("ended").at(1).get<std::string>();
            }
        }
        c.report.settle_ran = r.at("settle_ran").get<bool>();
        c.report.settled = r.at("settled").get<bool>();
        c.report.settle_rms_speed_m_s = r.at("settle_rms_speed_m_s").get<double>();
        c.report.fill_level = r.at("fill_level").get<double>();
        c.report.snapshots = r.at("snapshots").get<std::size_t>();
    } catch (const std::exception& e) {
        throw std::runtime_error(std::string("checkpoint header: the run cursor is incomplete (") + e.what() + ")");
    }
    return c;
}

}  // namespace repose
