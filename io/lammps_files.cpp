#include "io/lammps_files.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace repose {

namespace {

struct Lines {
    std::string path;
    std::vector<std::string> text;
    [[noreturn]] void fail(std::size_t line, const std::string& why) const {
        throw std::runtime_error(path + ":" + std::to_string(line + 1) + ": " + why);
    }
};

Lines read_lines(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": not a readable file");
    Lines l{path, {}};
    for (std::string s; std::getline(in, s);) {
        if (!s.empty() && s.back() == '\r') s.pop_back();
        l.text.push_back(s);
    }
    return l;
}

std::vector<std::string> words(const std::string& s) {
    std::istringstream in(s.substr(0, s.find('#')));
    std::vector<std::string> out;
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

double number(const Lines& l, std::size_t line, const std::string& w) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (w.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        l.fail(line, "\"" + w + "\" is not a finite number");
    return v;
}

// A grain as the file gives it, in its units and frame.
struct FileGrain {
    long long id;
    Vec3 position, velocity;
    double diameter;
    std::size_t line;
};

std::uint32_t repose_id(const Lines& l, const FileGrain& g) {
    if (g.id < 1 || g.id > 4294967296LL) l.fail(g.line, "atom id " + std::to_string(g.id) + ": expected 1 to 2^32");
    return std::uint32_t(g.id - 1);
}

// --- text dumps ------------------------------------------------------------------------------

struct DumpColumns {
    int id = -1, x = -1, y = -1, z = -1, vx = -1, vy = -1, vz = -1, size = -1;
    bool scaled = false, by_radius = false;
};

DumpColumns dump_columns(const Lines& l, std::size_t line) {
    const std::vector<std::string> w = words(l.text[line]);
    DumpColumns c;
    std::map<std::string, int> at;
    for (std::size_t k = 2; k < w.size(); ++k) at[w[k]] = int(k - 2);
    auto col = [&](std::initializer_list<const char*> names, bool* which = nullptr) {
        for (const char* n : names)
            if (at.count(n)) {
                if (which) *which = std::string(n).find('s') == 1;  // xs, xsu: scaled
                return at[n];
            }
        return -1;
    };
    c.id = col({"id"});
    c.x = col({"x", "xu", "xs", "xsu"}, &c.scaled);
    c.y = col({"y", "yu", "ys", "ysu"});
    c.z = col({"z", "zu", "zs", "zsu"});
    c.vx = col({"vx"}), c.vy = col({"vy"}), c.vz = col({"vz"});
    c.size = col({"diameter"});
    if (c.size < 0) c.size = col({"radius"}), c.by_radius = c.size >= 0;
    if (c.id < 0 || c.x < 0 || c.y < 0 || c.z < 0 || c.size < 0)
        l.fail(line, "the dump's columns (" + l.text[line].substr(std::min<std::size_t>(12, l.text[line].size())) +
                         ") lack one of id, x y z (or xu, xs, xsu) and radius or diameter: write the dump with "
                         "`dump custom ... id type x y z vx vy vz radius`");
    if ((c.vx < 0) != (c.vy < 0) || (c.vx < 0) != (c.vz < 0)) l.fail(line, "the dump gives some of vx vy vz, not all");
    return c;
}

// The last frame of a `dump custom` text dump.
std::vector<FileGrain> dump_grains(const Lines& l) {
    std::vector<FileGrain> out;
    long long atoms = -1;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    for (std::size_t i = 0; i < l.text.size(); ++i) {
        const std::string& s = l.text[i];
        if (s.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
            if (i + 1 >= l.text.size()) l.fail(i, "the atom count is missing");
            atoms = (long long)number(l, i + 1, words(l.text[i + 1]).empty() ? "" : words(l.text[i + 1])[0]);
        } else if (s.rfind("ITEM: BOX BOUNDS", 0) == 0) {
            for (int a = 0; a < 3; ++a) {
                if (i + 1 + a >= l.text.size()) l.fail(i, "the box bounds are cut short");
                const auto w = words(l.text[i + 1 + a]);
                if (w.size() < 2) l.fail(i + 1 + a, "expected \"lo hi\"");
                lo[a] = number(l, i + 1 + a, w[0]), hi[a] = number(l, i + 1 + a, w[1]);
            }
        } else if (s.rfind("ITEM: ATOMS", 0) == 0) {
            const DumpColumns c = dump_columns(l, i);
            if (atoms < 0) l.fail(i, "ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
            if (i + std::size_t(atoms) >= l.text.size())
                l.fail(i, "the frame declares " + std::to_string(atoms) + " atoms; the file ends before them");
            out.clear();
            for (long long k = 1; k <= atoms; ++k) {
                const std::size_t line = i + std::size_t(k);
                const auto w = words(l.text[line]);
                const int need = std::max({c.id, c.x, c.y, c.z, c.vx, c.vy, c.vz, c.size}) + 1;
                if (int(w.size()) < need)
                    l.fail(line, std::to_string(w.size()) + " values, expected " + std::to_string(need));
                auto v = [&](int col) { return col < 0 ? 0.0 : number(l, line, w[std::size_t(col)]); };
                Vec3 p{v(c.x), v(c.y), v(c.z)};
                if (c.scaled)
                    p = {lo[0] + p.x * (hi[0] - lo[0]), lo[1] + p.y * (hi[1] - lo[1]), lo[2] + p.z * (hi[2] - lo[2])};
                out.push_back(
                    {(long long)v(c.id), p, {v(c.vx), v(c.vy), v(c.vz)}, (c.by_radius ? 2 : 1) * v(c.size), line});
            }
            i += std::size_t(atoms);
        }
    }
    if (atoms < 0) l.fail(0, "no ITEM: NUMBER OF ATOMS: not a LAMMPS text dump");
    return out;
}

// --- data files ------------------------------------------------------------------------------

bool section_keyword(const std::vector<std::string>& w) {
    static const char* names[] = {"Atoms",     "Velocities", "Masses",     "Bonds", "Angles",
                                  "Dihedrals", "Impropers",  "Ellipsoids", "Lines", "Triangles",
                                  "Bodies",    "Pair",       "PairIJ",     "Bond",  "Angle"};
    if (w.empty()) return false;
    for (const char* n : names)
        if (w[0] == n) return true;
    return false;
}

// The Atoms (atom_style sphere: id type diameter density x y z) and Velocities sections.
std::vector<FileGrain> data_grains(const Lines& l) {
    std::vector<FileGrain> out;
    std::map<long long, Vec3> velocity;
    long long atoms = -1;
    std::string section;
    for (std::size_t i = 1; i < l.text.size(); ++i) {  // the first line is the title
        const auto w = words(l.text[i]);
        if (w.empty()) continue;
        if (section.empty() && w.size() == 2 && w[1] == "atoms") atoms = (long long)number(l, i, w[0]);
        if (section_keyword(w)) {
            section = w[0];
            const auto hash = l.text[i].find('#');
            const auto note =
                hash == std::string::npos ? std::vector<std::string>() : words(l.text[i].substr(hash + 1));
            const std::string style = note.empty() ? "" : note[0];
            if (section == "Atoms" && !style.empty() && style != "sphere")
                l.fail(i, "Atoms # " + style + ": expected atom_style sphere (a diameter per atom)");
            continue;
        }
        if (section == "Atoms") {
            if (w.size() < 7) l.fail(i, "expected id type diameter density x y z (atom_style sphere)");
            FileGrain g{(long long)number(l, i, w[0]),
                        {number(l, i, w[4]), number(l, i, w[5]), number(l, i, w[6])},
                        {0, 0, 0},
                        number(l, i, w[2]),
                        i};
            out.push_back(g);
        } else if (section == "Velocities") {
            if (w.size() < 4) l.fail(i, "expected id vx vy vz");
            velocity[(long long)number(l, i, w[0])] = {number(l, i, w[1]), number(l, i, w[2]), number(l, i, w[3])};
        }
    }
    if (atoms < 0) l.fail(0, "no \"N atoms\" line in the header: not a LAMMPS data file");
    if ((long long)out.size() != atoms)
        l.fail(0, "the header declares " + std::to_string(atoms) + " atoms; its Atoms section lists " +
                      std::to_string(out.size()));
    for (FileGrain& g : out)
        if (velocity.count(g.id)) g.velocity = velocity[g.id];
    return out;
}

Vec3 drum_frame(Vec3 p, char axis) {
    if (axis == 'x') return {p.y, p.z, p.x};
    if (axis == 'y') return {p.z, p.x, p.y};
    return p;
}

}  // namespace

Snapshot read_lammps_grains(const std::string& path, const LammpsFrame& frame) {
    if (frame.axis != 'x' && frame.axis != 'y' && frame.axis != 'z')
        throw std::runtime_error(std::string("axis '") + frame.axis + "': expected x, y or z");
    const Lines l = read_lines(path);
    const bool dump =
        std::any_of(l.text.begin(), l.text.end(), [](const std::string& s) { return s.rfind("ITEM:", 0) == 0; });
    const std::vector<FileGrain> grains = dump ? dump_grains(l) : data_grains(l);
    if (grains.empty()) l.fail(0, "no atoms");
    Snapshot s;
    std::vector<std::uint32_t> seen;
    for (const FileGrain& g : grains) {
        if (!(g.diameter > 0))
            l.fail(g.line,
                   "atom " + std::to_string(g.id) + " has diameter " + std::to_string(g.diameter) + ": expected > 0");
        s.id.push_back(repose_id(l, g));
        s.position_m.push_back(frame.metres_per_unit * drum_frame(g.position - frame.origin, frame.axis));
        s.velocity_m_s.push_back(frame.metres_per_unit * drum_frame(g.velocity, frame.axis));
        s.diameter_m.push_back(frame.metres_per_unit * g.diameter);
    }
    seen = s.id;
    std::sort(seen.begin(), seen.end());
    const auto twice = std::adjacent_find(seen.begin(), seen.end());
    if (twice != seen.end())
        throw std::runtime_error(path + ": atom id " + std::to_string(*twice + 1) + " appears twice");
    return s;
}

std::string lammps_data_text(const Snapshot& bed, double density_kg_m3, const std::string& title) {
    std::string data = title + "\n\n" + std::to_string(bed.size()) + " atoms\n1 atom types\n\n";
    char line[256];
    const double R = bed.drum_radius_m, L = bed.drum_length_m;
    std::snprintf(line, sizeof line,
                  "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms # sphere\n\n", -1.01 * R,
                  1.01 * R, -1.01 * R, 1.01 * R, -0.01 * L, 1.01 * L);
    data += line;
    for (std::size_t i = 0; i < bed.size(); ++i) {
        std::snprintf(line, sizeof line, "%u 1 %.17g %.17g %.17g %.17g %.17g\n", bed.id[i] + 1, bed.diameter_m[i],
                      density_kg_m3, bed.position_m[i].x, bed.position_m[i].y, bed.position_m[i].z);
        data += line;
    }
    data += "\nVelocities\n\n";
    for (std::size_t i = 0; i < bed.size(); ++i) {
        std::snprintf(line, sizeof line, "%u %.17g %.17g %.17g 0 0 0\n", bed.id[i] + 1, bed.velocity_m_s[i].x,
                      bed.velocity_m_s[i].y, bed.velocity_m_s[i].z);
        data += line;
    }
    return data;
}

}  // namespace repose
