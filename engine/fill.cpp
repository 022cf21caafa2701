#include "fill.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "contact_constants.hpp"
#include "config_error.hpp"
#include "random.hpp"
#include "units.hpp"

namespace repose {

namespace {

double draw_one(const GrainSpec& g, Random& rng) {
    switch (g.spread) {
        case SpreadType::uniform: return rng.uniform(g.diameter_m - g.half_width_m, g.diameter_m + g.half_width_m);
        case SpreadType::normal:
            for (;;) {
                double z = rng.normal();
                if (std::abs(z) <= g.truncate_sigma) return g.diameter_m + z * g.std_m;
            }
        default: return g.diameter_m;
    }
}
}  // namespace

std::vector<double> draw_diameters(const PhysicsScene& scene) {
    const auto& drum = scene.drum;
    const double target_volume =
        scene.fill.fraction * kPi * drum.radius_m * drum.radius_m * drum.length_m * scene.fill.packing_fraction;
    Random rng(scene.seed ^ 0xD1A3E7E5ULL);
    std::vector<double> d;
    double volume = 0.0;
    // Draw until the solid volume reaches the target; the last grain goes in if that
    // lands closer to it.
    for (;;) {
        double next = draw_one(scene.grains, rng);
        double v = kPi / 6.0 * next * next * next;
        if (volume + 0.5 * v > target_volume) break;
        d.push_back(next);
        volume += v;
    }
    return d;
}

namespace {
std::vector<Vec3> lattice_sites(const PhysicsScene& scene, std::size_t wanted, double spacing_factor);
}

std::vector<InitialGrain> lattice_fill(const PhysicsScene& scene) {
    const auto diameters = draw_diameters(scene);
    if (diameters.empty())
        throw ConfigError("fill.fraction = " + std::to_string(scene.fill.fraction) +
                          ": expected a fraction that holds at least one grain in this drum");
    // The loosest lattice that holds them (small drums need a tighter one).
    std::vector<Vec3> sites;
    for (double factor : {1.05, 1.02, 1.005}) {
        sites = lattice_sites(scene, diameters.size(), factor);
        if (sites.size() >= diameters.size()) break;
    }
    if (sites.size() < diameters.size()) {
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "fill.fraction = %g: %zu grains are needed but an insertion lattice (spacing 1.005 d_max) "
                      "holds only %zu in this drum; expected a smaller fill.fraction or fill.packing_fraction",
                      scene.fill.fraction, diameters.size(), sites.size());
        throw ConfigError(buf);
    }
    std::vector<InitialGrain> out(diameters.size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {std::uint32_t(i), sites[i], Vec3{}, diameters[i]};
    return out;
}

namespace {
std::vector<Vec3> lattice_sites(const PhysicsScene& scene, std::size_t wanted, double spacing_factor) {
    const double R = scene.drum.radius_m, L = scene.drum.length_m;
    const double d_max = scene.grains.max_diameter_m();
    const double spacing = spacing_factor * d_max;
    const double jitter = 0.45 * (spacing - d_max);
    const double r_max = 0.5 * d_max;
    Random rng(scene.seed ^ 0x5EEDF111ULL);

    // Layers from the bottom up, each a square lattice in (x, z) shifted by a random
    // offset; gravity's direction is "down", whichever way the scene points it.
    Vec3 g = scene.gravity_m_s2;
    double gn = norm(g);
    Vec3 down = gn > 0 ? (1.0 / gn) * g : Vec3{0, -1, 0};
    // Layers are stacked along -down, projected into the cross-section (axial gravity
    // components do not change where the bed is).
    Vec3 up{-down.x, -down.y, 0.0};
    if (norm(up) < 1e-9) up = {0, 1, 0};
    up = (1.0 / norm(up)) * up;
    Vec3 side{up.y, -up.x, 0.0};

    std::vector<Vec3> sites;
    sites.reserve(wanted);
    const int layers = int(std::floor((2 * R - d_max) / spacing)) + 1;
    std::size_t layer_start = 0;
    for (int layer = 0; layer < layers && sites.size() < wanted; ++layer) {
        layer_start = sites.size();
        double h = -R + r_max + layer * spacing;  // along up
        double off_s = rng.uniform(0, spacing), off_z = rng.uniform(0, spacing);
        double half_chord = std::sqrt(std::max(0.0, R * R - h * h));
        for (double s = -half_chord + off_s - spacing; s <= half_chord; s += spacing) {
            for (double z = r_max + off_z - spacing; z <= L - r_max + 1e-12; z += spacing) {
                Vec3 p = h * up + s * side;
                p.z = z;
                // Jitter inside the lattice cell keeps neighbours apart.
                Vec3 j{rng.uniform(-jitter, jitter), rng.uniform(-jitter, jitter), rng.uniform(-jitter, jitter)};
                Vec3 q = p + j;
                double rho = std::hypot(q.x, q.y);
                if (rho + r_max > R * (1 - 1e-9) || q.z < r_max || q.z > L - r_max) continue;
                sites.push_back(q);
            }
        }
    }
    if (sites.size() < wanted) return sites;
    // The top layer is partial: pick its sites at random so that it is level on average.
    for (std::size_t k = sites.size() - 1; k > layer_start; --k)
        std::swap(sites[k], sites[layer_start + rng.next() % (k - layer_start + 1)]);
    sites.resize(wanted);
    return sites;
}
}  // namespace

double measure_fill_level(const Snapshot& s, double mean_diameter_m) {
    const double R = s.drum_radius_m;
    Vec3 g = s.gravity_m_s2;
    double gn = std::hypot(g.x, g.y);
    Vec3 up = gn > 0 ? Vec3{-g.x / gn, -g.y / gn, 0} : Vec3{0, 1, 0};
    Vec3 side{up.y, -up.x, 0};
    const double w = 2.0 * mean_diameter_m;
    std::map<std::pair<long, long>, double> top;
    double lowest = R;
    for (std::size_t i = 0; i < s.size(); ++i) {
        Vec3 p = s.position_m[i];
        double h = dot(p, up);  // the surface runs through the top grains' centres
        double x = dot(p, side);
        auto key = std::make_pair(long(std::floor(x / w)), long(std::floor(p.z / w)));
        auto it = top.find(key);
        if (it == top.end() || it->second < h) top[key] = h;
        lowest = std::min(lowest, h);
    }
    if (top.empty()) return 0.0;
    std::vector<double> heights;
    for (const auto& [key, h] : top) {
        double x_mid = (key.first + 0.5) * w;
        double half_chord = std::sqrt(std::max(0.0, R * R - h * h));
        if (std::abs(x_mid) <= 0.8 * half_chord) heights.push_back(h);
    }
    if (heights.empty())
        for (const auto& kv : top) heights.push_back(kv.second);
    std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
    double h = std::clamp(heights[heights.size() / 2], -R, R);
    double area = R * R * std::acos(-h / R) + h * std::sqrt(R * R - h * h);
    return area / (kPi * R * R);
}

}  // namespace repose
