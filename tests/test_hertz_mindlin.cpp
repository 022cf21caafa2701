// Physics of the second contact law (engine/laws/hertz_mindlin.hpp): the damped Hertz
// collision against its closed forms, restitution in the engine at any speed, a sphere that
// slides into rolling at 5/7 of its speed, the rolling-resistance limit on a slope, and the
// contact memory that follows its grains across list rebuilds and checkpoints.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/config_error.hpp"
#include "engine/contact_constants.hpp"
#include "engine/pair_memory.hpp"
#include "engine/units.hpp"
#include "helpers.hpp"

using namespace repose;
using namespace repose::test;

namespace {

nlohmann::json hertz(const nlohmann::json& more = nlohmann::json::object()) {
    nlohmann::json c = {{"law", "hertz_mindlin"}, {"youngs_modulus_pa", 5e6}, {"poisson_ratio", 0.3}};
    c.merge_patch(more);
    return {{"contact", c}};
}

// Two equal grains approaching along x at +-v/2, contact beginning at a fraction `phase` of
// a step; the restitution and the overlap's duration.
std::pair<double, double> pair_collision(double d, double v, double e_pp, double phase) {
    const nlohmann::json extra = hertz({{"restitution_pp", e_pp}});
    const double dt =
        Engine(
            explicit_scene({grain({-d, 0, 0.05}, {0.5 * v, 0, 0}, d), grain({d, 0, 0.05}, {-0.5 * v, 0, 0}, d)}, extra))
            .dt();
    const double gap = 0.2 * d + phase * dt * v;
    nlohmann::json particles = {grain({-0.5 * d - 0.5 * gap, 0, 0.05}, {0.5 * v, 0, 0}, d),
                                grain({0.5 * d + 0.5 * gap, 0, 0.05}, {-0.5 * v, 0, 0}, d)};
    Engine e(explicit_scene(particles, extra));
    double t_in = -1, t_out = -1, prev = -gap;
    for (int k = 0; k < 1000000 && t_out < 0; ++k) {
        e.step();
        const std::size_t a = index_of(e, 0), b = index_of(e, 1);
        const double overlap = d - norm(e.grains().position[b] - e.grains().position[a]);
        if (overlap > 0 && t_in < 0) t_in = e.time_s() - e.dt() * overlap / (overlap - prev);
        if (t_in >= 0 && overlap <= 0) t_out = e.time_s() - e.dt() * overlap / (overlap - prev);
        prev = overlap;
    }
    const std::size_t a = index_of(e, 0), b = index_of(e, 1);
    return {(e.grains().velocity[b].x - e.grains().velocity[a].x) / v, t_out - t_in};
}

// A grain on the end cap z = 0, gravity tilted by alpha from the cap's normal (downhill +x).
Engine grain_on_slope(double alpha, const nlohmann::json& contact, Vec3 v0 = {}) {
    const double d = 0.004, g = 9.81;
    nlohmann::json extra = hertz(contact);
    extra["gravity_m_s2"] = {g * std::sin(alpha), 0.0, -g * std::cos(alpha)};
    return Engine(explicit_scene(nlohmann::json::array({grain({0, 0, 0.5 * d}, v0, d)}), extra));
}

}  // namespace

TEST_CASE("the damped Hertz collision: elastic closed forms, and the damping that gives a restitution",
          "[unit][physics]") {
    // Elastic Hertz in units m* = v0 = (4/3) E* sqrt(R*) = 1: deepest overlap (5/4)^(2/5), and
    // a duration of 2.9432 times it (Johnson, Contact Mechanics, 11.2).
    const HertzCollision elastic = hertz_collision(0.0);
    CHECK(elastic.restitution == Approx(1.0).epsilon(1e-6));
    CHECK(elastic.max_overlap == Approx(std::pow(1.25, 0.4)).epsilon(1e-6));
    CHECK(elastic.duration == Approx(2.9432 * std::pow(1.25, 0.4)).epsilon(2e-4));
    for (double e : {0.2, 0.56, 0.77, 0.95}) {
        const double a = hertz_damping_for_restitution(e);
        INFO("e = " << e << ", a = " << a);
        CHECK(hertz_collision(a).restitution == Approx(e).epsilon(1e-6));
        CHECK(hertz_collision(a).max_overlap < elastic.max_overlap);
    }
    CHECK_THROWS(hertz_damping_for_restitution(0.0));
}

