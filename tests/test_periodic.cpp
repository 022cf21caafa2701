// The periodic axis: a slab of an endless drum. Contacts across the seam are the same
// contacts as anywhere else, grains cross it freely, and a periodic run measures.
#include <catch2/catch.hpp>
#include <cmath>

#include "analysis/angle_meter.hpp"
#include "engine/run_phases.hpp"
#include "helpers.hpp"
#include "scene/resolve_scene.hpp"
#include "render/synthetic_snapshot.hpp"

using namespace repose;
using namespace repose::test;
using json = nlohmann::json;

namespace {
const json kPeriodic = {
    {"drum", {{"radius_m", 0.05}, {"length_m", 0.1}, {"omega_rpm", 0}, {"axial_boundary", "periodic"}}}};

// Velocities of two grains overlapping by 10 % along z after 50 steps, with their centre of
// contact at z_contact.
std::pair<Vec3, Vec3> pair_after(double z_contact, bool periodic) {
    const double d = 0.002, L = 0.1;
    auto wrap = [&](double z) { return z - L * std::floor(z / L); };
    json particles = {grain({0.001, 0, wrap(z_contact - 0.45 * d)}, {0, 0, 0.1}, d),
                      grain({0.001, 0, wrap(z_contact + 0.45 * d)}, {0.05, 0, -0.1}, d)};
    Engine e(explicit_scene(particles, periodic ? kPeriodic : json::object()));
    for (int k = 0; k < 50; ++k) e.step();
    return {e.grains().velocity[index_of(e, 0)], e.grains().velocity[index_of(e, 1)]};
}
}  // namespace

TEST_CASE("periodic axis: a contact across the seam is the same contact as in the middle", "[unit]") {
    const auto middle = pair_after(0.05, false);
    const auto seam = pair_after(0.0, true);
    for (int g = 0; g < 2; ++g) {
        const Vec3 a = g ? middle.second : middle.first, b = g ? seam.second : seam.first;
        CHECK(b.x == Approx(a.x).margin(1e-12));
        CHECK(b.z == Approx(a.z).margin(1e-12));
    }
    CHECK(std::abs(middle.first.z - 0.1) > 1e-3);  // they did collide
}

TEST_CASE("periodic axis: a grain crosses the seam freely and stays in [0, L)", "[unit]") {
    json particles = {grain({0, 0, 0.0995}, {0, 0, 1.0}, 0.002)};
    Engine e(explicit_scene(particles, kPeriodic));
    double z_min = 1, z_max = 0;
    for (int k = 0; k < 2000; ++k) {
        e.step();
        z_min = std::min(z_min, e.grains().position[0].z);
        z_max = std::max(z_max, e.grains().position[0].z);
    }
    CHECK(e.grains().velocity[0].z == 1.0);  // no cap to bounce from
    CHECK(z_min >= 0.0);
    CHECK(z_max < 0.1);
    CHECK(z_min < 0.001);  // it did wrap
    const Scene s = parse_scene(kPeriodic);
    CHECK(scene_to_json(s)["drum"]["axial_boundary"] == "periodic");
    // The default, "auto", resolves to the whole drum when the analysis needs both caps.
    CHECK(scene_to_json(parse_scene(json::object()))["drum"]["axial_boundary"] == "caps");
}

TEST_CASE("periodic axis: a short periodic drum is refused with the length it needs", "[unit]") {
    try {
        Engine e(parse_scene(
            {{"drum", {{"length_m", 0.006}, {"axial_boundary", "periodic"}}}, {"fill", {{"fraction", 0.05}}}}));
        FAIL("accepted");
    } catch (const ConfigError& err) {
        CHECK_THAT(err.what(), Catch::Contains("drum.length_m") && Catch::Contains("periodic axis"));
    }
}

