// configs/schema/scene.schema.json is what editors check scenes with; the parser is what runs
// them. They must agree on every key: its name, its type, its range and its default. Each
// leaf of the schema is tried on the parser at its default, at its bounds and past them, with
// a value of the wrong type, and (for a choice) with every allowed value and one more; every
// key the parser echoes must be in the schema, and every object refuses a key it lacks.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "scene/json_reader.hpp"
#include "scene/scene_json.hpp"

using namespace repose;
using nlohmann::json;

namespace {

struct Leaf {
    std::string path;  // "drum.radius_m", "output.renders[0].fps"
    json schema;
};

void collect(const json& node, const std::string& path, std::vector<Leaf>& out) {
    const std::string type = node.value("type", "");
    if (type == "object" && node.contains("properties")) {
        for (auto it = node["properties"].begin(); it != node["properties"].end(); ++it) {
            if (it.key() == "$schema") continue;
            collect(*it, path.empty() ? it.key() : path + "." + it.key(), out);
        }
        return;
    }
    if (type == "array" && node.contains("items") && node["items"].value("type", "") == "object") {
        collect(node["items"], path + "[0]", out);
        return;
    }
    out.push_back({path, node});
}

// The document a leaf is tried in: what the parser needs around it (a spread of the right
// type, one render, one window, one particle).
json context_for(const std::string& path) {
    json doc = json::object();
    if (path.rfind("grains.spread.half_width_m", 0) == 0)
        doc["grains"]["spread"] = {{"type", "uniform"}, {"half_width_m", 0.0005}};
    if (path.rfind("grains.spread.std_m", 0) == 0 || path.rfind("grains.spread.truncate_sigma", 0) == 0)
        doc["grains"]["spread"] = {{"type", "normal"}, {"std_m", 0.0002}};
    if (path.rfind("output.renders[0]", 0) == 0) doc["output"]["renders"] = json::array({json::object()});
    if (path.rfind("analysis.windows[0]", 0) == 0) doc["analysis"]["windows"] = json::array({{{"name", "w"}}});
    for (const char* hertz : {"contact.youngs_modulus_pa", "contact.poisson_ratio", "contact.rolling_resistance"})
        if (path.rfind(hertz, 0) == 0) doc["contact"]["law"] = "hertz_mindlin";
    // A rolling friction's bounds are tried on a model that has one (the other friction set).
    if (path == "contact.rolling_resistance.friction_pp")
        doc["contact"]["rolling_resistance"] = {{"model", "epsd"}, {"friction_pw", 0.1}};
    if (path == "contact.rolling_resistance.friction_pw" || path == "contact.rolling_resistance.damping_ratio")
        doc["contact"]["rolling_resistance"] = {{"model", "epsd"}, {"friction_pp", 0.1}};
    // An accuracy-driven run's keys, tried where they apply, with floors that any ceiling clears.
    for (const char* accuracy : {"phases.transient_max_rev", "phases.measure_max_rev", "analysis.target_error"})
        if (path.rfind(accuracy, 0) == 0)
            doc["phases"] = {{"length", "accuracy"}, {"transient_rev", 0.0}, {"measure_rev", 0.0}};
    if (path.rfind("particles[0]", 0) == 0)
        doc["particles"] = json::array({{{"position_m", {0.0, -0.02, 0.1}}, {"diameter_m", 0.0025}}});
    return doc;
}

// What a choice needs beside it: a uniform spread its half width, a normal one its standard
// deviation, a render of no images a video.
void add_companions(json& doc, const std::string& path, const json& value) {
    if (path == "grains.spread.type" && value == "uniform")
        doc["grains"]["spread"] = {{"type", "uniform"}, {"half_width_m", 0.0005}};
    if (path == "grains.spread.type" && value == "normal")
        doc["grains"]["spread"] = {{"type", "normal"}, {"std_m", 0.0002}};
    if (path == "output.renders[0].images" && value == "none") doc["output"]["renders"][0]["video"] = true;
    if (path == "contact.rolling_resistance.model" && value != "none")
        doc["contact"]["rolling_resistance"]["friction_pw"] = 0.1;
}

// "output.renders[0].fps" as the JSON pointer "/output/renders/0/fps" (nlohmann creates what
// is missing on a write through one).
json::json_pointer pointer(const std::string& path) {
    std::string p = "/" + path;
    for (std::size_t at; (at = p.find("[0]")) != std::string::npos;) p.replace(at, 3, "/0");
    std::replace(p.begin(), p.end(), '.', '/');
    return json::json_pointer(p);
}

void put(json& doc, const std::string& path, const json& value) { doc[pointer(path)] = value; }

const json* get(const json& doc, const std::string& path) {
    const auto at = pointer(path);
    return doc.contains(at) ? &doc.at(at) : nullptr;
}

// "" when the parser takes the document, else its message.
std::string refusal(const json& doc) {
    try {
        parse_scene(doc);
        return "";
    } catch (const ConfigError& e) {
        return e.what();
    }
}

// The echo's leaves (arrays are leaves, apart from lists of objects).
void echo_leaves(const json& node, const std::string& path, std::vector<std::string>& out) {
    if (node.is_object()) {
        for (auto it = node.begin(); it != node.end(); ++it)
            echo_leaves(*it, path.empty() ? it.key() : path + "." + it.key(), out);
        return;
    }
    if (node.is_array() && !node.empty() && node[0].is_object()) {
        echo_leaves(node[0], path + "[0]", out);
        return;
    }
    out.push_back(path);
}

}  // namespace

