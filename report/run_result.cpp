#include "run_result.hpp"

#include <stdexcept>

#include "report/json_numbers.hpp"

namespace repose {

namespace {

nlohmann::json raw(const nlohmann::json& j, const char* object, const char* key) {
    if (!j.is_object() || !j.contains(object) || !j[object].is_object()) return nullptr;
    return j[object].value(key, nlohmann::json(nullptr));
}

ResultEstimate estimate(const nlohmann::json& j, const char* key) {
    return {number_at(j, {key, "value"}), number_at(j, {key, "err"})};
}

}  // namespace

RunResult read_run_result(const nlohmann::json& r) {
    RunResult out;
    out.warnings = nlohmann::json::array();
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
    out.scene = r.value("scene", nlohmann::json(nullptr));
    out.drum_radius_m = number_at(r, {"scene", "drum", "radius_m"});
    out.particles = raw(r, "derived", "particles");
    out.simulated_s = raw(r, "observed", "simulated_s");
    out.steps = raw(r, "observed", "steps");
    out.stiffness_n_m = number_at(r, {"derived", "stiffness_n_m"});
    out.dt_over_contact_time = number_at(r, {"derived", "dt_over_contact_time"});
    out.slice_width_m = number_at(r, {"slice_width_m"});
    out.theta_endcap_deg = estimate(r, "theta_endcap_deg");
    out.theta_middle_deg = estimate(r, "theta_middle_deg");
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
    out.particle_steps_per_second = number_at(r, {"cost", "particle_steps_per_second"});
    out.phase_wall_seconds = raw(r, "cost", "wall_seconds");
    out.regime = r.value("regime", nlohmann::json(nullptr));
    out.warnings = r.value("warnings", nlohmann::json::array());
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
    if (r.contains("outputs") && r["outputs"].is_object() && r["outputs"].contains("renders"))
        for (const auto& rr : r["outputs"]["renders"]) {
            ResultRender render;
            render.view = rr.value("view", "");
            for (const auto& file : rr.value("files", nlohmann::json::array()))
                if (file.is_string()) render.files.push_back(file.get<std::string>());
            out.renders.push_back(render);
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

}  // namespace repose
