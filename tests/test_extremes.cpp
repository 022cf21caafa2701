// The extremes suite (ctest label "extremes"): scenes at the edges the paper explored, each
// checked for physics, not only for finishing. Small drums, so that it fits in CI.
#include <catch2/catch.hpp>
#include <cmath>

#include "analysis/angle_meter.hpp"
#include "engine/run_phases.hpp"
#include "helpers.hpp"
#include "scene/resolve_scene.hpp"

using namespace repose;
using namespace repose::test;
using json = nlohmann::json;

namespace {

struct SmallRun {
    RunReport report;
    json angles;
    double max_pair = 0, max_wall = 0, promised_pair = 0, promised_wall = 0;
    std::size_t grains = 0;
    bool all_inside = true;
};

// A small drum (R = 1.5 cm, 2 mm grains, soft contacts) with `extra` merged on top.
json small_scene(const json& extra) {
    json j = {{"drum", {{"radius_m", 0.015}, {"length_m", 0.006}, {"omega_rpm", 30}}},
              {"grains", {{"diameter_m", 0.002}}},
              {"contact", {{"stiffness_n_m", 1000}}},
              {"phases", {{"settle_max_s", 0.3}, {"transient_rev", 0.15}, {"measure_rev", 0.25}}},
              {"output", {{"snapshot_interval_s", 0.04}}}};
    j.merge_patch(extra);
    return j;
}

SmallRun run_small(const json& scene) {
    const Scene s = parse_scene(scene);
    Engine e(s);
    const Scene resolved = resolved_for(s, e);
    const AnalysisSpec& an = resolved.analysis;
    AngleMeter meter({an.slice_width_m, {an.column_width_m, an.chord_fraction, an.s_shape_threshold_deg}});
    SmallRun r;
    r.report = run_phases(e, {&meter}, nullptr, resolved.output.snapshot_interval_s);
    r.angles = meter.results();
    r.max_pair = e.max_pair_overlap();
    r.max_wall = e.max_wall_overlap();
    r.promised_pair = e.constants().expected_max_overlap_pair;
    r.promised_wall = e.constants().expected_max_overlap_wall;
    r.grains = e.size();
    e.check_finite();
    const Grains& g = e.grains();
    for (std::size_t i = 0; i < g.size(); ++i) {
        const Vec3 x = g.position[i];
        if (std::hypot(x.x, x.y) > e.scene().drum.radius_m || x.z < 0 || x.z > e.scene().drum.length_m)
            r.all_inside = false;
    }
    return r;
}

double middle(const SmallRun& r) {
    const auto& v = r.angles["theta_middle_deg"]["value"];
    return v.is_number() ? v.get<double>() : NAN;
}

// Kinetic energy before and after an oblique collision of two grains.
std::pair<double, double> oblique_pair(double e_pp, double offset_fraction, double speed) {
    const double d = 0.002;
    json particles = {grain({-0.6 * d, -offset_fraction * d, 0.05}, {speed, 0, 0}, d),
                      grain({0.6 * d, 0, 0.05}, {-speed, 0, 0}, d)};
    Engine e(
        explicit_scene(particles, {{"contact", {{"restitution_pp", e_pp}, {"restitution_pw", std::max(e_pp, 0.2)}}}}));
    const double before = e.kinetic_energy_j();
    for (int k = 0; k < 20000; ++k) e.step();
    return {before, e.kinetic_energy_j()};
}

}  // namespace

TEST_CASE("extremes: g = 274 m/s^2 keeps overlaps under the engine's promise, settles and measures", "[extremes]") {
    SmallRun r = run_small(small_scene({{"gravity_m_s2", {0, -274, 0}},
                                        {"contact", {{"stiffness_n_m", 20000}}},
                                        {"phases", {{"settle_max_s", 0.15}}}}));
    INFO("pair overlap " << r.max_pair << " (promised " << r.promised_pair << "), wall " << r.max_wall << " (promised "
                         << r.promised_wall << ")");
    CHECK(r.report.settled);
    CHECK(r.max_pair > 0);
    CHECK(r.max_pair <= r.promised_pair);
    CHECK(r.max_wall <= r.promised_wall);
    CHECK(r.promised_pair < 0.05);
    CHECK(std::isfinite(middle(r)));
    CHECK(r.all_inside);
}

