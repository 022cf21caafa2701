// Beds to and from LAMMPS and LIGGGHTS: a text dump (`dump custom ... id x y z radius`, the
// last frame) or a data file of atom_style sphere (its Atoms and Velocities sections) becomes
// a repose bed in the drum's frame, and a bed becomes an atom_style sphere data file.
//
// The drum's frame: the axis along +z from the first end cap (z = 0) to the other (z = L),
// centred on x = y = 0. A file in another frame is mapped by naming which of its axes is the
// drum's (the other two follow in cyclic order: axis x gives (y, z) -> (x, y)) and the point on
// that axis at the first end cap, in the file's units.
#pragma once
#include <string>

#include "engine/snapshot.hpp"
#include "engine/vec3.hpp"

namespace repose {

struct LammpsFrame {
    char axis = 'z';             // the file's axis that is the drum's
    Vec3 origin{0, 0, 0};        // the point on it at the first end cap, in the file's units
    double metres_per_unit = 1;  // 1 for LAMMPS `units si`, 0.01 for `units cgs`
};

// The grains of `path` (a dump or a data file: told apart by their first lines), in metres and
// m/s in the drum's frame, ids one less than the file's (LAMMPS counts from 1). Only the grains
// are filled in; the caller gives the drum and the moment. Throws std::runtime_error naming
// the file, the line and what was expected.
Snapshot read_lammps_grains(const std::string& path, const LammpsFrame& frame);

// An atom_style sphere data file of `bed` (ids one more than repose's; one atom type; the
// box the drum with 1 % to spare), in SI units, with its Velocities section.
std::string lammps_data_text(const Snapshot& bed, double density_kg_m3, const std::string& title);

}  // namespace repose
