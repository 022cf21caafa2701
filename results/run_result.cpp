#include "run_result.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <zlib.h>

#include "results/json_numbers.hpp"

namespace repose {

namespace {

nlohmann::json raw(const nlohmann::json& j, const char* object, const char* key) {
    if (!j.is_object() || !j.contains(object) || !j[object].is_object()) return nullptr;
    return j[object].value(key, nlohmann::json(nullptr));
}

ResultEstimate estimate(const nlohmann::json& j, const char* key) {
    return {number_at(j, {key, "value"}), number_at(j, {key, "err"})};
}

// The file's own top-level keys; every other top-level key is the angle meter's.
constexpr const char* kOwnKeys[] = {"result_version", "repose_version", "git_revision", "scene_hash", "run_id",
                                    "checksum",       "scene",          "preset",       "model",      "derived",
                                    "observed",       "outputs",        "cost",         "run_length"};

bool own_key(const std::string& key) {
    for (const char* k : kOwnKeys)
        if (key == k) return true;
    return false;
}

std::string text(const nlohmann::json& j, const char* object, const char* key) {
    const nlohmann::json v = raw(j, object, key);
    return v.is_string() ? v.get<std::string>() : std::string();
}

void put_if(nlohmann::json& j, const char* key, const std::string& value) {
    if (!value.empty()) j[key] = value;
}

void put_if(nlohmann::json& j, const char* key, const nlohmann::json& value) {
    if (!value.is_null()) j[key] = value;
}

template <class T>
nlohmann::json or_null(const std::optional<T>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// A count; a whole number written as a float (1e6, by hand) counts too.
std::optional<std::int64_t> integer(const nlohmann::json& v) {
    if (v.is_number_integer()) return v.get<std::int64_t>();
    if (v.is_number_float()) {
        const double x = v.get<double>();
        if (std::isfinite(x) && x == std::floor(x) && std::abs(x) < 9e18) return std::int64_t(x);
    }
    return std::nullopt;
}

// A per-phase object ({"settle": x, ...}); absent when the file has none. A null value (a
// phase not measured) reads as NaN and writes back as null.
std::optional<std::map<std::string, double>> phase_numbers(const nlohmann::json& v) {
    if (!v.is_object()) return std::nullopt;
    std::map<std::string, double> out;
    for (auto it = v.begin(); it != v.end(); ++it)
        out[it.key()] = it.value().is_number() ? it.value().get<double>() : NAN;
    return out;
}

std::optional<std::map<std::string, std::int64_t>> phase_integers(const nlohmann::json& v) {
    if (!v.is_object()) return std::nullopt;
    std::map<std::string, std::int64_t> out;
    for (auto it = v.begin(); it != v.end(); ++it)
        if (const auto n = integer(it.value())) out[it.key()] = *n;
    return out;
}

std::vector<std::string> strings(const nlohmann::json& v) {
    std::vector<std::string> out;
    if (v.is_array())
        for (const auto& s : v)
            if (s.is_string()) out.push_back(s.get<std::string>());
    return out;
}

std::vector<RunResult::Cost::ThreadsChange> read_threads_history(const nlohmann::json& v) {
    std::vector<RunResult::Cost::ThreadsChange> out;
    if (v.is_array())
        for (const auto& t : v)
            if (t.is_object()) out.push_back({t.value("threads", 1), t.value("from_step", std::int64_t(0))});
    return out;
}

nlohmann::json cost_json(const RunResult::Cost& c) {
    nlohmann::json cost = {{"wall_seconds", phase_seconds_json(c.wall_seconds)},
                           {"steps", or_null(c.steps)},
                           {"particle_steps_per_second", json_number(c.particle_steps_per_second)},
                           {"neighbour_rebuilds", or_null(c.neighbour_rebuilds)},
                           {"resumed", c.resumed},
                           {"threads", c.threads},
                           {"rendering", nullptr}};
    if (c.rendering)
        cost["rendering"] = {{"render_seconds", json_number(c.rendering->render_seconds)},
                             {"engine_wait_seconds", json_number(c.rendering->engine_wait_seconds)}};
    if (c.cpu_seconds) cost["cpu_seconds"] = phase_seconds_json(c.cpu_seconds);
    put_if(cost, "force_kernel", c.force_kernel);
    put_if(cost, "omp_wait_policy", c.omp_wait_policy);
    if (!c.amended_on_resume.empty()) cost["amended_on_resume"] = c.amended_on_resume;
    for (const auto& t : c.threads_history)
        cost["threads_history"].push_back({{"threads", t.threads}, {"from_step", t.from_step}});
    return cost;
}

RunResult::Cost read_cost(const nlohmann::json& r) {
    RunResult::Cost c;
    c.wall_seconds = phase_numbers(raw(r, "cost", "wall_seconds"));
    c.cpu_seconds = phase_numbers(raw(r, "cost", "cpu_seconds"));
    c.steps = phase_integers(raw(r, "cost", "steps"));
    c.particle_steps_per_second = number_at(r, {"cost", "particle_steps_per_second"});
    c.neighbour_rebuilds = integer(raw(r, "cost", "neighbour_rebuilds"));
    const nlohmann::json resumed = raw(r, "cost", "resumed"), threads = raw(r, "cost", "threads");
    c.resumed = resumed.is_boolean() && resumed.get<bool>();
    c.threads = threads.is_number_integer() ? threads.get<int>() : 1;
    c.force_kernel = text(r, "cost", "force_kernel");
    c.omp_wait_policy = text(r, "cost", "omp_wait_policy");
    const nlohmann::json rendering = raw(r, "cost", "rendering");
    if (rendering.is_object())
        c.rendering = RunResult::Cost::Rendering{number_at(rendering, {"render_seconds"}),
                                                 number_at(rendering, {"engine_wait_seconds"})};
    c.amended_on_resume = strings(raw(r, "cost", "amended_on_resume"));
    c.threads_history = read_threads_history(raw(r, "cost", "threads_history"));
    return c;
}

}  // namespace

namespace {

nlohmann::json run_length_json(const RunResult::RunLength& l) {
    nlohmann::json j = {{"mode", l.mode}};
    if (l.mode == "accuracy")
        j["targets"] = {{"error_deg", json_number(l.target_error_deg)},
                        {"zeta_rel", json_number(l.target_error_zeta_rel)}};
    if (l.mode == "accuracy" && std::isfinite(l.target_error_endcap_deg))
        j["targets"]["endcap_error_deg"] = l.target_error_endcap_deg;
    nlohmann::json phases = nlohmann::json::array();
    for (const auto& p : l.phases) {
        nlohmann::json one = {{"name", p.name}, {"ended", p.ended}, {"rev", json_number(p.rev)}};
        if (l.mode == "accuracy") {
            one["floor_rev"] = json_number(p.floor_rev);
            one["ceiling_rev"] = json_number(p.ceiling_rev);
        }
        put_if(one, "why", p.why);
        phases.push_back(one);
    }
    j["phases"] = phases;
    return j;
}

std::optional<RunResult::RunLength> read_run_length(const nlohmann::json& r) {
    const auto it = r.find("run_length");
    if (it == r.end() || !it->is_object()) return std::nullopt;
    const nlohmann::json& j = *it;
    RunResult::RunLength l;
    l.mode = text(r, "run_length", "mode");
    l.target_error_deg = number_at(j, {"targets", "error_deg"});
    l.target_error_zeta_rel = number_at(j, {"targets", "zeta_rel"});
    l.target_error_endcap_deg = number_at(j, {"targets", "endcap_error_deg"});
    for (const auto& p : j.value("phases", nlohmann::json::array())) {
        if (!p.is_object()) continue;
        l.phases.push_back({p.value("name", ""), p.value("ended", ""), p.value("why", ""), number_at(p, {"rev"}),
                            number_at(p, {"floor_rev"}), number_at(p, {"ceiling_rev"})});
    }
    return l;
}

}  // namespace

nlohmann::json phase_seconds_json(const std::optional<std::map<std::string, double>>& v) {
    if (!v) return nullptr;
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [phase, x] : *v) out[phase] = json_number(x);
    return out;
}

ResultEstimate RunResult::quantity(const std::string& name) const {
    if (name == "theta_endcap") return theta_endcap_deg;
    if (name == "theta_middle") return theta_middle_deg;
    if (name == "theta_inf") return fit.theta_inf_deg;
    if (name == "delta_theta") return fit.delta_theta_deg;
    if (name == "zeta") return {100 * fit.zeta_m.value, 100 * fit.zeta_m.err};
    return {};
}

nlohmann::json run_result_json(const RunResult& r) {
    nlohmann::json out = {
        {"result_version", kResultVersion},
        {"repose_version", r.repose_version},
        {"git_revision", r.git_revision},
        {"scene_hash", r.scene_hash},
        {"observed",
         {{"max_overlap_pair_fraction", json_number(r.max_overlap_pair_fraction)},
          {"max_overlap_wall_fraction", json_number(r.max_overlap_wall_fraction)},
          {"simulated_s", json_number(r.simulated_s)},
          {"steps", or_null(r.steps)}}},
    };
    put_if(out, "run_id", r.run_id);
    put_if(out, "checksum", r.checksum);
    put_if(out, "scene", r.scene);
    put_if(out, "preset", r.preset);
    put_if(out, "model", r.model);
    put_if(out, "derived", r.derived);

    nlohmann::json outputs = {{"snapshots", r.outputs.snapshots}};
    put_if(outputs, "snapshot_index", r.outputs.snapshot_index);
    put_if(outputs, "settled_bed", r.outputs.settled_bed);
    put_if(outputs, "theta_profile_csv", r.outputs.theta_profile_csv);
    put_if(outputs, "drum_geometry", r.outputs.drum_geometry);
    if (r.outputs.has_renders) {
        nlohmann::json list = nlohmann::json::array();
        for (const ResultRender& rr : r.renders) {
            nlohmann::json one = {{"view", rr.view}, {"files", rr.files}};
            put_if(one, "frames", or_null(rr.frames));
            put_if(one, "video_frames", or_null(rr.video_frames));
            put_if(one, "width_px", or_null(rr.width_px));
            put_if(one, "height_px", or_null(rr.height_px));
            list.push_back(one);
        }
        outputs["renders"] = list;
    }
    if (!r.outputs.windows.empty()) outputs["windows"] = r.outputs.windows;
    if (!r.outputs.checksums.empty()) outputs["checksums"] = r.outputs.checksums;
    out["outputs"] = outputs;

    out["cost"] = cost_json(r.cost);
    if (r.run_length) out["run_length"] = run_length_json(*r.run_length);

    if (r.analysis.is_object())
        for (auto it = r.analysis.begin(); it != r.analysis.end(); ++it) {
            if (own_key(it.key()))
                throw std::logic_error("run_result_json: the angle meter's results name the file's own key \"" +
                                       it.key() + "\"");
            out[it.key()] = it.value();
        }
    return out;
}

std::vector<ResultRender> read_result_renders(const nlohmann::json& list) {
    std::vector<ResultRender> out;
    if (!list.is_array()) return out;
    for (const auto& rr : list) {
        if (!rr.is_object()) continue;
        ResultRender render;
        render.view = rr.value("view", "");
        for (const auto& file : rr.value("files", nlohmann::json::array()))
            if (file.is_string()) render.files.push_back(file.get<std::string>());
        render.frames = integer(rr.value("frames", nlohmann::json(nullptr)));
        render.video_frames = integer(rr.value("video_frames", nlohmann::json(nullptr)));
        render.width_px = integer(rr.value("width_px", nlohmann::json(nullptr)));
        render.height_px = integer(rr.value("height_px", nlohmann::json(nullptr)));
        out.push_back(render);
    }
    return out;
}

RunResult read_run_result(const nlohmann::json& r) {
    RunResult out;
    if (!r.is_object()) return out;
    out.present = true;
    out.version =
        r.contains("result_version") && r["result_version"].is_number_integer() ? r["result_version"].get<int>() : 1;
    if (out.version > kResultVersion)
        throw std::runtime_error("a result.json of format " + std::to_string(out.version) + ", newer than the format " +
                                 std::to_string(kResultVersion) + " this build of repose reads");
    out.repose_version = r.value("repose_version", "");
    out.git_revision = r.value("git_revision", "");
    out.scene_hash = r.value("scene_hash", "");
    out.run_id = r.contains("run_id") && r["run_id"].is_string() ? r["run_id"].get<std::string>() : "";
    out.checksum = r.contains("checksum") && r["checksum"].is_string() ? r["checksum"].get<std::string>() : "";
    out.scene = r.value("scene", nlohmann::json(nullptr));
    out.preset = r.value("preset", nlohmann::json(nullptr));
    out.model = r.value("model", nlohmann::json(nullptr));
    out.derived = r.value("derived", nlohmann::json(nullptr));
    for (auto it = r.begin(); it != r.end(); ++it)
        if (!own_key(it.key())) out.analysis[it.key()] = it.value();

    out.drum_radius_m = number_at(r, {"scene", "drum", "radius_m"});
    out.particles = integer(raw(r, "derived", "particles"));
    out.stiffness_n_m = number_at(r, {"derived", "stiffness_n_m"});
    out.dt_over_contact_time = number_at(r, {"derived", "dt_over_contact_time"});

    out.max_overlap_pair_fraction = number_at(r, {"observed", "max_overlap_pair_fraction"});
    out.max_overlap_wall_fraction = number_at(r, {"observed", "max_overlap_wall_fraction"});
    out.simulated_s = number_at(r, {"observed", "simulated_s"});
    out.steps = integer(raw(r, "observed", "steps"));

    out.outputs.snapshots = integer(raw(r, "outputs", "snapshots")).value_or(0);
    out.outputs.snapshot_index = text(r, "outputs", "snapshot_index");
    out.outputs.settled_bed = text(r, "outputs", "settled_bed");
    out.outputs.theta_profile_csv = text(r, "outputs", "theta_profile_csv");
    out.outputs.drum_geometry = text(r, "outputs", "drum_geometry");
    for (const auto& w : raw(r, "outputs", "windows"))
        if (w.is_string()) out.outputs.windows.push_back(w.get<std::string>());
    const nlohmann::json sums = raw(r, "outputs", "checksums");
    if (sums.is_object())
        for (auto it = sums.begin(); it != sums.end(); ++it)
            if (it.value().is_string()) out.outputs.checksums[it.key()] = it.value().get<std::string>();
    const nlohmann::json renders = raw(r, "outputs", "renders");
    out.outputs.has_renders = renders.is_array();
    out.renders = read_result_renders(renders);

    out.cost = read_cost(r);
    out.run_length = read_run_length(r);

    // The angle meter's results.
    out.slice_width_m = number_at(r, {"slice_width_m"});
    out.theta_endcap_deg = estimate(r, "theta_endcap_deg");
    out.theta_middle_deg = estimate(r, "theta_middle_deg");
    out.wall_speed_ratio = {number_at(r, {"wall_slip", "speed_ratio", "value"}),
                            number_at(r, {"wall_slip", "speed_ratio", "err"})};
    if (r.contains("fit")) {
        const nlohmann::json& f = r["fit"];
        out.fit.present = true;
        out.fit.document = f;
        if (f.is_object()) {
            out.fit.ok = f.value("ok", false);
            out.fit.theta_inf_deg = {number_at(f, {"theta_inf_deg"}), number_at(f, {"theta_inf_err_deg"})};
            out.fit.delta_theta_deg = {number_at(f, {"delta_theta_deg"}), number_at(f, {"delta_theta_err_deg"})};
            out.fit.zeta_m = {number_at(f, {"zeta_m"}), number_at(f, {"zeta_err_m"})};
            out.fit.zeta_over_r = number_at(f, {"zeta_over_r"});
            out.fit.length_m = number_at(f, {"length_m"});
            out.fit.zeta_note = f.value("zeta_note", std::string());
        }
    }
    if (r.contains("regime") && r["regime"].is_string()) out.regime = r["regime"].get<std::string>();
    out.warnings = strings(r.value("warnings", nlohmann::json::array()));
    if (r.contains("theta_profile") && r["theta_profile"].is_object()) {
        out.has_profile = true;
        for (const auto& p : r["theta_profile"].value("raw", nlohmann::json::array()))
            out.profile_raw.push_back({number_at(p, {"z_m"}), number_at(p, {"theta_deg"}), number_at(p, {"err_deg"})});
    }
    if (r.contains("window") && r["window"].is_object()) {
        const nlohmann::json& w = r["window"];
        out.window.present = true;
        out.window.skip_rev = w.value("skip_rev", 0.0);
        out.window.length_rev = number_at(w, {"length_rev"});
        out.window.slice_width_m = number_at(r, {"analysis", "slice_width_m"});
    }
    return out;
}

std::string run_result_shape_problem(const nlohmann::json& r) {
    if (!r.is_object()) return "it is not a JSON object";
    const std::pair<const char*, nlohmann::json::value_t> keys[] = {{"repose_version", nlohmann::json::value_t::string},
                                                                    {"scene_hash", nlohmann::json::value_t::string},
                                                                    {"scene", nlohmann::json::value_t::object},
                                                                    {"derived", nlohmann::json::value_t::object},
                                                                    {"observed", nlohmann::json::value_t::object},
                                                                    {"outputs", nlohmann::json::value_t::object},
                                                                    {"cost", nlohmann::json::value_t::object}};
    for (const auto& [key, type] : keys) {
        if (!r.contains(key)) return std::string("it has no \"") + key + "\"";
        if (r[key].type() != type) return std::string("its \"") + key + "\" is a " + r[key].type_name();
    }
    const double simulated = number_at(r, {"observed", "simulated_s"});
    if (!(simulated >= 0)) return "its observed.simulated_s is missing or negative";
    if (r.contains("result_version") &&
        (!r["result_version"].is_number_integer() || r["result_version"].get<int>() < 1))
        return "its result_version is not a format number";
    if (r.contains("result_version") && r["result_version"].get<int>() > kResultVersion)
        return "it is of format " + std::to_string(r["result_version"].get<int>()) + ", newer than this build reads";
    return "";
}

std::string kept_result_problem(const nlohmann::json& r, bool need_scene) {
    const bool scene_ok = r.is_object() && r.contains("scene") && r["scene"].is_object();
    if (!r.is_object() || (need_scene && !scene_ok) || !r.contains("derived") || !r.contains("observed"))
        return need_scene ? "expected a repose result.json (with scene, derived and observed)"
                          : "expected a repose result.json or angles.json (with derived and observed)";
    return "";
}

namespace {

std::string crc_hex(const std::string& bytes) {
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), uInt(bytes.size()));
    char buf[16];
    std::snprintf(buf, sizeof buf, "%08lx", static_cast<unsigned long>(crc & 0xffffffffUL));
    return buf;
}

