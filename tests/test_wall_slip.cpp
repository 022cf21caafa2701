// The wall grains' speed against the wall's (analysis/wall_slip.hpp): synthetic beds whose
// answer is known, and the meter carrying the series through a checkpoint.
#include <catch2/catch.hpp>

#include <cmath>

#include "analysis/angle_meter.hpp"
#include "analysis/wall_slip.hpp"
#include "engine/engine.hpp"
#include "engine/run_phases.hpp"
#include "scene/resolve_scene.hpp"
#include "scene/scene_json.hpp"

using namespace repose;

namespace {
// A ring of grains touching the cylinder wall (rho = R - d/2) and one grain near the axis,
// each wall grain moving along the rotation at speed_fraction of omega rho; the inner grain
// moves fast and must not count.
Snapshot ring(double omega, double speed_fraction, double radius = 0.035, double d = 0.0025) {
    Snapshot s;
    s.drum_radius_m = radius;
    s.drum_length_m = 0.01;
    s.gravity_m_s2 = {0, -9.81, 0};
    s.omega_rad_s = omega;
    const double rho = radius - 0.5 * d;
    for (int k = 0; k < 24; ++k) {
        const double phi = -M_PI * (k + 0.5) / 24;  // the lower half of the wall
        s.id.push_back(std::uint32_t(s.id.size()));
        s.position_m.push_back({rho * std::cos(phi), rho * std::sin(phi), 0.005});
        const double v = speed_fraction * omega * rho;
        s.velocity_m_s.push_back({-v * std::sin(phi), v * std::cos(phi), 0.0});
        s.diameter_m.push_back(d);
    }
    s.id.push_back(std::uint32_t(s.id.size()));
    s.position_m.push_back({0.0, -0.01, 0.005});
    s.velocity_m_s.push_back({5.0, 0.0, 0.0});
    s.diameter_m.push_back(d);
    return s;
}
}  // namespace

TEST_CASE("wall slip: grains carried by the wall read 1, half as fast 0.5, at rest 0", "[unit]") {
    for (double omega : {2.0, -2.0}) {  // the sign of the rotation does not matter
        CHECK(wall_speed_ratio(ring(omega, 1.0)).ratio == Approx(1.0).epsilon(1e-12));
        CHECK(wall_speed_ratio(ring(omega, 0.5)).ratio == Approx(0.5).epsilon(1e-12));
        CHECK(wall_speed_ratio(ring(omega, 0.0)).ratio == Approx(0.0).margin(1e-12));
        CHECK(wall_speed_ratio(ring(omega, -0.2)).ratio == Approx(-0.2).epsilon(1e-12));  // sliding backwards
    }
    const WallSpeed w = wall_speed_ratio(ring(2.0, 1.0));
    CHECK(w.grains == 24);  // the grain near the axis is not at the wall
}

TEST_CASE("wall slip: a grain counts within 5 % of its diameter of the wall, and not beyond", "[unit]") {
    Snapshot s = ring(2.0, 1.0);
    const double d = s.diameter_m[0];
    // Move the first wall grain 4 % and the second 6 % of d away from the wall, both at rest.
    for (int k : {0, 1}) {
        const double off = k == 0 ? 0.04 * d : 0.06 * d;
        Vec3& x = s.position_m[k];
        const double rho = std::hypot(x.x, x.y);
        x.x *= (rho - off) / rho, x.y *= (rho - off) / rho;
        s.velocity_m_s[k] = {};
    }
    const WallSpeed w = wall_speed_ratio(s);
    CHECK(w.grains == 23);
    CHECK(w.ratio < 1.0);  // the grain at rest 4 % off the wall counted
}

TEST_CASE("wall slip: no grain at the wall or a drum at rest gives no ratio", "[unit]") {
    CHECK(std::isnan(wall_speed_ratio(ring(0.0, 1.0)).ratio));
    Snapshot s = ring(2.0, 1.0);
    for (auto& x : s.position_m) x = {0.0, -0.01, 0.005};
    const WallSpeed w = wall_speed_ratio(s);
    CHECK(w.grains == 0);
    CHECK(std::isnan(w.ratio));
}

TEST_CASE("the angle meter averages the wall speed and carries it through its state", "[unit]") {
    AngleMeterSpec spec;
    spec.slice = {0.0025, 0.6, 5.0};  // columns of one grain
    AngleMeter meter(spec);
    for (int t = 0; t < 8; ++t) {
        Snapshot s = ring(2.0, t % 2 ? 0.7 : 0.9);
        s.time_s = 0.1 * t;
        meter.on_snapshot(s);
    }
    const nlohmann::json r = meter.results();
    CHECK(r["wall_slip"]["speed_ratio"]["value"].get<double>() == Approx(0.8).epsilon(1e-12));
    CHECK(r["wall_slip"]["speed_ratio"]["samples"].get<int>() == 8);
    CHECK_FALSE(r["wall_slip"].contains("note"));

    AngleMeter restored = AngleMeter::from_state(meter.state());
    CHECK(restored.results()["wall_slip"] == r["wall_slip"]);

    // A checkpoint of a build before the wall speed: its 8 snapshots have none; 2 more do.
    nlohmann::json older = meter.state();
    older.erase("wall_speed_ratio");
    AngleMeter resumed = AngleMeter::from_state(older);
    for (int t = 8; t < 10; ++t) {
        Snapshot s = ring(2.0, 0.6);
        s.time_s = 0.1 * t;
        resumed.on_snapshot(s);
    }
    const nlohmann::json later = resumed.results()["wall_slip"];
    CHECK(later["speed_ratio"]["value"].get<double>() == Approx(0.6).epsilon(1e-12));
    CHECK(later["speed_ratio"]["samples"].get<int>() == 2);
    CHECK(later["note"].get<std::string>().rfind("8 of 10 snapshots", 0) == 0);
}

