// Unit: presets (engine/presets.cpp) and the axial boundary that "auto" picks from what the
// analysis needs (engine/scene_json.cpp).
#include <catch2/catch.hpp>

#include "scene/presets.hpp"
#include "scene/scene_json.hpp"

using namespace repose;
using nlohmann::json;

namespace {

std::string error_of(const json& j) {
    try {
        parse_scene(j);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("presets fill in only what the scene leaves out", "[unit]") {
    const Scene fast = parse_scene({{"preset", "fast"}});
    CHECK(fast.preset == "fast");
    CHECK(*fast.time.steps_per_contact == 10);
    CHECK(fast.phases.transient_rev == 0.5);
    CHECK(fast.phases.measure_rev == 1);
    // A key the scene sets wins.
    const Scene mixed = parse_scene({{"preset", "accurate"}, {"phases", {{"measure_rev", 7}}}});
    CHECK(mixed.phases.measure_rev == 7);
    CHECK(mixed.phases.transient_rev == 1);
    CHECK(*mixed.time.steps_per_contact == 30);
    // An explicit dt excludes steps_per_contact instead of clashing with it.
    const Scene dt = parse_scene({{"preset", "fast"}, {"time", {{"dt_s", 1e-6}}}});
    CHECK(*dt.time.dt_s == 1e-6);
    CHECK_FALSE(dt.time.steps_per_contact.has_value());
    // The material is never a preset's business.
    CHECK(*fast.contact.stiffness_n_m == *parse_scene(json::object()).contact.stiffness_n_m);
}

TEST_CASE("the default scene is the balanced preset, and the struct defaults agree with it", "[unit]") {
    const Scene plain = parse_scene(json::object());
    CHECK(plain.preset == "balanced");
    // Scene's member defaults (what code that builds a Scene by hand gets) are the same numbers.
    const Scene by_hand;
    const json settings = preset_settings_json(find_preset(kDefaultPreset));
    CHECK(settings["time.steps_per_contact"] == *by_hand.time.steps_per_contact);
    CHECK(settings["phases.transient_rev"] == by_hand.phases.transient_rev);
    CHECK(settings["phases.measure_rev"] == by_hand.phases.measure_rev);
    CHECK(scene_to_json(plain) == scene_to_json(parse_scene({{"preset", "balanced"}})));
}

TEST_CASE("a preset scene's resolved JSON reads back the same", "[unit]") {
    for (const auto& p : presets()) {
        const Scene a = parse_scene({{"preset", p.name}, {"analysis", {{"needs", {"theta_middle"}}}}});
        const json echoed = scene_to_json(a);
        CHECK(scene_to_json(parse_scene(echoed)) == echoed);
    }
}

TEST_CASE("an unknown preset names the key and the choices", "[unit]") {
    const std::string e = error_of({{"preset", "fastest"}});
    CHECK_THAT(e, Catch::Contains("preset = \"fastest\""));
    CHECK_THAT(e, Catch::Contains("\"fast\", \"balanced\", \"accurate\""));
    CHECK_THAT(error_of({{"preset", 3}}), Catch::Contains("a preset name"));
}

TEST_CASE("auto models only what analysis.needs asks for", "[unit]") {
    const double d = 0.0025, L = 0.206;
    // Everything (the default): the whole drum.
    const Scene all = parse_scene(json::object());
    CHECK_FALSE(all.drum.periodic_axis);
    CHECK_FALSE(all.drum.mirror_axis);
    CHECK(all.drum.length_m == L);
    // Only the middle angle: a periodic slab of 8 diameters standing for the drum.
    const Scene middle = parse_scene({{"analysis", {{"needs", {"theta_middle"}}}}});
    CHECK(middle.drum.periodic_axis);
    CHECK(middle.drum.length_m == Approx(8 * d));
    CHECK(middle.drum.requested_length_m == L);
    CHECK_THAT(middle.drum.auto_choice, Catch::Contains("periodic slab"));
    // A drum shorter than the slab stays as long as it is.
    CHECK(parse_scene({{"drum", {{"length_m", 0.01}}}, {"analysis", {{"needs", {"theta_middle"}}}}}).drum.length_m ==
          0.01);
    // A symmetric profile: half the drum with a mirror cap.
    const Scene half = parse_scene({{"analysis", {{"needs", {"theta_middle", "theta_endcap", "profile"}}}}});
    CHECK(half.drum.mirror_axis);
    CHECK(half.drum.length_m == Approx(L / 2));
    // Both caps asked for: the whole drum.
    const Scene both = parse_scene({{"analysis", {{"needs", {"theta_endcap", "both_caps"}}}}});
    CHECK_FALSE(both.drum.mirror_axis);
    CHECK(both.drum.length_m == L);
    // A named boundary is kept, and its needs follow from it.
    const Scene named =
        parse_scene({{"drum", {{"axial_boundary", "caps"}}}, {"analysis", {{"needs", {"theta_middle"}}}}});
    CHECK_FALSE(named.drum.periodic_axis);
    CHECK(named.drum.auto_choice.empty());
    const Scene slab = parse_scene({{"drum", {{"axial_boundary", "periodic"}, {"length_m", 0.02}}}});
    CHECK_FALSE(slab.analysis.needs_theta_endcap);
    // Explicit particles or no analysis: nothing to shorten.
    CHECK_FALSE(parse_scene({{"analysis", {{"enabled", false}, {"needs", {"theta_middle"}}}}}).drum.periodic_axis);
}

TEST_CASE("needs a boundary cannot give are refused with the key", "[unit]") {
    CHECK_THAT(error_of({{"drum", {{"axial_boundary", "periodic"}, {"length_m", 0.02}}},
                         {"analysis", {{"needs", {"theta_endcap"}}}}}),
               Catch::Contains("analysis.needs: a periodic drum"));
    CHECK_THAT(error_of({{"drum", {{"axial_boundary", "mirror"}}}, {"analysis", {{"needs", {"both_caps"}}}}}),
               Catch::Contains("analysis.needs: half a drum"));
    CHECK_THAT(error_of({{"analysis", {{"needs", {"zeta"}}}}}),
               Catch::Contains("analysis.needs[0] = \"zeta\": expected one of"));
    CHECK_THAT(error_of({{"analysis", {{"needs", json::array()}}}}), Catch::Contains("analysis.needs"));
}
