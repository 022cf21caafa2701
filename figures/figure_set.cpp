#include "figure_set.hpp"

#include <filesystem>
#include <set>

#include "figures/comma_list.hpp"
#include "scene/json_reader.hpp"

namespace repose {

namespace {

std::vector<std::string> kind_names() {
    std::vector<std::string> names;
    for (const FigureKind* k : figure_kinds()) names.push_back(k->name);
    return names;
}

// How a figure set says which kinds have a key: "an \"images\" figure", or for a key several
// kinds share, "a zeta figure (zeta_r_vs_d_r, ...)" when their names say what they share.
std::string owners_of(const std::string& key) {
    std::vector<std::string> owners;
    for (const FigureKind* k : figure_kinds())
        for (const char* own : k->keys)
            if (key == own) owners.push_back(k->name);
    if (owners.size() == 1) {
        const char first = owners[0][0];
        const bool vowel = std::string("aeiou").find(first) != std::string::npos;
        return std::string(vowel ? "an" : "a") + " \"" + owners[0] + "\" figure";
    }
    std::string prefix = owners.empty() ? "" : owners[0].substr(0, owners[0].find('_'));
    std::string list;
    for (const auto& o : owners) {
        list += (list.empty() ? "" : ", ") + o;
        if (o.rfind(prefix + "_", 0) != 0) prefix.clear();
    }
    return "a " + (prefix.empty() ? std::string("figure of the kinds") : prefix + " figure") + " (" + list + ")";
}

std::vector<std::string> string_list(const JsonReader& r, const std::string& key) {
    std::vector<std::string> out;
    if (!r.has(key)) return out;
    const nlohmann::json& v = r.raw(key);
    if (v.is_string()) return {v.get<std::string>()};
    if (!v.is_array()) r.fail(key, "a name or a list of names");
    for (const auto& e : v) {
        if (!e.is_string()) r.fail(key, "a list of names (strings)");
        out.push_back(e.get<std::string>());
    }
    return out;
}

// A figure-set "set" object: dotted scene key paths to values.
nlohmann::json overrides(const JsonReader& r, const std::string& key) {
    if (!r.has(key)) return nlohmann::json::object();
    const nlohmann::json& v = r.raw(key);
    if (!v.is_object()) r.fail(key, "an object of scene key paths and values, e.g. {\"phases.measure_rev\": 2}");
    return v;
}

SweepSpec parse_sweep(const nlohmann::json& doc, const std::string& path, std::size_t index) {
    if (!doc.is_object())
        throw ConfigError(path + " = " + describe_value(doc) +
                          ": expected a sweep object {\"name\": ..., \"vary\": {...}}");
    JsonReader r(doc, path);
    SweepSpec s;
    s.name = r.string("name", "sweep" + std::to_string(index));
    if (s.name.empty()) r.fail("name", "a non-empty name");
    s.set = overrides(r, "set");
    if (!r.has("vary"))
        r.fail("vary", "an object of scene key paths and lists of values, e.g. {\"drum.omega_rpm\": [10, 20]}");
    const nlohmann::json& vary = r.raw("vary");
    if (!vary.is_object() || vary.empty())
        r.fail("vary",
               "a non-empty object of scene key paths and lists of values, e.g. {\"drum.omega_rpm\": [10, 20]}");
    JsonReader v(vary, r.path_of("vary"));
    for (auto it = vary.begin(); it != vary.end(); ++it) {
        const nlohmann::json& values = it.value();
        if (!values.is_array()) v.fail(it.key(), "a list of values, e.g. [10, 20, 30]");
        if (values.empty()) v.fail(it.key(), "a non-empty list of values (an empty sweep runs nothing)");
        s.vary.emplace_back(it.key(), std::vector<nlohmann::json>(values.begin(), values.end()));
        v.raw(it.key());  // mark as seen
    }
    const std::string combine = r.choice("combine", "product", {"product", "zip"});
    s.zip = combine == "zip";
    if (s.zip)
        for (const auto& [key, values] : s.vary)
            if (values.size() != s.vary.front().second.size())
                r.fail("combine", "lists of equal length for \"zip\" (" + s.vary.front().first + " has " +
                                      std::to_string(s.vary.front().second.size()) + " values, " + key + " has " +
                                      std::to_string(values.size()) + ")");
    r.reject_unknown_keys();
    return s;
}

FigureSpec parse_figure(const nlohmann::json& doc, const std::string& path, const std::string& base_dir) {
    if (!doc.is_object())
        throw ConfigError(path + " = " + describe_value(doc) + ": expected a figure object {\"kind\": ...}");
    JsonReader r(doc, path);
    FigureSpec f;
    if (!r.has("kind")) r.fail("kind", "one of the figure kinds");
    const std::string kind = r.choice("kind", "", kind_names());
    f.kind = find_figure_kind(kind);
    f.id = r.string("id", kind);
    if (f.id.empty() ||
        f.id.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
        r.fail("id", "a file-name-safe id (letters, digits, _ and -)");
    f.title = r.string("title", "");
    f.sweeps = string_list(r, "sweep");
    if (r.has("at")) {
        f.at = r.raw("at");
        if (!f.at.is_object()) r.fail("at", "an object of scene key paths and values that selects points");
    }
    f.paper = r.boolean("paper", f.paper);
    f.theory = r.boolean("theory", f.theory);
    // The kind's own keys; another kind's key here is refused by name.
    if (f.kind->parse) f.kind->parse(r, base_dir, f);
    for (const FigureKind* other : figure_kinds())
        for (const char* key : other->keys) {
            bool own = false;
            for (const char* mine : f.kind->keys) own = own || std::string(mine) == key;
            if (!own && r.has(key)) r.fail(key, "no such key: only " + owners_of(key) + " has it");
        }
    r.reject_unknown_keys();
    return f;
}

PointSelection parse_selection(const JsonReader& parent, const std::string& key, const std::string& path) {
    const nlohmann::json& doc = parent.raw(key);
    const std::string where = path + "." + key;
    if (!doc.is_object())
        throw ConfigError(where + " = " + describe_value(doc) +
                          ": expected a point selection {\"sweep\": NAME, \"at\": {KEY: VALUE}}");
    JsonReader r(doc, where);
    PointSelection s;
    s.sweep = r.string("sweep", "");
    if (s.sweep.empty()) r.fail("sweep", "the name of the sweep that holds the point");
    if (r.has("at")) {
        s.at = r.raw("at");
        if (!s.at.is_object()) r.fail("at", "an object of scene key paths and values that selects one point");
    }
    r.reject_unknown_keys();
    return s;
}

ShortcutSpec parse_shortcut(const nlohmann::json& doc, const std::string& path, const std::string& base_dir) {
    if (!doc.is_object())
        throw ConfigError(path + " = " + describe_value(doc) +
                          ": expected a shortcut object {\"name\": ..., \"quantity\": ..., \"shortcut\": {...}, "
                          "\"reference\": {...}, \"affects\": [...]}");
    JsonReader r(doc, path);
    ShortcutSpec s;
    s.name = r.string("name", "");
    if (s.name.empty()) r.fail("name", "what the shortcut is, e.g. \"softened contacts\"");
    if (!r.has("quantity"))
        r.fail("quantity", "theta_endcap, theta_middle, theta_inf, delta_theta, zeta or zeta_anchored");
    s.quantity =
        r.choice("quantity", "", {"theta_endcap", "theta_middle", "theta_inf", "delta_theta", "zeta", "zeta_anchored"});
    if (!r.has("shortcut")) r.fail("shortcut", "the point that takes the shortcut, {\"sweep\": NAME, \"at\": {...}}");
    s.shortcut = parse_selection(r, "shortcut", path);
    if (r.has("reference") == r.has("reference_result"))
        r.fail(r.has("reference") ? "reference" : "reference_result",
               "exactly one of \"reference\" (the point without the shortcut, {\"sweep\": NAME, \"at\": {...}}) and "
               "\"reference_result\" (a kept run's result.json, relative to the figure set)");
    if (r.has("reference")) s.reference = parse_selection(r, "reference", path);
    if (r.has("reference_result")) {
        const std::string written = r.string("reference_result", "");
        if (written.empty()) r.fail("reference_result", "a result.json path");
        s.reference_result = relative_to(base_dir, written);
    }
    // A shortcut may stand for another quantity of the full model: the slab's middle angle for
    // the whole drum's fitted plateau (the paper's Theta_inf), the anchored zeta for the free fit.
    if (r.has("reference_quantity")) {
        if (s.quantity == "theta_middle")
            s.reference_quantity = r.choice("reference_quantity", "", {"theta_middle", "theta_inf"});
        else if (s.quantity == "zeta_anchored")
            s.reference_quantity = r.choice("reference_quantity", "", {"zeta", "zeta_anchored"});
        else
            r.fail("reference_quantity",
                   "no reference_quantity: only a theta_middle shortcut (\"theta_inf\") and a zeta_anchored one "
                   "(\"zeta\") have one");
        if (s.reference_quantity == s.quantity) s.reference_quantity.clear();
    }
    if (r.has("match")) {
        s.match = string_list(r, "match");
        if (s.match.empty()) r.fail("match", "scene keys that pair each shortcut point with its reference point");
        if (!s.reference_result.empty())
            r.fail("match", "no match with a reference_result: a kept run is one point; pair points of the set");
        if (s.quantity == "zeta_anchored")
            r.fail("match", "no match for zeta_anchored: its anchors are one slab each; name one point");
    }
    if (s.quantity == "zeta_anchored") {
        if (!r.has("anchor")) r.fail("anchor", "for zeta_anchored, the slab whose middle angle anchors both fits");
        if (!s.reference_result.empty() && s.reference_quantity.empty())
            r.fail("reference_result",
                   "a reference point of the set: zeta_anchored refits its profile (or \"reference_quantity\": "
                   "\"zeta\", its free fit)");
        if (!s.reference_quantity.empty() && r.has("reference_anchor"))
            r.fail("reference_anchor", "no reference_anchor: the reference's zeta is its free fit");
        s.anchor = parse_selection(r, "anchor", path);
        if (r.has("reference_anchor")) s.reference_anchor = parse_selection(r, "reference_anchor", path);
    } else {
        for (const char* key : {"anchor", "reference_anchor"})
            if (r.has(key)) r.fail(key, "no anchor: only quantity \"zeta_anchored\" has one");
    }
    s.affects = string_list(r, "affects");
    if (s.affects.empty()) r.fail("affects", "the names of the sweeps whose points take the shortcut");
    r.reject_unknown_keys();
    return s;
}

RepeatSpec parse_repeat(const nlohmann::json& doc, const std::string& path) {
    if (!doc.is_object())
        throw ConfigError(path + " = " + describe_value(doc) +
                          ": expected a repeat object {\"name\": ..., \"quantity\": ..., \"sweep\": [...]}");
    JsonReader r(doc, path);
    RepeatSpec s;
    s.name = r.string("name", "");
    if (s.name.empty()) r.fail("name", "what is repeated, e.g. \"the fast slab at 2.5 mm, 8 seeds\"");
    if (!r.has("quantity")) r.fail("quantity", "theta_endcap, theta_middle, theta_inf, delta_theta or zeta");
    s.quantity = r.choice("quantity", "", {"theta_endcap", "theta_middle", "theta_inf", "delta_theta", "zeta"});
    s.sweeps = string_list(r, "sweep");
    if (s.sweeps.empty()) r.fail("sweep", "the sweep(s) whose points are one scene under several seeds");
    r.reject_unknown_keys();
    return s;
}

}  // namespace

namespace {

// The set's figures, each checked and its sweeps named.
void parse_figures(const JsonReader& r, const std::string& base_dir, const std::set<std::string>& sweep_names,
                   FigureSet& fs) {
    if (!r.has("figures") || !r.raw("figures").is_array() || r.raw("figures").empty())
        r.fail("figures", "a non-empty list of figures, e.g. [{\"kind\": \"theta_omega\", \"sweep\": \"omega\"}]");
    std::set<std::string> ids;
    const auto explicit_id = [](const nlohmann::json& doc) { return doc.is_object() && doc.contains("id"); };
    const auto& figures = r.raw("figures");
    for (std::size_t k = 0; k < figures.size(); ++k) {
        const std::string path = "figures[" + std::to_string(k) + "]";
        fs.figures.push_back(parse_figure(figures[k], path, base_dir));
        FigureSpec& f = fs.figures.back();
        // A figure without an id is named after its kind, numbered when the kind repeats.
        if (!explicit_id(figures[k]) && ids.count(f.id)) f.id += "_" + std::to_string(k);
        if (!ids.insert(f.id).second)
            throw ConfigError(path + ".id = \"" + f.id + "\": expected an id no other figure has");
        std::vector<std::string> named = f.sweeps;
        if (!f.reference.empty()) named.push_back(f.reference);
        if (!f.theta_inf_from.empty()) named.push_back(f.theta_inf_from);
        for (const auto& s : named)
            if (!sweep_names.count(s)) {
                const std::string names = comma_list(sweep_names);
                const char* key = s == f.reference        ? ".reference"
                                  : s == f.theta_inf_from ? ".theta_inf_from"
                                                          : ".sweep";
                throw ConfigError(path + key + " = \"" + s + "\": expected the name of a sweep (" + names + ")");
            }
    }
}

// The set's shortcuts and repeats (optional), their sweeps named.
void parse_shortcuts_and_repeats(const JsonReader& r, const std::string& base_dir,
                                 const std::set<std::string>& sweep_names, FigureSet& fs) {
    if (r.has("shortcuts")) {
        const auto& shortcuts = r.raw("shortcuts");
        if (!shortcuts.is_array()) r.fail("shortcuts", "a list of shortcuts whose bias the set measures");
        for (std::size_t k = 0; k < shortcuts.size(); ++k) {
            const std::string path = "shortcuts[" + std::to_string(k) + "]";
            fs.shortcuts.push_back(parse_shortcut(shortcuts[k], path, base_dir));
            const ShortcutSpec& sc = fs.shortcuts.back();
            std::vector<std::pair<std::string, std::string>> named = {{".shortcut.sweep", sc.shortcut.sweep}};
            if (sc.reference_result.empty()) named.push_back({".reference.sweep", sc.reference.sweep});
            if (!sc.anchor.sweep.empty()) named.push_back({".anchor.sweep", sc.anchor.sweep});
            if (!sc.reference_anchor.sweep.empty())
                named.push_back({".reference_anchor.sweep", sc.reference_anchor.sweep});
            for (const auto& a : sc.affects) named.push_back({".affects", a});
            for (const auto& [key, s] : named)
                if (!sweep_names.count(s)) {
                    const std::string names = comma_list(sweep_names);
                    throw ConfigError(path + key + " = \"" + s + "\": expected the name of a sweep (" + names + ")");
                }
        }
    }
    if (r.has("repeats")) {
        const auto& repeats = r.raw("repeats");
        if (!repeats.is_array()) r.fail("repeats", "a list of scenes run under several seeds");
        for (std::size_t k = 0; k < repeats.size(); ++k) {
            const std::string path = "repeats[" + std::to_string(k) + "]";
            fs.repeats.push_back(parse_repeat(repeats[k], path));
            for (const auto& sweep : fs.repeats.back().sweeps)
                if (!sweep_names.count(sweep))
                    throw ConfigError(path + ".sweep = \"" + sweep + "\": expected the name of a sweep (" +
                                      comma_list(sweep_names) + ")");
        }
    }
}

}  // namespace

FigureSet parse_figure_set(const nlohmann::json& document, const std::string& source, const std::string& base_dir) {
    if (!document.is_object())
        throw ConfigError("the figure set = " + describe_value(document) + ": expected a JSON object");
    JsonReader r(document, "");
    FigureSet fs;
    fs.source = source;
    r.string("$schema", "");  // an editor's pointer to configs/schema/figure_set.schema.json
    fs.name = r.string("name", "figures");
    if (r.has("base_scene") == r.has("scene"))
        r.fail(r.has("scene") ? "scene" : "base_scene",
               "exactly one of \"base_scene\" (a scene file, relative to the figure set) and \"scene\" (an inline "
               "scene object)");
    if (r.has("scene")) {
        fs.base = r.raw("scene");
        if (!fs.base.is_object()) r.fail("scene", "a scene object");
    } else {
        std::string path = r.string("base_scene", "");
        if (path.empty()) r.fail("base_scene", "a scene file path");
        try {
            fs.base = read_json_file(relative_to(base_dir, path));
        } catch (const ConfigError& e) {
            throw ConfigError("base_scene = \"" + path + "\": " + e.what());
        }
    }
    fs.set = overrides(r, "set");
    if (!r.has("sweeps") || !r.raw("sweeps").is_array() || r.raw("sweeps").empty())
        r.fail("sweeps",
               "a non-empty list of sweeps, e.g. [{\"name\": \"omega\", \"vary\": {\"drum.omega_rpm\": [10, 20]}}]");
    std::set<std::string> sweep_names;
    const auto& sweeps = r.raw("sweeps");
    for (std::size_t k = 0; k < sweeps.size(); ++k) {
        fs.sweeps.push_back(parse_sweep(sweeps[k], "sweeps[" + std::to_string(k) + "]", k));
        if (!sweep_names.insert(fs.sweeps.back().name).second)
            throw ConfigError("sweeps[" + std::to_string(k) + "].name = \"" + fs.sweeps.back().name +
                              "\": expected a name no other sweep has");
    }
    parse_figures(r, base_dir, sweep_names, fs);
    parse_shortcuts_and_repeats(r, base_dir, sweep_names, fs);
    auto size = [&](const char* key, int fallback) {
        return int(r.in_range(key, fallback, 64, 8192, "a size in pixels in [64, 8192]"));
    };
    fs.chart_width_px = size("chart_width_px", fs.chart_width_px);
    fs.chart_height_px = size("chart_height_px", fs.chart_height_px);
    fs.image_width_px = size("image_width_px", fs.image_width_px) / 2 * 2;
    fs.image_height_px = size("image_height_px", fs.image_height_px) / 2 * 2;
    r.reject_unknown_keys();
    return fs;
}

std::string relative_to(const std::string& base_dir, const std::string& written) {
    std::filesystem::path p(written);
    if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
    return p.lexically_normal().string();
}

FigureSet load_figure_set(const std::string& path) {
    nlohmann::json doc = read_json_file(path);
    try {
        return parse_figure_set(doc, path, std::filesystem::path(path).parent_path().string());
    } catch (const ConfigError& e) {
        throw ConfigError(path + ": " + e.what());
    }
}

}  // namespace repose