TEST_CASE("periodic axis: a slab settles, turns and measures a middle angle without end caps", "[physics]") {
    json j = {{"drum", {{"radius_m", 0.015}, {"length_m", 0.01}, {"omega_rpm", 30}, {"axial_boundary", "periodic"}}},
              {"grains", {{"diameter_m", 0.002}}},
              {"contact", {{"stiffness_n_m", 1000}}},
              {"phases", {{"settle_max_s", 0.3}, {"transient_rev", 0.15}, {"measure_rev", 0.25}}},
              {"output", {{"snapshot_interval_s", 0.04}}}};
    const Scene s = parse_scene(j);
    Engine e(s);
    const Scene resolved = resolved_for(s, e);
    const AnalysisSpec& an = resolved.analysis;
    AngleMeter meter({an.slice_width_m, {an.column_width_m, an.chord_fraction, an.s_shape_threshold_deg}});
    RunReport r = run_phases(e, {&meter}, nullptr, resolved.output.snapshot_interval_s);
    CHECK(r.settled);
    const json angles = meter.results();
    INFO(angles["theta_middle_deg"] << " " << angles["regime"]);
    CHECK(angles["theta_middle_deg"]["value"].get<double>() > 10);
    CHECK(angles["theta_middle_deg"]["value"].get<double>() < 60);
    for (std::size_t i = 0; i < e.size(); ++i) {
        REQUIRE(e.grains().position[i].z >= 0.0);
        REQUIRE(e.grains().position[i].z < 0.01);
    }
}

TEST_CASE("mirror axis: the cap at z = L is frictionless, the one at z = 0 is not", "[unit]") {
    auto slide = [](double g_z, double z0) {
        json particles = {grain({0, 0, z0}, {0.1, 0, 0}, 0.002)};
        Engine e(explicit_scene(particles, {{"drum", {{"axial_boundary", "mirror"}}}, {"gravity_m_s2", {0, 0, g_z}}}));
        for (int k = 0; k < 40000; ++k) e.step();
        return e.grains().velocity[0].x;
    };
    CHECK(slide(9.81, 0.0985) == Approx(0.1).epsilon(1e-9));  // pressed on the mirror at z = L = 0.1
    CHECK(slide(-9.81, 0.0015) < 0.05);                       // pressed on the real cap at z = 0
}

TEST_CASE("mirror axis: the meter reads one cap, the middle at the mirror, and fits over 2L", "[unit]") {
    // A synthetic 12 cm drum's profile, of which the half drum holds z in [0, 6 cm).
    SyntheticBed bed;
    bed.length_m = 0.12;
    bed.theta_inf_deg = 38;
    bed.delta_theta_deg = 8;
    bed.zeta_m = 0.015;
    Snapshot full = synthetic_snapshot(bed), half = full;
    half.id.clear(), half.position_m.clear(), half.velocity_m_s.clear(), half.diameter_m.clear();
    for (std::size_t i = 0; i < full.size(); ++i)
        if (full.position_m[i].z < 0.06) {
            half.id.push_back(full.id[i]);
            half.position_m.push_back(full.position_m[i]);
            half.velocity_m_s.push_back(full.velocity_m_s[i]);
            half.diameter_m.push_back(full.diameter_m[i]);
        }
    half.drum_length_m = 0.06;
    AngleMeterSpec spec{2 * bed.diameter_m, {bed.diameter_m, 0.6, 5.0}};
    spec.mirror = true;
    AngleMeter meter(spec);
    meter.on_snapshot(half);
    const json r = meter.results();
    INFO(r["fit"] << " endcap " << r["theta_endcap_deg"] << " middle " << r["theta_middle_deg"]);
    CHECK(r["fit"]["length_m"].get<double>() == Approx(0.12));
    CHECK(r["theta_endcap_deg"]["cap_zL"].is_null());
    CHECK(r["theta_middle_deg"]["value"].get<double>() == Approx(38).margin(1.5));
    CHECK(r["theta_endcap_deg"]["value"].get<double>() > 40);
    REQUIRE(r["fit"]["zeta_m"].is_number());
    CHECK(r["fit"]["zeta_m"].get<double>() == Approx(0.015).epsilon(0.4));
    CHECK(r["fit"]["theta_inf_deg"].get<double>() == Approx(38).margin(1.5));
}
