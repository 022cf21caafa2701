#include "calibration_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "scene/json_reader.hpp"
#include "scene/scene_json.hpp"
#include "figures/figure_set.hpp"

namespace repose {

namespace {

std::string trim(const std::string& s) {
    const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
    return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// One line of a CSV table (RFC 4180): cells split at commas outside quotes, a quoted cell
// unquoted ("" inside it is one quote), surrounding blanks trimmed.
std::vector<std::string> split_csv_line(const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false, was_quoted = false;
    for (std::size_t k = 0; k < line.size(); ++k) {
        const char c = line[k];
        if (quoted) {
            if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
                cell += '"';
                ++k;
            } else if (c == '"') {
                quoted = false;
            } else {
                cell += c;
            }
        } else if (c == '"' && trim(cell).empty()) {
            quoted = was_quoted = true;
            cell.clear();
        } else if (c == ',') {
            cells.push_back(was_quoted ? cell : trim(cell));
            cell.clear();
            was_quoted = false;
        } else if (!(was_quoted && (c == ' ' || c == '\t' || c == '\r'))) {
            cell += c;
        }
    }
    cells.push_back(was_quoted ? cell : trim(cell));
    return cells;
}

// A calibration's targets are runs: each distinct condition is one run per evaluation.
constexpr std::size_t kMaxTargets = 1000;
constexpr std::size_t kMaxCsvRows = 100000;

// A cell as JSON: a number where it reads as one, else the text.
nlohmann::json cell_value(const std::string& text) {
    if (text.empty()) return nullptr;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end && *end == '\0' && std::isfinite(v)) return v;
    return text;
}

// The conditions as text that is the same for equal conditions (20 and 20.0 alike).
std::string condition_key(const nlohmann::json& at) {
    nlohmann::json normal = at;
    for (auto it = normal.begin(); it != normal.end(); ++it)
        if (it->is_number()) *it = it->get<double>();
    return normal.dump();
}

std::string condition_label(const nlohmann::json& at) {
    if (at.empty()) return "the base scene";
    std::string s;
    for (auto it = at.begin(); it != at.end(); ++it)
        s += (s.empty() ? "" : ", ") + it.key() + " = " +
             (it.value().is_string() ? it.value().get<std::string>() : it.value().dump());
    return s;
}

const TargetQuantity& quantity_of(const JsonReader& r) {
    if (!r.has("quantity")) r.fail("quantity", "a measured quantity (" + target_quantity_names() + ")");
    const std::string name = r.string("quantity", "");
    const TargetQuantity* q = find_target_quantity(name);
    if (!q) r.fail("quantity", "a quantity that result.json measures: " + target_quantity_names());
    return *q;
}

nlohmann::json conditions(const JsonReader& r) {
    if (!r.has("at")) return nlohmann::json::object();
    const nlohmann::json& at = r.raw("at");
    if (!at.is_object()) r.fail("at", "an object of scene key paths and values, e.g. {\"drum.omega_rpm\": 20}");
    return at;
}

void inline_target(const nlohmann::json& doc, const std::string& path, std::vector<CalibrationTarget>& out) {
    JsonReader r(doc, path);
    CalibrationTarget t;
    t.quantity = &quantity_of(r);
    t.at = conditions(r);
    if (!r.has("value")) r.fail("value", "the measured value (a number)");
    if (!r.has("error")) r.fail("error", "the value's error, one standard deviation (a positive number)");
    t.measured.value = r.number("value", NAN);
    t.measured.error = r.positive("error", NAN);
    if (!std::isfinite(t.measured.value)) r.fail("value", "a finite number");
    t.origin = path;
    r.reject_unknown_keys();
    out.push_back(std::move(t));
}

// A CSV column is its name, or {"column": name, "scale": factor} for a table in other units
// (the paper's fig_angle.csv gives d in mm: {"column": "x", "scale": 0.001} makes metres).
struct ColumnSpec {
    std::string name;
    double scale = 1;
};

// The target's "columns": each role ("value", "error", a scene key path) and its column.
std::map<std::string, ColumnSpec> column_specs_of(const JsonReader& r, const nlohmann::json& columns) {
    std::map<std::string, ColumnSpec> column_specs;
    for (auto it = columns.begin(); it != columns.end(); ++it) {
        JsonReader cr(columns, r.path_of("columns"));
        const char* column_expected = "a CSV column name (a string) or {\"column\": name, \"scale\": factor}";
        if (it.value().is_string()) {
            column_specs[it.key()] = {it.value().get<std::string>(), 1};
        } else if (it.value().is_object()) {
            JsonReader sr(it.value(), cr.path_of(it.key()));
            ColumnSpec c;
            c.name = sr.string("column", "");
            if (c.name.empty()) sr.fail("column", "a CSV column name (a string)");
            c.scale = sr.number("scale", 1);
            if (!std::isfinite(c.scale) || c.scale == 0) sr.fail("scale", "a finite non-zero factor");
            sr.reject_unknown_keys();
            column_specs[it.key()] = c;
        } else {
            cr.fail(it.key(), column_expected);
        }
    }
    return column_specs;
}

// The target's "rows" (values a row must have) and "range" ([min, max] it must lie in).
void row_filters(const JsonReader& r, nlohmann::json& rows, nlohmann::json& range) {
    if (r.has("rows")) {
        rows = r.raw("rows");
        if (!rows.is_object())
            r.fail("rows",
                   "an object of CSV columns and the values a row must have, e.g. {\"series\": \"experiment_MRI\"}");
    }
    if (r.has("range")) {
        range = r.raw("range");
        bool good = range.is_object();
        for (auto it = range.begin(); good && it != range.end(); ++it)
            good = it.value().is_array() && it.value().size() == 2 && it.value()[0].is_number() &&
                   it.value()[1].is_number();
        if (!good)
            r.fail("range", "an object of CSV columns and [min, max] ranges a row must lie in, e.g. {\"x\": [8, 40]}");
    }
}

// One kept row as a target: its value, error and conditions from the mapped columns.
CalibrationTarget row_target(const std::map<std::string, ColumnSpec>& column_specs,
                             const std::function<std::string(const std::string&)>& cell, const TargetQuantity& quantity,
                             const nlohmann::json& fixed, const std::string& where, const std::string& path,
                             double fallback_error) {
    CalibrationTarget t;
    t.quantity = &quantity;
    t.at = fixed;
    t.origin = where;
    for (const auto& [role, c] : column_specs) {
        const std::string text = cell(c.name);
        nlohmann::json v = cell_value(text);
        if (c.scale != 1 && v.is_number()) v = v.get<double>() * c.scale;
        if (role == "value") {
            if (!v.is_number())
                throw ConfigError(where + ": column \"" + c.name + "\" = \"" + text +
                                  "\": expected a number (the value)");
            t.measured.value = v.get<double>();
        } else if (role == "error") {
            if (v.is_number() && v.get<double>() > 0)
                t.measured.error = std::abs(v.get<double>());
            else if (!v.is_null() && !(v.is_number() && v.get<double>() == 0))
                throw ConfigError(where + ": column \"" + c.name + "\" = \"" + text +
                                  "\": expected a positive number or nothing (the error)");
        } else {
            if (v.is_null())
                throw ConfigError(where + ": column \"" + c.name + "\" is empty: expected a value of " + role);
            if (c.scale != 1 && !v.is_number())
                throw ConfigError(where + ": column \"" + c.name + "\" = \"" + text +
                                  "\": expected a number (it has a scale)");
            t.at[role] = v;
        }
    }
    if (!std::isfinite(t.measured.error)) t.measured.error = fallback_error;
    if (!std::isfinite(t.measured.error))
        throw ConfigError(where + ": the row has no error and " + path +
                          ".error is not given: expected an \"error\" for rows without one (one standard deviation)");
    return t;
}

void csv_targets(const nlohmann::json& doc, const std::string& path, const std::string& base_dir,
                 std::vector<CalibrationTarget>& out) {
    JsonReader r(doc, path);
    const std::string written = r.string("csv", "");
    if (written.empty()) r.fail("csv", "a CSV file path (relative to the calibration file)");
    const std::string file = relative_to(base_dir, written);
    const TargetQuantity& quantity = quantity_of(r);
    const nlohmann::json fixed = conditions(r);
    const char* columns_expected =
        "an object that maps \"value\" (and optionally \"error\") and scene key paths to CSV columns, e.g. "
        "{\"drum.omega_rpm\": \"x\", \"value\": \"y\", \"error\": \"y_err_low\"}";
    if (!r.has("columns") || !r.raw("columns").is_object()) r.fail("columns", columns_expected);
    const nlohmann::json& columns = r.raw("columns");
    const std::map<std::string, ColumnSpec> column_specs = column_specs_of(r, columns);
    if (!columns.contains("value")) r.fail("columns", std::string(columns_expected) + " (\"value\" is missing)");
    const double fallback_error = r.has("error") ? r.positive("error", NAN) : NAN;
    nlohmann::json rows = nlohmann::json::object(), range = nlohmann::json::object();
    row_filters(r, rows, range);
    r.reject_unknown_keys();

    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        throw ConfigError(r.path_of("csv") + " = \"" + written + "\": " + file + " is not a readable file");
    if (std::filesystem::file_size(file, ec) > (std::uintmax_t(64) << 20))
        throw ConfigError(r.path_of("csv") + " = \"" + written + "\": " + file +
                          " is larger than 64 MiB: expected a table of targets");
    std::ifstream in(file);
    if (!in) throw ConfigError(r.path_of("csv") + " = \"" + written + "\": cannot read " + file);
    std::string line;
    std::vector<std::string> header;
    std::size_t line_no = 0, kept = 0;
    std::map<std::string, std::size_t> index;
    auto column = [&](const std::string& name, const std::string& role) {
        auto it = index.find(name);
        if (it == index.end()) {
            std::string names;
            for (const auto& h : header) names += (names.empty() ? "" : ", ") + h;
            throw ConfigError(path + ".columns." + role + " = \"" + name + "\": expected a column of " + file + " (" +
                              names + ")");
        }
        return it->second;
    };
    while (std::getline(in, line)) {
        ++line_no;
        if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte-order mark
        if (trim(line).empty() || trim(line)[0] == '#') continue;
        if (line_no > kMaxCsvRows)
            throw ConfigError(r.path_of("csv") + " = \"" + written + "\": " + file + " has more than " +
                              std::to_string(kMaxCsvRows) + " lines: expected a table of measured targets");
        const auto cells = split_csv_line(line);
        if (header.empty()) {
            header = cells;
            for (std::size_t k = 0; k < header.size(); ++k) {
                if (header[k].empty())
                    throw ConfigError(r.path_of("csv") + " = \"" + written + "\": " + file + " line " +
                                      std::to_string(line_no) + ": column " + std::to_string(k + 1) +
                                      " of the header has no name: expected a name for every column");
                if (!index.emplace(header[k], k).second)
                    throw ConfigError(r.path_of("csv") + " = \"" + written + "\": " + file + " line " +
                                      std::to_string(line_no) + ": column \"" + header[k] +
                                      "\" appears twice (columns " + std::to_string(index[header[k]] + 1) + " and " +
                                      std::to_string(k + 1) + "): expected each column name once");
            }
            for (const auto& [role, c] : column_specs) column(c.name, role);
            for (auto it = rows.begin(); it != rows.end(); ++it) column(it.key(), "(rows)");
            for (auto it = range.begin(); it != range.end(); ++it) column(it.key(), "(range)");
            continue;
        }
        const std::string where = path + " (" + file + " line " + std::to_string(line_no) + ")";
        auto cell = [&](const std::string& name) {
            const std::size_t k = index.at(name);
            return k < cells.size() ? cells[k] : std::string();
        };
        bool keep = true;
        for (auto it = rows.begin(); keep && it != rows.end(); ++it) {
            const nlohmann::json v = cell_value(cell(it.key()));
            keep = json_values_match(v, it.value()) ||
                   (it.value().is_string() && cell(it.key()) == it.value().get<std::string>());
        }
        for (auto it = range.begin(); keep && it != range.end(); ++it) {
            const nlohmann::json v = cell_value(cell(it.key()));
            keep = v.is_number() && v.get<double>() >= it.value()[0].get<double>() &&
                   v.get<double>() <= it.value()[1].get<double>();
        }
        if (!keep) continue;
        CalibrationTarget t = row_target(column_specs, cell, quantity, fixed, where, path, fallback_error);
        if (++kept + out.size() > kMaxTargets)
            throw ConfigError(path + ": " + file + " gives more than " + std::to_string(kMaxTargets) +
                              " targets (those of its rows that pass \"rows\" and \"range\"), and a calibration " +
                              "runs every target's conditions at each evaluation: expected at most " +
                              std::to_string(kMaxTargets) + " targets in all; choose rows with \"rows\" or \"range\"");
        out.push_back(std::move(t));
    }
    if (kept == 0)
        throw ConfigError(path + ": no row of " + file +
                          " passes \"rows\" and \"range\": expected at least one target");
}

FreeParameter parse_parameter(const nlohmann::json& doc, const std::string& path) {
    if (!doc.is_object())
        throw ConfigError(path + " = " + describe_value(doc) +
                          ": expected {\"key\": ..., \"min\": ..., \"max\": ..., \"start\": ...}");
    JsonReader r(doc, path);
    FreeParameter p;
    p.key = r.string("key", "");
    if (p.key.empty()) r.fail("key", "a scene key path, e.g. \"contact.friction_pp\"");
    for (const char* k : {"min", "max", "start"})
        if (!r.has(k)) r.fail(k, "a number");
    p.min = r.number("min", NAN);
    p.max = r.number("max", NAN);
    p.start = r.number("start", NAN);
    if (!std::isfinite(p.min) || !std::isfinite(p.max) || !(p.min < p.max))
        r.fail("max", "a finite number above min = " + describe_value(doc["min"]));
    if (!(p.start >= p.min && p.start <= p.max)) r.fail("start", "a number within [min, max]");
    p.log10_scale = r.choice("scale", "linear", {"linear", "log"}) == "log";
    if (p.log10_scale) {
        if (!(p.min > 0)) r.fail("min", "a positive number (\"scale\": \"log\" searches log10 of the value)");
        p.min = std::log10(p.min), p.max = std::log10(p.max), p.start = std::log10(p.start);
    }
    p.step = r.has("step") ? r.positive("step", 0) : 0;
    if (p.step > (p.max - p.min) / 3)
        r.fail("step", p.log10_scale ? "at most a third of log10(max / min) decades (with \"scale\": \"log\" the step "
                                       "is in decades; the screen puts two points beside the start)"
                                     : "at most a third of max - min (the screen puts two points beside the start)");
    r.reject_unknown_keys();
    return p;
}

// Parses a scene, naming where it came from in the error.
Scene checked_scene(const nlohmann::json& doc, const std::string& where) {
    try {
        return parse_scene(doc);
    } catch (const ConfigError& e) {
        throw ConfigError(where + ": " + e.what());
    }
}

std::string number_text(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

}  // namespace

nlohmann::json evaluation_scene(const CalibrationSpec& spec, const ConditionGroup& group,
                                const std::vector<double>& theta) {
    nlohmann::json doc = spec.base;
    for (auto it = group.at.begin(); it != group.at.end(); ++it) set_path(doc, it.key(), it.value());
    set_path(doc, "analysis.needs", group.needs);
    for (std::size_t j = 0; j < spec.parameters.size(); ++j)
        set_path(doc, spec.parameters[j].key, spec.parameters[j].scene_value(theta[j]));
    return doc;
}

namespace {

// The free parameters: each a numeric key of the scene, unique, accepted at its bounds.
void parse_parameters(const JsonReader& r, const nlohmann::json& resolved, CalibrationSpec& spec) {
    if (!r.has("parameters") || !r.raw("parameters").is_array() || r.raw("parameters").empty())
        r.fail("parameters",
               "a non-empty list of free parameters, e.g. [{\"key\": \"contact.friction_pp\", \"min\": 0.05, \"max\": "
               "0.6, \"start\": 0.2}]");
    const auto& params = r.raw("parameters");
    for (std::size_t k = 0; k < params.size(); ++k) {
        const std::string path = "parameters[" + std::to_string(k) + "]";
        FreeParameter p = parse_parameter(params[k], path);
        for (const auto& q : spec.parameters)
            if (q.key == p.key)
                throw ConfigError(path + ".key = \"" + p.key + "\": expected a key no other parameter has");
        // The key must be a number the scene knows: set it and let the scene reader judge.
        nlohmann::json probe = spec.base;
        try {
            set_path(probe, p.key, p.scene_value(p.start));
        } catch (const ConfigError& e) {
            throw ConfigError(path + ".key = \"" + p.key + "\": " + e.what());
        }
        checked_scene(probe, path + ".key = \"" + p.key + "\"");
        const nlohmann::json* v = find_path(resolved, p.key);
        if (!v || !v->is_number())
            throw ConfigError(path + ".key = \"" + p.key +
                              "\": expected a numeric key of the scene (the resolved scene has " +
                              (v ? describe_value(*v) : std::string("no such key")) + ")");
        for (const char* bound : {"min", "max"}) {
            nlohmann::json at_bound = spec.base;
            const double scene_bound = p.scene_value(bound[1] == 'i' ? p.min : p.max);
            set_path(at_bound, p.key, scene_bound);
            try {
                parse_scene(at_bound);
            } catch (const ConfigError& e) {
                throw ConfigError(path + "." + bound + " = " + number_text(scene_bound) +
                                  ": the scene checker refuses the parameter there: " + e.what());
            }
        }
        spec.parameters.push_back(p);
    }
}

// The targets, inline or from CSV tables.
void parse_targets(const JsonReader& r, const std::string& base_dir, CalibrationSpec& spec) {
    if (!r.has("targets") || !r.raw("targets").is_array() || r.raw("targets").empty())
        r.fail("targets",
               "a non-empty list of targets, e.g. [{\"quantity\": \"theta_middle_deg\", \"at\": {\"drum.omega_rpm\": "
               "20}, \"value\": 35, \"error\": 0.5}]");
    const auto& targets = r.raw("targets");
    for (std::size_t k = 0; k < targets.size(); ++k) {
        const std::string path = "targets[" + std::to_string(k) + "]";
        if (!targets[k].is_object())
            throw ConfigError(path + " = " + describe_value(targets[k]) + ": expected a target object");
        if (targets[k].contains("csv"))
            csv_targets(targets[k], path, base_dir, spec.targets);
        else
            inline_target(targets[k], path, spec.targets);
    }
}

// Targets at the same conditions share a run; a parameter may not be a target's condition.
void group_targets(CalibrationSpec& spec) {
    // A target is measured at its conditions; the parameters are what the search varies.
    for (const CalibrationTarget& target : spec.targets)
        for (std::size_t j = 0; j < spec.parameters.size(); ++j)
            if (target.at.contains(spec.parameters[j].key))
                throw ConfigError(target.origin + ": its condition " + spec.parameters[j].key + " = " +
                                  describe_value(target.at[spec.parameters[j].key]) +
                                  " is also a free parameter (parameters[" + std::to_string(j) +
                                  "]): expected conditions the calibration holds fixed, not one it varies");
    // Targets at the same conditions share a run (keyed by the conditions' text: linear time).
    std::map<std::string, std::size_t> group_of;
    std::map<std::string, std::size_t> first_of;  // quantity + conditions -> the target that has them
    for (std::size_t t = 0; t < spec.targets.size(); ++t) {
        const CalibrationTarget& target = spec.targets[t];
        const std::string key = condition_key(target.at);
        auto [it, fresh] = group_of.emplace(key, spec.groups.size());
        if (fresh) spec.groups.push_back({target.at, {}, {}, condition_label(target.at)});
        ConditionGroup& group = spec.groups[it->second];
        group.targets.push_back(t);
        for (const char* n : target.quantity->needs)
            if (std::find(group.needs.begin(), group.needs.end(), n) == group.needs.end()) group.needs.push_back(n);
        const auto [same, first] = first_of.emplace(std::string(target.quantity->name) + " " + key, t);
        if (!first)
            throw ConfigError(target.origin + ": the same quantity (" + target.quantity->name +
                              ") at the same conditions (" + group.label + ") as " + spec.targets[same->second].origin +
                              ": expected one target per quantity and conditions (combine them)");
    }
}

// Every condition, at the start, is a scene the checker accepts.
void check_conditions(const CalibrationSpec& spec) {
    // Every condition, at the start, is a scene the checker accepts (the quantity included:
    // an end-cap target on a periodic drum is refused here).
    const std::vector<double> start = [&] {
        std::vector<double> s;
        for (const auto& p : spec.parameters) s.push_back(p.start);
        return s;
    }();
    for (const auto& g : spec.groups) {
        const auto& first = spec.targets[g.targets.front()];
        try {
            checked_scene(evaluation_scene(spec, g, start), first.origin + " at " + g.label);
        } catch (const ConfigError& e) {
            throw ConfigError(std::string(e.what()) + " (the target's quantity " + first.quantity->name +
                              " needs analysis.needs " + nlohmann::json(g.needs).dump() + ")");
        }
    }
}

}  // namespace

CalibrationSpec parse_calibration(const nlohmann::json& document, const std::string& source,
                                  const std::string& base_dir) {
    if (!document.is_object())
        throw ConfigError("the calibration = " + describe_value(document) + ": expected a JSON object");
    JsonReader r(document, "");
    CalibrationSpec spec;
    spec.source = source;
    spec.name = r.string("name", "calibration");
    if (r.has("base_scene") == r.has("scene"))
        r.fail(r.has("scene") ? "scene" : "base_scene",
               "exactly one of \"base_scene\" (a scene file, relative to the calibration file) and \"scene\" (an "
               "inline scene object)");
    if (r.has("scene")) {
        spec.base = r.raw("scene");
        if (!spec.base.is_object()) r.fail("scene", "a scene object");
    } else {
        const std::string path = r.string("base_scene", "");
        if (path.empty()) r.fail("base_scene", "a scene file path");
        try {
            spec.base = read_json_file(relative_to(base_dir, path));
        } catch (const ConfigError& e) {
            throw ConfigError("base_scene = \"" + path + "\": " + e.what());
        }
    }
    if (r.has("set")) {
        spec.set = r.raw("set");
        if (!spec.set.is_object())
            r.fail("set", "an object of scene key paths and values, e.g. {\"phases.measure_rev\": 2}");
        for (auto it = spec.set.begin(); it != spec.set.end(); ++it) {
            try {
                set_path(spec.base, it.key(), it.value());
            } catch (const ConfigError& e) {
                throw ConfigError("set." + it.key() + ": " + e.what());
            }
        }
    }
    spec.preset = r.string("preset", "");
    if (!spec.preset.empty()) spec.base["preset"] = spec.preset;
    // What an evaluation keeps: its numbers, no snapshot files (the figure-set machinery
    // also turns these off; here so that the calibrated scene does not inherit them).
    const Scene base_scene =
        checked_scene(spec.base, "the base scene" + std::string(spec.set.empty() ? "" : " with \"set\"") +
                                     (spec.preset.empty() ? "" : " and \"preset\""));
    const nlohmann::json resolved = scene_to_json(base_scene);

    parse_parameters(r, resolved, spec);
    parse_targets(r, base_dir, spec);
    if (r.has("search")) {
        JsonReader q = r.object("search");
        spec.search.screen_only = q.boolean("screen_only", false);
        if (q.has("restarts")) {
            spec.search.restarts = std::size_t(q.unsigned_integer("restarts", 1));
            if (spec.search.restarts > 10)
                throw ConfigError("search.restarts = " + std::to_string(spec.search.restarts) +
                                  ": expected 0 to 10 new stars after a verifying run misses");
        }
        q.reject_unknown_keys();
    }
    // A screen measures sensitivities and may have fewer targets; a calibration may not.
    if (spec.targets.size() < spec.parameters.size() && !spec.search.screen_only)
        throw ConfigError(
            "targets: " + std::to_string(spec.targets.size()) + " target(s) for " +
            std::to_string(spec.parameters.size()) +
            " free parameters: expected at least as many targets as parameters (a single target identifies at most one "
            "parameter; add targets at other conditions, or other quantities)");

    if (spec.targets.size() > kMaxTargets)
        throw ConfigError("targets: " + std::to_string(spec.targets.size()) + " targets: expected at most " +
                          std::to_string(kMaxTargets) + " (a calibration runs every target's conditions at each " +
                          "evaluation)");
    group_targets(spec);
    check_conditions(spec);
    if (r.has("budget")) {
        JsonReader b = r.object("budget");
        if (b.has("evaluations")) spec.search.max_evaluations = std::size_t(b.unsigned_integer("evaluations", 30));
        if (b.has("core_hours")) spec.search.max_core_s = b.positive("core_hours", 1) * 3600;
        b.reject_unknown_keys();
        if (spec.search.max_evaluations < 2 * spec.parameters.size() + (spec.search.screen_only ? 1 : 2))
            b.fail("evaluations",
                   "at least " + std::to_string(2 * spec.parameters.size() + (spec.search.screen_only ? 1 : 2)) +
                       " (the screen takes 2 per parameter and the start, and a step and its check follow)");
    } else {
        spec.search.max_evaluations = 30;
    }
    r.reject_unknown_keys();
    return spec;
}

CalibrationSpec load_calibration(const std::string& path) {
    nlohmann::json doc = read_json_file(path);
    try {
        return parse_calibration(doc, path, std::filesystem::path(path).parent_path().string());
    } catch (const ConfigError& e) {
        throw ConfigError(path + ": " + e.what());
    }
}

}  // namespace repose