TEST_CASE("the scene schema and the parser agree on every key, type, range and default", "[unit][schema]") {
    const json schema = read_json_file(std::string(REPOSE_SOURCE_DIR) + "/configs/schema/scene.schema.json");
    std::vector<Leaf> leaves;
    collect(schema, "", leaves);
    REQUIRE(leaves.size() > 50);
    std::map<std::string, json> by_path;
    for (const auto& l : leaves) by_path[l.path] = l.schema;

    // Every key the parser echoes (with a render, a window and a spread present) is in the schema.
    json full = json::object();
    full["grains"]["spread"] = {{"type", "normal"}, {"std_m", 0.0002}};
    full["output"]["renders"] = json::array({json::object()});
    full["analysis"]["windows"] = json::array({{{"name", "w"}}});
    std::vector<std::string> echoed;
    echo_leaves(scene_to_json(parse_scene(full)), "", echoed);
    json hertz = full;  // and the second law's keys
    hertz["contact"] = {{"law", "hertz_mindlin"}, {"rolling_resistance", {{"model", "epsd"}, {"friction_pp", 0.1}}}};
    echo_leaves(scene_to_json(parse_scene(hertz)), "", echoed);
    for (const auto& path : echoed) {
        INFO("echoed by the parser: " << path);
        CHECK(by_path.count(path) == 1);
    }

    std::size_t tried = 0;
    for (const auto& [path, s] : by_path) {
        INFO("schema key " << path);
        const std::string type = s.contains("oneOf") ? "oneOf" : s.value("type", "");
        auto with = [&, p = path](const json& value) {
            json doc = context_for(p);
            put(doc, p, value);
            return doc;
        };
        // The default is taken, and is what the parser uses when the key is left out.
        if (s.contains("default")) {
            CHECK(refusal(with(s["default"])) == "");
            const json echo = scene_to_json(parse_scene(context_for(path)));
            const json* got = get(echo, path);
            // "auto" is resolved by the parser (to the drum model it picks) and echoed resolved.
            if (got && s["default"] != "auto") {
                if (s["default"].is_number())
                    CHECK(got->get<double>() == Approx(s["default"].get<double>()));
                else
                    CHECK(*got == s["default"]);
            }
            ++tried;
        }
        // The schema's key name is the parser's (anything else is an unknown key).
        CHECK_THAT(refusal(with(nullptr)), !Catch::Contains("unknown key"));
        if (type == "number" || type == "integer") {
            CHECK_THAT(refusal(with("text")), Catch::Contains(path.substr(path.rfind('.') + 1)));
            auto beyond = [](double bound, double direction) {
                return bound + direction * std::max(1e-9, std::abs(bound) * 1e-6);
            };
            if (s.contains("minimum")) {
                const double m = s["minimum"].get<double>();
                if (type == "integer")
                    CHECK(refusal(with(std::int64_t(m) - 1)) != "");
                else
                    CHECK_THAT(refusal(with(beyond(m, -1))), Catch::Contains(path.substr(path.rfind('.') + 1)));
                CHECK(refusal(with(type == "integer" ? json(std::int64_t(m)) : json(m))) == "");
                ++tried;
            }
            if (s.contains("exclusiveMinimum")) {
                const double m = s["exclusiveMinimum"].get<double>();
                CHECK_THAT(refusal(with(m)), Catch::Contains(path.substr(path.rfind('.') + 1)));
                ++tried;
            }
            if (s.contains("maximum")) {
                const double m = s["maximum"].get<double>();
                if (type == "integer")
                    CHECK(refusal(with(std::int64_t(m) + 1)) != "");
                else
                    CHECK_THAT(refusal(with(beyond(m, +1))), Catch::Contains(path.substr(path.rfind('.') + 1)));
                CHECK(refusal(with(type == "integer" ? json(std::int64_t(m)) : json(m))) == "");
                ++tried;
            }
        }
        if (type == "string") {
            CHECK(refusal(with(3)) != "");
            if (s.contains("enum")) {
                for (const auto& v : s["enum"]) {
                    json doc = with(v);
                    add_companions(doc, path, v);
                    CHECK(refusal(doc) == "");
                }
                CHECK(refusal(with("no-such-choice")) != "");
                ++tried;
            }
        }
        if (type == "boolean") {
            CHECK(refusal(with(true)) == "");
            CHECK(refusal(with(false)) == "");
            CHECK(refusal(with(3)) != "");
        }
    }
    // Every object of the schema refuses a key it does not list, as the parser does.
    std::vector<std::string> objects = {""};
    for (const auto& [path, s] : by_path) {
        const auto dot = path.rfind('.');
        if (dot != std::string::npos) objects.push_back(path.substr(0, dot));
    }
    for (const auto& prefix : objects) {
        INFO("object " << (prefix.empty() ? "(top)" : prefix));
        json doc = context_for(prefix + ".");
        put(doc, prefix.empty() ? "no_such_key" : prefix + ".no_such_key", 1);
        CHECK_THAT(refusal(doc), Catch::Contains("no_such_key"));
    }
    CHECK(tried > 60);
    // The schema names itself in a scene, and the parser lets it.
    CHECK(refusal({{"$schema", "../schema/scene.schema.json"}}) == "");
}