TEST_CASE("Hertz-Mindlin collisions in the engine give the restitution and contact time asked for, at any speed",
          "[physics]") {
    // dt is t_c/20 of an impact at the scene's speed estimate (here the grains' own 2 |v|, at
    // least sqrt(2 g d)); slower impacts last longer (t_c ~ v^-1/5) and take more steps.
    const double d = 0.003;
    for (double v : {0.1, 1.0, 4.0}) {
        double mean_e = 0, lowest = 1, highest = 0, mean_t = 0;
        constexpr int kPhases = 8;
        for (int p = 0; p < kPhases; ++p) {
            const auto [e, t_c] = pair_collision(d, v, 0.56, (p + 0.5) / kPhases);
            mean_e += e / kPhases;
            mean_t += t_c / kPhases;
            lowest = std::min(lowest, e);
            highest = std::max(highest, e);
        }
        // The continuous collision's duration, from hertz_collision's units to seconds.
        const double m_eff = 0.5 * 1300.0 * M_PI / 6.0 * d * d * d, r_eff = 0.25 * d;
        const double e_star = 5e6 / (2.0 * (1.0 - 0.09));
        const double unit_s = std::pow(m_eff * v * v / (4.0 / 3.0 * e_star * std::sqrt(r_eff)), 0.4) / v;
        const double expected_t = hertz_collision(hertz_damping_for_restitution(0.56)).duration * unit_s;
        INFO("v = " << v << " m/s: e = " << mean_e << " (" << lowest << " to " << highest
                    << " with the entry phase), t_c = " << mean_t << " s (continuous " << expected_t << ")");
        // The dt correction holds the mean over entry phases; one collision scatters with its phase.
        CHECK(mean_e == Approx(0.56).epsilon(0.006));
        CHECK(highest - lowest < 0.03);
        CHECK(mean_t == Approx(expected_t).epsilon(0.02));
    }
}

TEST_CASE("a Hertz-Mindlin grain bounces off a wall with restitution_pw", "[physics]") {
    const double d = 0.003, v = 1.0;
    const nlohmann::json extra = hertz({{"restitution_pw", 0.77}});
    const double dt = Engine(explicit_scene(nlohmann::json::array({grain({0, 0, d}, {0, 0, -v}, d)}), extra)).dt();
    double mean_e = 0;
    for (int p = 0; p < 8; ++p) {
        const double gap = 0.2 * d + (p + 0.5) / 8 * dt * v;
        Engine e(explicit_scene(nlohmann::json::array({grain({0, 0, 0.5 * d + gap}, {0, 0, -v}, d)}), extra));
        while (!(e.grains().velocity[0].z > 0 && e.grains().position[0].z > 0.5 * d)) e.step();
        mean_e += e.grains().velocity[0].z / v / 8;
    }
    INFO("e_pw = " << mean_e);
    CHECK(mean_e == Approx(0.77).epsilon(0.006));
}

TEST_CASE("a sphere launched sliding on a plane rolls at 5/7 of its speed once friction has spun it up", "[physics]") {
    const double v0 = 0.2;
    Engine e = grain_on_slope(0.0, {{"friction_pw", 0.4}, {"restitution_pw", 0.3}}, {v0, 0, 0});
    e.advance(0.1);  // slipping ends after 2 v0 / (7 mu g) = 15 ms
    const Vec3 v = e.grains().velocity[0], w = e.grains().angular_velocity[0];
    const double r = e.grains().radius[0];
    INFO("v = " << v.x << " m/s, omega_y r = " << w.y * r << " m/s");
    CHECK(v.x == Approx(5.0 / 7.0 * v0).epsilon(0.01));
    CHECK(w.y * r == Approx(v.x).epsilon(0.01));  // rolling: the contact point at rest
    // Rolling without resistance keeps its speed.
    e.advance(0.05);
    CHECK(e.grains().velocity[0].x == Approx(5.0 / 7.0 * v0).epsilon(0.01));
}

TEST_CASE("rolling resistance holds a sphere on a slope below tan(alpha) = mu_r and rolls it above", "[physics]") {
    const double mu_r = 0.15;
    for (const char* model : {"constant", "epsd"}) {
        const nlohmann::json contact = {{"friction_pw", 0.8},
                                        {"restitution_pw", 0.3},
                                        {"rolling_resistance", {{"model", model}, {"friction_pw", mu_r}}}};
        INFO("model " << model);
        {
            Engine held = grain_on_slope(std::atan(0.8 * mu_r), contact);
            held.advance(0.05);  // the first bounce dies out
            const double x0 = held.grains().position[0].x;
            held.advance(0.2);
            const double drift = held.grains().position[0].x - x0;
            INFO("drift " << drift << " m in 0.2 s");
            // The spring (epsd) holds it still; the constant torque, which can only answer a
            // rolling that has begun, lets it creep at about g sin(alpha) dt (2e-5 m/s here),
            // a thousandth of the distance it rolls above the limit.
            CHECK(std::abs(drift) < (std::string(model) == "epsd" ? 1e-8 : 1e-5));
            CHECK(std::abs(held.grains().velocity[0].x) < 1e-4);
        }
        {
            // Above the limit it rolls at a = (5/7) g (sin alpha - mu_r cos alpha).
            const double alpha = std::atan(1.5 * mu_r);
            Engine rolls = grain_on_slope(alpha, contact);
            rolls.advance(0.05);
            const double v0 = rolls.grains().velocity[0].x, t0 = rolls.time_s();
            rolls.advance(0.1);
            const double a = (rolls.grains().velocity[0].x - v0) / (rolls.time_s() - t0);
            const double expected = 5.0 / 7.0 * 9.81 * (std::sin(alpha) - mu_r * std::cos(alpha));
            INFO("a = " << a << " m/s^2, expected " << expected);
            CHECK(a == Approx(expected).epsilon(0.02));
        }
    }
}