TEST_CASE("extremes: the centrifugal transition is classified on both sides", "[extremes]") {
    // Omega_c = sqrt(sqrt(2) g / (R sin Theta_0)): at 30 rpm in R = 1.5 cm, g_c = Omega^2 R sin(Theta_0)/sqrt(2)
    // = 0.07 m/s^2 for Theta_0 = 40 deg.
    SECTION("g = 0.45 m/s^2 (6x g_c): a free surface, not carried round") {
        SmallRun r = run_small(small_scene({{"gravity_m_s2", {0, -0.45, 0}}, {"phases", {{"settle_max_s", 0.8}}}}));
        INFO(r.angles["regime"] << ", centroid " << r.angles["bed_centroid_over_r"] << " R, Theta " << middle(r));
        CHECK(r.angles["regime"] != "centrifugal");
        CHECK(r.angles["bed_centroid_over_r"].get<double>() > 0.3);
        CHECK(std::isfinite(middle(r)));
    }
    SECTION("g = 0.012 m/s^2 (g_c / 6): the bed is carried round the wall") {
        SmallRun r = run_small(
            small_scene({{"gravity_m_s2", {0, -0.012, 0}},
                         {"phases", {{"settle_max_s", 0.0}, {"transient_rev", 1.0}, {"measure_rev", 0.25}}}}));
        INFO(r.angles["regime"] << ", centroid " << r.angles["bed_centroid_over_r"] << " R");
        CHECK(r.angles["regime"] == "centrifugal");
        CHECK(r.angles["warnings"].dump().find("carried round") != std::string::npos);
        CHECK(r.all_inside);
    }
}

TEST_CASE("extremes: grains of d/R = 0.2 run, and the angle is flagged ill-defined", "[extremes]") {
    SmallRun r = run_small(small_scene(
        {{"grains", {{"diameter_m", 0.003}}}, {"drum", {{"length_m", 0.009}}}, {"fill", {{"packing_fraction", 0.5}}}}));
    INFO(r.grains << " grains, regime " << r.angles["regime"] << ", line error " << r.angles["middle_line_fit_err_deg"]
                  << ", warnings " << r.angles["warnings"]);
    CHECK(r.grains > 50);
    CHECK(r.angles["regime"] == "ill-defined");
    CHECK(r.all_inside);
}

TEST_CASE("extremes: restitution 0.99 never gains energy; 0.05 is refused with the reachable limit", "[extremes]") {
    for (double offset : {0.0, 0.3, 0.7, 0.95}) {
        auto [before, after] = oblique_pair(0.99, offset, 0.5);
        INFO("offset " << offset << ": " << before << " -> " << after);
        CHECK(after <= before * (1 + 1e-12));
        if (offset == 0.0) CHECK(after / before == Approx(0.99 * 0.99).epsilon(0.02));
    }
    try {
        parse_scene(small_scene({{"contact", {{"restitution_pp", 0.05}}}}));
        Engine e(parse_scene(small_scene({{"contact", {{"restitution_pp", 0.05}}}})));
        FAIL("restitution 0.05 was accepted");
    } catch (const ConfigError& err) {
        CHECK_THAT(err.what(),
                   Catch::Contains("contact.restitution_pp = 0.05") && Catch::Contains("expected at least"));
    }
}

TEST_CASE("extremes: 100x stiffer contacts shrink dt tenfold; a dt above the bound is refused with it", "[extremes]") {
    Engine soft(parse_scene(small_scene(json::object())));
    Engine stiff(parse_scene(small_scene({{"contact", {{"stiffness_n_m", 100000}}}})));
    CHECK(stiff.dt() / soft.dt() == Approx(0.1).epsilon(0.02));
    CHECK(stiff.constants().stability_dt_s / soft.constants().stability_dt_s == Approx(0.1).epsilon(0.02));
    const double too_big = 1.5 * stiff.constants().stability_dt_s;
    try {
        Engine e(parse_scene(small_scene({{"contact", {{"stiffness_n_m", 100000}}}, {"time", {{"dt_s", too_big}}}})));
        FAIL("a dt above the stability bound was accepted");
    } catch (const ConfigError& err) {
        CHECK_THAT(err.what(), Catch::Contains("time.dt_s") && Catch::Contains("expected at most"));
    }
}

