// Unit: scene parsing and validation.
#include <catch2/catch.hpp>

#include "engine/contact_constants.hpp"
#include "engine/engine.hpp"
#include "scene/scene_json.hpp"

using namespace repose;
using nlohmann::json;

static std::string error_of(const json& j) {
    try {
        Scene s = parse_scene(j);
        Engine e(s);  // derived checks (dt bound, restitution) happen here
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST_CASE("defaults are the paper's mustard seeds in the R = 3.5 cm drum at 20 rpm", "[unit]") {
    Scene s = parse_scene(json::object());
    CHECK(s.drum.radius_m == 0.035);
    CHECK(s.drum.omega_rpm == 20.0);
    CHECK(s.grains.diameter_m == 0.0025);
    CHECK(s.grains.density_kg_m3 == 1300.0);
    CHECK(s.contact.restitution_pp == 0.56);
    CHECK(s.contact.restitution_pw == 0.77);
    CHECK(s.contact.friction_pp == 0.2);
    CHECK(s.contact.friction_pw == 0.4);
    CHECK(*s.contact.stiffness_n_m == 6e4);
    CHECK(s.fill.fraction == 0.5);
    CHECK(s.gravity_m_s2.y == -9.81);
}

TEST_CASE("the resolved scene round-trips through JSON", "[unit]") {
    json in = {{"drum", {{"radius_m", 0.02}, {"length_m", 0.03}}},
               {"grains", {{"diameter_m", 0.003}, {"spread", {{"type", "normal"}, {"std_m", 0.0002}}}}},
               {"contact", {{"contact_time_s", 1e-4}}}};
    Scene a = parse_scene(in);
    json echoed = scene_to_json(a);
    Scene b = parse_scene(echoed);
    CHECK(scene_to_json(b) == echoed);
    CHECK(scene_hash(a) == scene_hash(b));
    CHECK(echoed["grains"]["spread"]["truncate_sigma"] == 2.0);
}

TEST_CASE("unknown keys are errors with a did-you-mean", "[unit]") {
    std::string e = error_of({{"drum", {{"radius_mm", 0.03}}}});
    CHECK_THAT(e, Catch::Contains("drum.radius_mm"));
    CHECK_THAT(e, Catch::Contains("did you mean \"radius_m\""));
    e = error_of({{"gravity", {0, -9.81, 0}}});
    CHECK_THAT(e, Catch::Contains("gravity: unknown key"));
    CHECK_THAT(e, Catch::Contains("gravity_m_s2"));
}

TEST_CASE("bad values name the key, the value and what was expected", "[unit]") {
    std::string e = error_of({{"drum", {{"radius_m", -0.1}}}});
    CHECK_THAT(e, Catch::Contains("drum.radius_m = -0.1") && Catch::Contains("expected a number > 0"));
    e = error_of({{"drum", {{"radius_m", "big"}}}});
    CHECK_THAT(e, Catch::Contains("drum.radius_m = \"big\"") && Catch::Contains("expected a number"));
    e = error_of({{"fill", {{"fraction", 1.5}}}});
    CHECK_THAT(e, Catch::Contains("fill.fraction = 1.5"));
    e = error_of({{"drum", {{"length_m", 0.001}}}});
    CHECK_THAT(e, Catch::Contains("drum.length_m"));
    e = error_of({{"time", {{"dt_s", -1e-6}}}});
    CHECK_THAT(e, Catch::Contains("time.dt_s = -1e-06"));
    e = error_of({{"contact", {{"restitution_pp", 1.2}}}});
    CHECK_THAT(e, Catch::Contains("contact.restitution_pp = 1.2"));
    e = error_of({{"contact", {{"stiffness_n_m", 1e4}, {"contact_time_s", 1e-4}}}});
    CHECK_THAT(e, Catch::Contains("not both"));
}

TEST_CASE("an explicit dt above the stability bound is refused with the numbers", "[unit]") {
    json j = {{"drum", {{"length_m", 0.01}}}, {"time", {{"dt_s", 1e-4}}}};
    std::string e = error_of(j);
    CHECK_THAT(e, Catch::Contains("time.dt_s = 0.0001") && Catch::Contains("expected at most") &&
                      Catch::Contains("stability bound"));
    // Just below the bound it is accepted.
    Scene s = parse_scene({{"drum", {{"length_m", 0.01}}}, {"fill", {{"fraction", 0.05}}}});
    Engine probe(s);
    double bound = probe.constants().stability_dt_s;
    json ok = {{"drum", {{"length_m", 0.01}}}, {"fill", {{"fraction", 0.05}}}, {"time", {{"dt_s", 0.5 * bound}}}};
    CHECK(error_of(ok).empty());
}

TEST_CASE("restitution the clamped linear law cannot reach is refused", "[unit]") {
    std::string e = error_of({{"contact", {{"restitution_pw", 0.05}}}, {"drum", {{"length_m", 0.01}}}});
    CHECK_THAT(e, Catch::Contains("contact.restitution_pw = 0.05") && Catch::Contains("expected at least"));
}

TEST_CASE("malformed JSON reports line and column", "[unit]") {
    try {
        parse_json_text("{\n  \"drum\": {\"radius_m\": 0.03,,}\n}", "scene.json");
        FAIL("no error");
    } catch (const ConfigError& e) {
        CHECK_THAT(std::string(e.what()), Catch::StartsWith("scene.json:2:"));
    }
}

TEST_CASE("--set overrides reach nested keys and are checked like the file", "[unit]") {
    json doc = {{"drum", {{"radius_m", 0.03}}}};
    apply_override(doc, "drum.omega_rpm=5");
    apply_override(doc, "name=hello");
    CHECK(doc["drum"]["omega_rpm"] == 5);
    CHECK(doc["name"] == "hello");
    apply_override(doc, "drum.radiu_m=1");
    CHECK_THROWS_WITH(parse_scene(doc), Catch::Contains("did you mean"));
}

TEST_CASE("contact time targets give the stiffness back", "[unit]") {
    Scene s = parse_scene(
        {{"drum", {{"length_m", 0.01}}}, {"fill", {{"fraction", 0.05}}}, {"contact", {{"contact_time_s", 1.1e-4}}}});
    Engine e(s);
    CHECK(e.constants().contact_time_pair_s == Approx(1.1e-4).epsilon(1e-9));
    // The paper's stiffness, read as a linear spring, gives about 3e-5 s for 2.5 mm seeds.
    Scene paper = parse_scene({{"drum", {{"length_m", 0.01}}}, {"fill", {{"fraction", 0.05}}}});
    Engine p(paper);
    CHECK(p.constants().contact_time_pair_s == Approx(2.7e-5).epsilon(0.05));
    CHECK(p.constants().dt_s == Approx(1.35e-6).epsilon(0.05));
}

TEST_CASE("a named material fills the grains and contact keys the scene leaves out", "[unit]") {
    Scene s = parse_scene(json{{"material", "mustard_seeds_paper_printed"}, {"contact", {{"friction_pw", 0.7}}}});
    CHECK(s.material == "mustard_seeds_paper_printed");
    CHECK(s.contact.friction_pp == 0.2);
    CHECK(s.contact.stiffness_n_m == 60000.0);
    CHECK(s.contact.friction_pw == 0.7);  // the scene's own key wins
    CHECK(s.grains.diameter_m == 0.0025);
    // The resolved scene names the material and reads back to itself.
    const json resolved = scene_to_json(s);
    CHECK(resolved["material"] == "mustard_seeds_paper_printed");
    CHECK(scene_to_json(parse_scene(resolved)) == resolved);
    // A scene without one echoes no material (its keys and hashes are what they were).
    CHECK_FALSE(scene_to_json(parse_scene(json::object())).contains("material"));
    CHECK_THAT(error_of(json{{"material", "mustard"}}),
               Catch::Matchers::Contains("material = \"mustard\": expected one of the built-in materials"));
    CHECK_THAT(error_of(json{{"material", 3}}), Catch::Matchers::Contains("expected a material name"));
}

TEST_CASE("deep JSON, huge files and out-of-range --set values are refused, not crashed on", "[unit]") {
    const std::string deep = std::string(200000, '[') + std::string(200000, ']');
    CHECK_THROWS_WITH(parse_json_text(deep, "deep.json"), Catch::Matchers::Contains("nested deeper than 64 levels"));
    const std::string deep_scene = "{\"drum\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
    CHECK_THROWS_AS(parse_json_text(deep_scene, "s.json"), ConfigError);
    CHECK_NOTHROW(parse_json_text("{\"a\": [[[1]]]}", "ok.json"));
    CHECK_THROWS_WITH(read_json_file("/dev/zero"), Catch::Matchers::Contains("larger than 64 MiB"));
    CHECK_THROWS_WITH(read_json_file("/tmp"), Catch::Matchers::Contains("is a directory"));
    CHECK_THROWS_WITH(parse_assignment("drum.radius_m=1e999"),
                      Catch::Matchers::Contains("within the range of a double"));
    CHECK_THROWS_AS(parse_assignment("drum.radius_m=" + std::string(1000, '[') + std::string(1000, ']')), ConfigError);
}

TEST_CASE("an accuracy-driven run length: floors, ceilings, targets and their refusals", "[unit][run_length]") {
    const json accuracy = {{"length", "accuracy"}, {"transient_rev", 0.5}, {"measure_rev", 1}};
    Scene s = parse_scene({{"phases", accuracy}, {"preset", "fast"}});
    CHECK(s.phases.accuracy_driven());
    CHECK(s.phases.transient_max_rev == 3.0);  // max(3, 4 x 0.5)
    CHECK(s.phases.measure_max_rev == 6.0);
    CHECK(s.analysis.target_error_deg == 0.5);  // the fast preset's
    CHECK(s.analysis.target_error_zeta_rel == 0.3);
    CHECK(scene_hash(parse_scene(json::object())) == scene_hash(parse_scene({{"phases", {{"length", "fixed"}}}})));
    const Scene again = parse_scene(scene_to_json(s));
    CHECK(scene_hash(again) == scene_hash(s));

    CHECK(error_of({{"phases", {{"measure_max_rev", 4}}}}).find("phases.measure_max_rev") != std::string::npos);
    CHECK(error_of({{"analysis", {{"target_error_deg", 0.2}}}}).find("analysis.target_error_deg") != std::string::npos);
    json low = accuracy;
    low["measure_max_rev"] = 0.5;
    CHECK(error_of({{"phases", low}}).find("at least phases.measure_rev = 1") != std::string::npos);
    CHECK(error_of({{"phases", accuracy}, {"analysis", {{"enabled", false}}}}).find("analysis.enabled") !=
          std::string::npos);
}