// Why the angle meter's estimate at `key` cannot be one: absent where the analysis writes
// it, of the wrong type, not a finite number of degrees in `lo`..`hi`, or an error below 0.
std::string estimate_problem(const nlohmann::json& r, const char* key, double lo, double hi) {
    if (!r.contains(key)) return std::string("its ") + key + " is missing";
    const nlohmann::json& e = r[key];
    if (e.is_null()) return "";  // not measured (a slab's end caps)
    if (!e.is_object()) return std::string("its ") + key + " is a " + e.type_name() + ", not {value, err}";
    for (const char* part : {"value", "err"}) {
        if (!e.contains(part)) return std::string("its ") + key + "." + part + " is missing";
        const nlohmann::json& v = e[part];
        if (v.is_null()) continue;
        if (!v.is_number()) return std::string("its ") + key + "." + part + " is a " + v.type_name() + ", not a number";
        const double x = v.get<double>();
        const bool ok = part[0] == 'v' ? (x >= lo && x <= hi) : (x >= 0 && x <= hi - lo);
        if (!std::isfinite(x) || !ok) {
            char range[64];
            std::snprintf(range, sizeof range, "[%g, %g] deg", part[0] == 'v' ? lo : 0.0,
                          part[0] == 'v' ? hi : hi - lo);
            return std::string("its ") + key + "." + part + " = " + v.dump() + " lies outside " + range;
        }
    }
    return "";
}

}  // namespace

