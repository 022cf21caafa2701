// The drum: a cylinder of radius R about the z axis and flat end caps at z = 0 and z = L,
// all analytic and rotating rigidly at omega about +z. The wall velocity at a contact point
// p is omega z^ x p = omega (-p_y, p_x, 0); it enters the contact's relative velocity.
#pragma once
#include <cmath>

#include "contact_geometry.hpp"

namespace repose {

enum WallSlot : int { kCylinderSlot = 0, kCapSlot = 1, kWallSlots = 2 };  // a grain touches one cap at most (L >= 2 d)

struct DrumWalls {
    double radius_m = 0, length_m = 0, omega_rad_s = 0;

    Vec3 wall_velocity(Vec3 p) const { return {-omega_rad_s * p.y, omega_rad_s * p.x, 0.0}; }

    // Cylinder contact of a grain at x with radius r moving at v; false when apart.
    bool cylinder(Vec3 x, double r, Vec3 v, ContactGeometry& g) const {
        double rho2 = x.x * x.x + x.y * x.y;
        double reach = radius_m - r;
        if (rho2 <= reach * reach) return false;
        double rho = std::sqrt(rho2);
        g.overlap = rho + r - radius_m;
        g.normal = {-x.x / rho, -x.y / rho, 0.0};  // wall -> grain, towards the axis
        Vec3 contact{x.x / rho * radius_m, x.y / rho * radius_m, x.z};
        g.v_rel = v - wall_velocity(contact);
        return true;
    }

    // End-cap contact (cap at z = 0 or z = L, whichever the grain is near).
    bool cap(Vec3 x, double r, Vec3 v, ContactGeometry& g) const {
        if (x.z < r) {
            g.overlap = r - x.z;
            g.normal = {0.0, 0.0, 1.0};
        } else if (x.z > length_m - r) {
            g.overlap = x.z + r - length_m;
            g.normal = {0.0, 0.0, -1.0};
        } else {
            return false;
        }
        g.v_rel = v - wall_velocity(x);
        return true;
    }
};

}  // namespace repose