TEST_CASE("extremes: Omega = 0 rests; Omega = 200 rpm runs without NaN and keeps every grain in", "[extremes]") {
    SmallRun rest = run_small(small_scene({{"drum", {{"omega_rpm", 0}}}}));
    INFO("at rest: Theta " << middle(rest) << ", regime " << rest.angles["regime"]);
    CHECK(rest.all_inside);
    CHECK(std::abs(middle(rest)) < 25);  // a bed poured flat and never turned
    SmallRun fast = run_small(small_scene({{"drum", {{"omega_rpm", 200}}},
                                           {"phases", {{"transient_rev", 1}, {"measure_rev", 1}}},
                                           {"output", {{"snapshot_interval_s", 0.02}}}}));
    INFO("200 rpm (Froude 0.67): regime " << fast.angles["regime"] << ", centroid "
                                          << fast.angles["bed_centroid_over_r"]);
    CHECK(fast.all_inside);
    CHECK(fast.max_pair <= fast.promised_pair);
}

TEST_CASE("extremes: a 10:1 polydisperse bed keeps a short neighbour list", "[extremes]") {
    auto pairs_per_grain = [](const json& grains) {
        // The insertion lattice is spaced by the largest grain, so a 10:1 bed only fits loosely.
        Engine e(
            parse_scene(small_scene({{"grains", grains},
                                     {"drum", {{"radius_m", 0.025}, {"length_m", 0.016}}},
                                     {"fill", {{"fraction", 0.25}, {"packing_fraction", 0.3}}},
                                     {"phases", {{"settle_max_s", 0.4}, {"transient_rev", 0}, {"measure_rev", 0}}}})));
        run_phases(e, {}, nullptr);
        return std::make_pair(double(e.neighbours().pair_count()) / double(e.size()), e.size());
    };
    const auto mono = pairs_per_grain({{"diameter_m", 0.002}});
    const auto poly =
        pairs_per_grain({{"diameter_m", 0.0022}, {"spread", {{"type", "uniform"}, {"half_width_m", 0.0018}}}});
    INFO("pairs per grain: monodisperse " << mono.first << " (" << mono.second << " grains), 10:1 " << poly.first
                                          << " (" << poly.second << " grains)");
    // The list keeps only pairs within r_i + r_j + skin, whatever the size ratio.
    CHECK(poly.first < 2.0 * mono.first);
    CHECK(poly.first < 12);
}

TEST_CASE("extremes: the watchdog names the grain and the step", "[extremes][unit]") {
    const double d = 0.002;
    SECTION("a non-finite velocity") {
        Engine e(explicit_scene({grain({0, 0, 0.05}, {0, 0, 0}, d), grain({0.01, 0, 0.05}, {0, 0, 0}, d)}));
        EngineState s = e.state();
        s.grains.velocity[1] = {NAN, 0, 0};
        e.restore(s);
        try {
            e.step();
            FAIL("no error");
        } catch (const SimulationError& err) {
            CHECK(err.grain_id == s.grains.id[1]);
            CHECK(err.step == 1);
            CHECK_THAT(err.what(), Catch::Contains("non-finite velocity") && Catch::Contains("stability bound"));
        }
    }
    SECTION("a grain outside the drum") {
        Engine e(explicit_scene({grain({0, 0, 0.05}, {0, 0, 0}, d), grain({0.01, 0, 0.05}, {0, 0, 0}, d)}));
        EngineState s = e.state();
        s.grains.position[0] = {0.06, 0, 0.05};  // R = 0.05
        s.grains.velocity[0] = {1, 0, 0};
        e.restore(s);
        try {
            for (int k = 0; k < 100; ++k) e.step();
            FAIL("no error");
        } catch (const SimulationError& err) {
            CHECK(err.grain_id == s.grains.id[0]);
            CHECK_THAT(err.what(), Catch::Contains("left the drum") && Catch::Contains("likely cause"));
        }
    }
}