std::string result_checksum(const nlohmann::json& document) {
    nlohmann::json rest = document;
    if (rest.is_object()) rest.erase("checksum");
    return crc_hex(rest.dump());
}

std::string result_checksum_problem(const nlohmann::json& r, const std::string& dir) {
    if (!r.is_object() || !r.contains("checksum")) return "";
    if (!r["checksum"].is_string() || r["checksum"].get<std::string>() != result_checksum(r))
        return "its checksum does not match its content (result.json was changed after repose wrote it)";
    const nlohmann::json sums = raw(r, "outputs", "checksums");
    if (dir.empty() || !sums.is_object()) return "";
    for (auto it = sums.begin(); it != sums.end(); ++it) {
        std::ifstream in(dir + "/" + it.key(), std::ios::binary);
        if (!in) return it.key() + ", which result.json lists, is missing";
        const std::string bytes((std::istreambuf_iterator<char>(in)), {});
        if (!it.value().is_string() || crc_hex(bytes) != it.value().get<std::string>())
            return it.key() + " was changed after repose wrote it (its CRC-32 is not the one result.json lists)";
    }
    return "";
}

std::string result_values_problem(const nlohmann::json& r) {
    if (!r.is_object()) return "it is not a JSON object";
    // Without analysis a run writes no angles (scene.analysis.enabled false).
    const nlohmann::json enabled = raw(r.value("scene", nlohmann::json::object()), "analysis", "enabled");
    if (enabled.is_boolean() && !enabled.get<bool>()) return "";
    for (const char* key : {"theta_endcap_deg", "theta_middle_deg"}) {
        const std::string why = estimate_problem(r, key, 0.0, 90.0);
        if (!why.empty()) return why;
    }
    if (r.contains("fit") && r["fit"].is_object()) {
        const nlohmann::json& f = r["fit"];
        for (const char* key : {"theta_inf_deg", "theta_inf_err_deg", "delta_theta_deg", "delta_theta_err_deg",
                                "zeta_m", "zeta_err_m", "zeta_over_r"}) {
            const nlohmann::json v = f.value(key, nlohmann::json());
            if (v.is_null()) continue;  // not fitted, or not determined
            if (!v.is_number() || !std::isfinite(v.get<double>()) || std::abs(v.get<double>()) > 1e3) {
                char buf[160];
                std::snprintf(buf, sizeof buf, "its fit.%s = %s: expected a finite number or null", key,
                              v.dump().substr(0, 40).c_str());
                return buf;
            }
        }
    }
    if (r.contains("regime") && !r["regime"].is_null() && !r["regime"].is_string())
        return std::string("its regime is a ") + r["regime"].type_name() + ", not a name";
    return "";
}

}  // namespace repose
