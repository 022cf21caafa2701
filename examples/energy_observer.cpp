// Example 1: a scene built in code, the engine run through its phases (settle, transient,
// measure), and an observer of one's own: the bed's kinetic energy and centre of mass at
// every snapshot, as CSV.
//
//   energy_observer [OUT.csv]          (default: standard output)
//
// Build: in repose's tree (`cmake --build build --target energy_observer`) or against an
// installed repose (examples/CMakeLists.txt).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <repose/engine/engine.hpp>
#include <repose/engine/run_phases.hpp>
#include <repose/scene/scene_json.hpp>
#include <repose/version.hpp>

namespace {

// An observer receives every snapshot of the measure phase (grains in id order, SI units)
// and on_finish() once the run completes. It sees no engine internals: a snapshot is all.
class EnergyAndCentre : public repose::SnapshotObserver {
public:
    EnergyAndCentre(std::ostream& out, double density_kg_m3) : out_(out), density_(density_kg_m3) {
        out_ << "time_s,kinetic_energy_j,centre_x_m,centre_y_m,centre_z_m\n";
    }
    void on_snapshot(const repose::Snapshot& s) override {
        double energy = 0, mass = 0;
        repose::Vec3 moment{};
        for (std::size_t i = 0; i < s.size(); ++i) {
            const double d = s.diameter_m[i];
            const double m = density_ * M_PI / 6 * d * d * d;
            const repose::Vec3 v = s.velocity_m_s[i];
            energy += 0.5 * m * (v.x * v.x + v.y * v.y + v.z * v.z);
            moment += s.position_m[i] * m;
            mass += m;
        }
        const repose::Vec3 c = moment * (1.0 / mass);
        char line[160];
        std::snprintf(line, sizeof line, "%.6g,%.6g,%.6g,%.6g,%.6g\n", s.time_s, energy, c.x, c.y, c.z);
        out_ << line;
        ++rows_;
    }
    void on_finish() override { std::cerr << "energy_observer: " << rows_ << " snapshots\n"; }

private:
    std::ostream& out_;
    double density_;
    int rows_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
    // The scene in code. parse_scene() checks every value and fills the defaults, exactly as
    // for a scene file (docs/scenes.md lists the keys); a bad value throws ConfigError
    // naming the key.
    nlohmann::json doc;
    doc["name"] = "energy-observer-example";
    doc["drum"] = {{"radius_m", 0.015}, {"length_m", 0.016}, {"omega_rpm", 40}};
    doc["grains"] = {{"diameter_m", 0.002}, {"density_kg_m3", 1300}};
    doc["contact"] = {{"stiffness_n_m", 1000}};  // soft, for a quick example
    doc["phases"] = {{"settle_max_s", 0.2}, {"transient_rev", 0.25}, {"measure_rev", 0.5}};
    doc["output"] = {{"snapshot_interval_s", 0.05}};
    try {
        const repose::Scene scene = repose::parse_scene(doc);
        repose::Engine engine(scene);  // fills the drum; derives k_n, the dashpots and dt
        std::cerr << "energy_observer (repose " << REPOSE_VERSION_STRING << "): " << engine.size()
                  << " grains, dt = " << engine.dt() << " s\n";

        std::ofstream file;
        if (argc > 1) file.open(argv[1]);
        std::ostream& out = argc > 1 ? static_cast<std::ostream&>(file) : std::cout;
        EnergyAndCentre observer(out, scene.grains.density_kg_m3);
        const repose::RunReport report =
            repose::run_phases(engine, {&observer}, nullptr, scene.output.snapshot_interval_s);
        std::cerr << "energy_observer: fill level " << report.fill_level << ", " << report.particle_steps_per_second
                  << " particle-steps/s\n";
        return out ? 0 : 1;
    } catch (const std::exception& e) {
        std::cerr << "energy_observer: " << e.what() << "\n";
        return 2;
    }
}
