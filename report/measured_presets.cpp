#include "report/measured_presets.hpp"

#include <algorithm>
#include <cmath>

#include "scene/json_reader.hpp"
#include "results/json_numbers.hpp"
#include "results/run_result.hpp"
#include "version.hpp"

namespace repose {

namespace {

const char* quantity_key(const std::string& q) {
    if (q == "theta_middle") return "theta_middle_deg";
    if (q == "theta_endcap") return "theta_endcap_deg";
    if (q == "delta_theta") return "delta_theta_deg";
    return "zeta_cm";
}

// The knobs a preset or a boundary model sets, read from a point's resolved scene.
nlohmann::json knobs(const nlohmann::json& resolved) {
    return {{"time.steps_per_contact", resolved["time"].value("steps_per_contact", nlohmann::json(nullptr))},
            {"phases.transient_rev", resolved["phases"]["transient_rev"]},
            {"phases.measure_rev", resolved["phases"]["measure_rev"]},
            {"drum.axial_boundary", resolved["drum"]["axial_boundary"]},
            {"drum.length_m", resolved["drum"]["length_m"]}};
}

// The study's scene in a line of numbers.
nlohmann::json scene_summary(const nlohmann::json& r, double particles) {
    return {{"radius_m", r["drum"]["radius_m"]},
            {"length_m", r["drum"]["length_m"]},
            {"omega_rpm", r["drum"]["omega_rpm"]},
            {"diameter_m", r["grains"]["diameter_m"]},
            {"stiffness_n_m", r["contact"].value("stiffness_n_m", nlohmann::json(nullptr))},
            {"particles", json_number(particles)}};
}

}  // namespace

nlohmann::json measured_presets(const ReportInput& in) {
    const Plan& plan = *in.plan;
    nlohmann::json entries = nlohmann::json::object(), reference;
    for (std::size_t k = 0; k < in.figures.size() && k < in.set->figures.size(); ++k) {
        const FigureSpec& spec = in.set->figures[k];
        if (!spec.kind->tabulates || !spec.average_each_sweep) continue;
        const std::string q = quantity_key(spec.quantity);
        for (const auto& row : in.figures[k].table) {
            if (row.value("reference", false) && row.contains("reference_result")) {
                // A kept reference run: its own result.json gives its knobs and scene.
                if (reference.is_null()) {
                    const RunResult kept = read_run_result(read_json_file(spec.reference_result));
                    const nlohmann::json& r = kept.scene;
                    reference = {{"result", spec.reference_result},
                                 {"runs", 1},
                                 {"settings", knobs(r)},
                                 {"particle_steps", row["particle_steps"]},
                                 {"scene", scene_summary(r, kept.particles_number())},
                                 {"values", nlohmann::json::object()}};
                }
                reference["values"][q] = {{"value", row["value"]}, {"err", row["err"]}};
                continue;
            }
            if (!row.contains("sweep")) continue;
            const std::string sweep = row["sweep"];
            // The sweep's first point gives its knobs and the study's scene.
            const PlannedPoint* first = nullptr;
            for (const PlannedPoint& p : plan.points)
                if (!first && std::find(p.sweeps.begin(), p.sweeps.end(), sweep) != p.sweeps.end()) first = &p;
            if (!first) continue;
            if (row.value("reference", false)) {
                if (reference.is_null()) {
                    const nlohmann::json& r = first->resolved;
                    reference = {{"sweep", sweep},
                                 {"runs", row["runs"]},
                                 {"settings", knobs(r)},
                                 {"particle_steps", row["particle_steps"]},
                                 {"scene", scene_summary(r, first->particles_estimate)},
                                 {"values", nlohmann::json::object()}};
                }
                reference["values"][q] = {{"value", row["value"]}, {"err", row["err"]}, {"runs", row["measured_runs"]}};
                continue;
            }
            nlohmann::json& e = entries[sweep];
            if (e.is_null()) {
                e = {{"preset", row["preset"]},
                     {"axial_boundary", row["axial_boundary"]},
                     {"settings", knobs(first->resolved)},
                     {"runs", row["runs"]},
                     {"particle_steps", row["particle_steps"]},
                     {"wall_seconds_per_run", json_number(sweep_mean_wall_s(in, sweep))},
                     {"errors", nlohmann::json::object()}};
            }
            if (row.contains("bias"))
                e["errors"][q] = {{"bias", row["bias"]},
                                  {"err", row["error_err"]},
                                  {"pareto", row["pareto"]},
                                  {"runs", row["measured_runs"]}};
            else
                e["errors"][q] = nullptr;
            if (row.contains("relative_cost")) e["relative_cost"] = row["relative_cost"];
        }
    }
    if (entries.empty() && reference.is_null()) return nullptr;
    return {
        {"format", "repose measured presets"},
        {"made_by", in.set->source.empty() ? in.set->name : in.set->source},
        {"figure_set", in.set->name},
        {"git_revision", REPOSE_GIT_REVISION},
        {"results_revision", results_revision_of(in)},
        {"what",
         "bias = mean over the runs (seeds), weighted by 1/err^2, minus the reference's mean; err combines both means' "
         "errors (each 1/sqrt(sum 1/err^2), scaled up by sqrt(chi2/(n-1)) where the seeds scatter more than that); "
         "pareto: no cheaper entry is closer to the reference; runs: how many runs measured the quantity (a fit may "
         "leave "
         "zeta out)"},
        {"reference", reference},
        {"entries", entries}};
}

}  // namespace repose