TEST_CASE("a contact's memory follows its two grains across a list rebuild, whichever holds the entry", "[unit]") {
    // Old list: grain 0 (id 7) lists grain 1 (id 3); grain 1 lists grain 2 (id 9).
    const std::vector<std::uint32_t> id_old = {7, 3, 9}, start_old = {0, 1, 2, 2}, partner_old = {1, 2};
    PairMemory old;
    old.spring = {{1, 2, 3}, {0, 0, 0}};
    old.rolling = {{0, 0, 1}, {0, 0, 0}};
    std::vector<CarriedContact> carried;
    collect_pair_memory(start_old, partner_old, id_old, old, carried);
    REQUIRE(carried.size() == 1);  // the empty contact is not carried
    // New order: ids 3, 9, 7; the (3, 7) contact is now held by id 3, the other way round.
    const std::vector<std::uint32_t> id_new = {3, 9, 7}, start_new = {0, 2, 2, 2}, partner_new = {2, 1};
    PairMemory placed;
    place_pair_memory(carried, start_new, partner_new, id_new, placed);
    REQUIRE(placed.spring.size() == 2);
    CHECK(placed.spring[0].x == -1.0);  // the spring on id 3 is the negative of the one on id 7
    CHECK(placed.spring[0].z == -3.0);
    CHECK(placed.rolling[0].z == -1.0);
    CHECK(norm2(placed.spring[1]) == 0.0);  // (3, 9) remembered nothing
}

TEST_CASE("a Hertz-Mindlin bed continues bit for bit from its saved state, memory and rotation included", "[physics]") {
    nlohmann::json j = hertz({{"rolling_resistance", {{"model", "epsd"}, {"friction_pp", 0.1}, {"friction_pw", 0.1}}}});
    j["drum"] = {{"radius_m", 0.02}, {"length_m", 0.012}, {"omega_rpm", 30}};
    j["grains"] = {{"diameter_m", 0.003}};
    j["fill"] = {{"fraction", 0.4}};
    const Scene scene = parse_scene(j);
    Engine a(scene);
    a.set_omega(rad_s_from_rpm(30));
    a.advance(0.15);
    REQUIRE(a.neighbour_rebuilds() > 1);
    const EngineState saved = a.state();
    std::size_t remembered = 0;
    for (const Vec3& s : saved.pair_spring) remembered += norm2(s) > 0;
    CHECK(remembered > 0);
    Engine b(scene);
    b.restore(saved);
    a.advance(0.05);
    b.advance(0.05);
    const std::size_t rebuilds_between = a.neighbour_rebuilds() - saved.rebuilds;
    CHECK(rebuilds_between > 0);
    for (std::size_t i = 0; i < a.size(); ++i) {
        REQUIRE(a.grains().position[i].x == b.grains().position[i].x);
        REQUIRE(a.grains().angular_velocity[i].z == b.grains().angular_velocity[i].z);
    }
}

TEST_CASE("a scene names its law, and each law refuses the other's keys by name", "[unit]") {
    auto refusal = [](const nlohmann::json& contact) -> std::string {
        try {
            parse_scene({{"contact", contact}});
            return "";
        } catch (const ConfigError& e) {
            return e.what();
        }
    };
    CHECK(refusal({{"law", "hertz_mindlin"}, {"youngs_modulus_pa", 2e7}}) == "");
    CHECK_THAT(refusal({{"law", "hertz_mindlin"}, {"stiffness_n_m", 1000}}),
               Catch::Contains("contact.stiffness_n_m") && Catch::Contains("linear_dashpot"));
    CHECK_THAT(refusal({{"youngs_modulus_pa", 2e7}}),
               Catch::Contains("contact.youngs_modulus_pa") && Catch::Contains("hertz_mindlin"));
    CHECK_THAT(refusal({{"law", "hooke"}}), Catch::Contains("contact.law"));
    CHECK_THAT(refusal({{"law", "hertz_mindlin"}, {"rolling_resistance", {{"friction_pp", 0.1}}}}),
               Catch::Contains("contact.rolling_resistance.model"));
    CHECK_THAT(refusal({{"law", "hertz_mindlin"}, {"rolling_resistance", {{"model", "epsd"}}}}),
               Catch::Contains("rolling friction above 0"));
    CHECK_THAT(refusal({{"law", "hertz_mindlin"}, {"poisson_ratio", 0.5}}), Catch::Contains("contact.poisson_ratio"));
    // The paper's law echoes without a "law" key: its scenes keep their hashes.
    CHECK_FALSE(scene_to_json(parse_scene(nlohmann::json::object()))["contact"].contains("law"));
    CHECK(scene_to_json(parse_scene({{"contact", {{"law", "hertz_mindlin"}}}}))["contact"]["law"] == "hertz_mindlin");
}