// ---- figure sets -------------------------------------------------------------------------

#include "figures/figure_set.hpp"

namespace {

json minimal_set() {
    return {{"scene", json::object()},
            {"sweeps", json::array({{{"name", "omega"}, {"vary", {{"drum.omega_rpm", {10, 20}}}}}})},
            {"figures", json::array({{{"kind", "theta_omega"}, {"sweep", "omega"}}})}};
}

std::string set_refusal(const json& doc) {
    try {
        parse_figure_set(doc, "set.json", ".");
        return "";
    } catch (const ConfigError& e) {
        return e.what();
    }
}

}  // namespace

TEST_CASE("the figure-set schema and the parser agree on keys, kinds, choices and sizes", "[unit][schema]") {
    const json schema = read_json_file(std::string(REPOSE_SOURCE_DIR) + "/configs/schema/figure_set.schema.json");
    REQUIRE(set_refusal(minimal_set()) == "");
    const json& top = schema["properties"];
    const json& sweep = top["sweeps"]["items"]["properties"];
    const json& figure = top["figures"]["items"]["properties"];
    // Every key the schema lists is one the parser knows, at each level; an unlisted one is refused.
    for (auto it = top.begin(); it != top.end(); ++it) {
        json doc = minimal_set();
        doc[it.key()] = it.key() == "base_scene" ? json("x.json") : json::object();
        INFO("top-level " << it.key());
        CHECK_THAT(set_refusal(doc), !Catch::Contains("unknown key"));
    }
    for (auto it = sweep.begin(); it != sweep.end(); ++it) {
        json doc = minimal_set();
        doc["sweeps"][0][it.key()] = nullptr;
        INFO("sweep key " << it.key());
        CHECK_THAT(set_refusal(doc), !Catch::Contains("unknown key"));
    }
    for (auto it = figure.begin(); it != figure.end(); ++it) {
        json doc = minimal_set();
        doc["figures"][0][it.key()] = nullptr;
        INFO("figure key " << it.key());
        CHECK_THAT(set_refusal(doc), !Catch::Contains("unknown key"));
    }
    for (const char* level : {"top", "sweep", "figure"}) {
        json doc = minimal_set();
        json& target = std::string(level) == "top"     ? doc
                       : std::string(level) == "sweep" ? doc["sweeps"][0]
                                                       : doc["figures"][0];
        target["no_such_key"] = 1;
        INFO(level);
        CHECK_THAT(set_refusal(doc), Catch::Contains("no_such_key"));
    }
    // The figure kinds: each the schema lists parses, and the parser's own list (its message for
    // a kind it lacks) is exactly the schema's.
    std::set<std::string> listed;
    for (const auto& k : figure["kind"]["enum"]) {
        json doc = minimal_set();
        doc["figures"][0]["kind"] = k;
        if (k == "tradeoff") doc["figures"][0]["reference"] = "omega";
        INFO("kind " << k);
        CHECK(set_refusal(doc) == "");
        listed.insert(k.get<std::string>());
    }
    json bogus = minimal_set();
    bogus["figures"][0]["kind"] = "no_such_kind";
    const std::string message = set_refusal(bogus);
    std::set<std::string> parser_kinds;
    for (std::size_t at = message.find("expected one of"); at != std::string::npos;) {
        const auto open = message.find('"', at + 1);
        if (open == std::string::npos) break;
        const auto close = message.find('"', open + 1);
        if (close == std::string::npos) break;
        parser_kinds.insert(message.substr(open + 1, close - open - 1));
        at = close;
    }
    CHECK(parser_kinds == listed);
    // Choices and sizes.
    for (const auto& c : sweep["combine"]["enum"]) {
        json doc = minimal_set();
        doc["sweeps"][0]["combine"] = c;
        CHECK(set_refusal(doc) == "");
    }
    for (const auto& q : figure["quantity"]["enum"]) {
        json doc = minimal_set();
        doc["figures"][0] = {{"kind", "tradeoff"}, {"sweep", "omega"}, {"reference", "omega"}, {"quantity", q}};
        CHECK(set_refusal(doc) == "");
    }
    // Shortcuts: every key the schema lists is one the parser knows, and each quantity parses.
    const json& shortcut = top["shortcuts"]["items"]["properties"];
    const json good_shortcut = {{"name", "slab"},
                                {"quantity", "theta_endcap"},
                                {"shortcut", {{"sweep", "omega"}}},
                                {"reference", {{"sweep", "omega"}}},
                                {"affects", "omega"}};
    {
        json doc = minimal_set();
        doc["shortcuts"] = json::array({good_shortcut});
        CHECK(set_refusal(doc) == "");
    }
    for (auto it = shortcut.begin(); it != shortcut.end(); ++it) {
        json doc = minimal_set();
        doc["shortcuts"] = json::array({good_shortcut});
        doc["shortcuts"][0][it.key()] = nullptr;
        INFO("shortcut key " << it.key());
        CHECK_THAT(set_refusal(doc), !Catch::Contains("unknown key"));
    }
    for (const auto& q : shortcut["quantity"]["enum"]) {
        json doc = minimal_set();
        doc["shortcuts"] = json::array({good_shortcut});
        doc["shortcuts"][0]["quantity"] = q;
        if (q == "zeta_anchored") doc["shortcuts"][0]["anchor"] = {{"sweep", "omega"}};
        INFO("shortcut quantity " << q);
        CHECK(set_refusal(doc) == "");
    }
    {
        json doc = minimal_set();
        doc["shortcuts"] = json::array({good_shortcut});
        doc["shortcuts"][0]["no_such_key"] = 1;
        CHECK_THAT(set_refusal(doc), Catch::Contains("no_such_key"));
    }
    // Repeats: every key the schema lists is one the parser knows, and each quantity parses.
    const json& repeat = top["repeats"]["items"]["properties"];
    const json good_repeat = {{"name", "seeds"}, {"quantity", "theta_endcap"}, {"sweep", "omega"}};
    for (auto it = repeat.begin(); it != repeat.end(); ++it) {
        json doc = minimal_set();
        doc["repeats"] = json::array({good_repeat});
        doc["repeats"][0][it.key()] = nullptr;
        INFO("repeat key " << it.key());
        CHECK_THAT(set_refusal(doc), !Catch::Contains("unknown key"));
    }
    for (const auto& q : repeat["quantity"]["enum"]) {
        json doc = minimal_set();
        doc["repeats"] = json::array({good_repeat});
        doc["repeats"][0]["quantity"] = q;
        INFO("repeat quantity " << q);
        CHECK_THAT(set_refusal(doc), !Catch::Contains("quantity"));
    }
    {
        json doc = minimal_set();
        doc["repeats"] = json::array({good_repeat});
        doc["repeats"][0]["no_such_key"] = 1;
        CHECK_THAT(set_refusal(doc), Catch::Contains("no_such_key"));
    }
    for (const char* key : {"chart_width_px", "chart_height_px", "image_width_px", "image_height_px"}) {
        INFO(key);
        for (const auto& [value, ok] : {std::pair<int, bool>{top[key]["minimum"].get<int>(), true},
                                        {top[key]["maximum"].get<int>(), true},
                                        {top[key]["minimum"].get<int>() - 1, false},
                                        {top[key]["maximum"].get<int>() + 1, false}}) {
            json doc = minimal_set();
            doc[key] = value;
            CHECK((set_refusal(doc) == "") == ok);
        }
    }
    // Every shipped figure set names the schema and parses.
    for (const auto& entry : std::filesystem::directory_iterator(std::string(REPOSE_SOURCE_DIR) + "/configs/figures")) {
        if (entry.path().extension() != ".json") continue;
        INFO(entry.path().string());
        const json doc = read_json_file(entry.path().string());
        CHECK(doc.value("$schema", "") == "../schema/figure_set.schema.json");
        CHECK(set_refusal(doc).find("unknown key") == std::string::npos);
    }
}