namespace {
// A half-filled bed with a flat surface at 30 degrees: grains on a square lattice of spacing
// d inside the drum and below the surface line, in two axial layers. rigid: every grain turns
// with the drum (v = omega z^ x x); otherwise the bed stands still while the drum turns.
Snapshot tilted_bed(bool rigid) {
    Snapshot s;
    const double radius = 0.035, d = 0.0025, omega = 2.0, slope = std::tan(30 * M_PI / 180);
    s.drum_radius_m = radius;
    s.drum_length_m = 0.01;
    s.gravity_m_s2 = {0, -9.81, 0};
    s.omega_rad_s = omega;
    for (double z : {0.0025, 0.0075})
        for (double x = -radius; x <= radius; x += d)
            for (double y = -radius; y <= radius; y += d) {
                if (std::hypot(x, y) > radius - 0.5 * d || y > slope * x) continue;
                s.id.push_back(std::uint32_t(s.id.size()));
                s.position_m.push_back({x, y, z});
                s.velocity_m_s.push_back(rigid ? Vec3{-omega * y, omega * x, 0.0} : Vec3{});
                s.diameter_m.push_back(d);
            }
    return s;
}

nlohmann::json meter_results(bool rigid) {
    AngleMeterSpec spec;
    spec.slice = {0.0025, 0.6, 5.0};
    AngleMeter meter(spec);
    for (int t = 0; t < 4; ++t) {
        Snapshot s = tilted_bed(rigid);
        s.time_s = 0.1 * t;
        meter.on_snapshot(s);
    }
    return meter.results();
}
}  // namespace

TEST_CASE("a bed the wall carries is a flat surface; one standing still in a turning drum is slipping", "[unit]") {
    const nlohmann::json carried = meter_results(true);
    CHECK(carried["regime"] == "flat");
    CHECK(carried["wall_slip"]["speed_ratio"]["value"].get<double>() == Approx(1.0).epsilon(1e-9));
    CHECK(carried["theta_middle_deg"]["value"].get<double>() == Approx(30.0).margin(2.0));

    const nlohmann::json slipping = meter_results(false);
    CHECK(slipping["regime"] == "slipping");
    CHECK(slipping["wall_slip"]["speed_ratio"]["value"].get<double>() == Approx(0.0).margin(1e-12));
    bool warned = false;
    for (const auto& w : slipping["warnings"])
        warned = warned || w.get<std::string>().find("slips") != std::string::npos;
    CHECK(warned);
    // The angle itself still stands, for the reports to show with a caution.
    CHECK(slipping["theta_middle_deg"]["value"].get<double>() == Approx(30.0).margin(2.0));
}

namespace {
// A small periodic slab turning at 30 rpm, measured for a quarter revolution after a short
// transient; the angle meter's results.
nlohmann::json slab_results(double friction_pw) {
    nlohmann::json j = {
        {"drum", {{"radius_m", 0.015}, {"length_m", 0.01}, {"omega_rpm", 30}, {"axial_boundary", "periodic"}}},
        {"grains", {{"diameter_m", 0.002}}},
        {"contact", {{"stiffness_n_m", 1000}, {"friction_pw", friction_pw}}},
        {"phases", {{"settle_max_s", 0.3}, {"transient_rev", 0.25}, {"measure_rev", 0.25}}},
        {"output", {{"snapshot_interval_s", 0.04}}}};
    const Scene s = parse_scene(j);
    Engine e(s);
    const Scene resolved = resolved_for(s, e);
    const AnalysisSpec& an = resolved.analysis;
    AngleMeter meter({an.slice_width_m, {an.column_width_m, an.chord_fraction, an.s_shape_threshold_deg}});
    run_phases(e, {&meter}, nullptr, resolved.output.snapshot_interval_s);
    return meter.results();
}
}  // namespace

TEST_CASE("the wall carries the bed at mu_w = 0.5; at mu_w = 0.02 the bed slips and is called slipping", "[physics]") {
    const nlohmann::json grip = slab_results(0.5), slip = slab_results(0.02);
    INFO("mu_w 0.5: " << grip["wall_slip"] << " " << grip["regime"]);
    INFO("mu_w 0.02: " << slip["wall_slip"] << " " << slip["regime"]);
    CHECK(grip["wall_slip"]["speed_ratio"]["value"].get<double>() > 0.8);
    CHECK(grip["regime"] != "slipping");
    CHECK(slip["wall_slip"]["speed_ratio"]["value"].get<double>() < 0.3);
    CHECK(slip["regime"] == "slipping");
}
