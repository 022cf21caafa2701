// `repose import` (a LAMMPS or LIGGGHTS dump or data file becomes a bed for fill.from_bed) and
// `repose export` (a bed or snapshot becomes a LAMMPS atom_style sphere data file).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "commands.hpp"
#include "io/atomic_file.hpp"
#include "io/lammps_files.hpp"
#include "io/snapshot_vtp.hpp"
#include "scene/scene_json.hpp"

namespace fs = std::filesystem;

namespace repose {

namespace {

LammpsFrame frame_of(const ImportOptions& o) {
    LammpsFrame f;
    if (o.axis.size() != 1 || std::string("xyz").find(o.axis[0]) == std::string::npos)
        throw std::invalid_argument("--axis " + o.axis + ": expected x, y or z");
    f.axis = o.axis[0];
    if (o.origin.size() != 3)
        throw std::invalid_argument(
            "--origin: expected three numbers X,Y,Z (the point on the drum's axis at its first end "
            "cap, in the file's units)");
    f.origin = {o.origin[0], o.origin[1], o.origin[2]};
    if (o.units == "si")
        f.metres_per_unit = 1;
    else if (o.units == "cgs")
        f.metres_per_unit = 0.01;
    else
        throw std::invalid_argument("--units " + o.units +
                                    ": expected si or cgs (LAMMPS's unit styles with lengths "
                                    "in m or cm)");
    return f;
}

// Every grain inside the scene's drum, pressed into a wall by at most 5 % of its radius: a
// deeper overlap would start the run with a wall force that throws the grain out.
void check_inside(const Snapshot& bed, const Scene& scene, const std::string& path) {
    const double R = scene.drum.radius_m, L = scene.drum.length_m;
    for (std::size_t i = 0; i < bed.size(); ++i) {
        const Vec3 p = bed.position_m[i];
        const double r = 0.5 * bed.diameter_m[i], slack = 0.05 * r;
        const bool radial = std::hypot(p.x, p.y) + r <= R + slack;
        const bool axial =
            scene.drum.periodic_axis ? (p.z >= 0 && p.z < L) : (p.z - r >= -slack && p.z + r <= L + slack);
        if (radial && axial) continue;
        char buf[400];
        std::snprintf(buf, sizeof buf,
                      "%s: atom %u at (%.6g, %.6g, %.6g) m in the drum's frame (radius %.4g m) lies outside the "
                      "scene's drum (R = %.6g m, L = %.6g m, axis along +z from z = 0, centred on x = y = 0): "
                      "give the file's drum axis with --axis, its first end cap's centre with --origin, and its "
                      "units with --units",
                      path.c_str(), bed.id[i] + 1, p.x, p.y, p.z, r, R, L);
        throw std::invalid_argument(buf);
    }
}

void write_bed(const Snapshot& bed, const std::string& out) {
    const std::string part = out + ".part";  // renamed when whole, so no half-written bed looks complete
    write_snapshot_vtp(bed, part);
    fs::rename(part, out);
}

}  // namespace

int import_command(const ImportOptions& o) {
    try {
        const Scene scene = parse_scene(load_scene_document(o.scene_path));
        Snapshot bed = read_lammps_grains(o.path, frame_of(o));
        check_inside(bed, scene, o.path);
        bed.drum_radius_m = scene.drum.radius_m;
        bed.drum_length_m = scene.drum.length_m;
        bed.gravity_m_s2 = scene.gravity_m_s2;
        bed.phase = "imported";
        write_bed(bed, o.out_path);
        double d_min = INFINITY, d_max = 0;
        for (double d : bed.diameter_m) d_min = std::min(d_min, d), d_max = std::max(d_max, d);
        if (!o.quiet)
            std::printf(
                "repose: %zu grains (d %.4g to %.4g mm) from %s -> %s; start a run from it with "
                "\"fill\": {\"from_bed\": \"%s\"} in a scene of this drum\n",
                bed.size(), 1000 * d_min, 1000 * d_max, o.path.c_str(), o.out_path.c_str(), o.out_path.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "repose import: error: %s\n", e.what());
        return 2;
    }
    return 0;
}

int export_command(const ExportOptions& o) {
    try {
        if (!(o.density_kg_m3 > 0 && std::isfinite(o.density_kg_m3)))
            throw std::invalid_argument("--density " + std::to_string(o.density_kg_m3) + ": expected > 0 kg/m^3");
        const Snapshot bed = read_snapshot_vtp(o.path);
        write_file_atomic(o.out_path, lammps_data_text(bed, o.density_kg_m3, "repose bed from " + o.path));
        if (!o.quiet)
            std::printf("repose: %zu grains from %s -> %s (LAMMPS atom_style sphere, units si)\n", bed.size(),
                        o.path.c_str(), o.out_path.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "repose export: error: %s\n", e.what());
        return 2;
    }
    return 0;
}

}  // namespace repose
