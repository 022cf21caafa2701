#include "calibration_report.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>

#include "engine/units.hpp"
#include "scene/scene_json.hpp"
#include "io/atomic_file.hpp"
#include "render/chart_file.hpp"
#include "render/offscreen_canvas.hpp"
#include "results/json_numbers.hpp"
#include "report/report_document.hpp"
#include "version.hpp"

namespace repose {

namespace {

std::string fmt(double v, const char* f = "%.4g") { return number_text(v, f); }
std::string pm(double v, double e, const char* f = "%.4g") { return plus_minus_text(v, e, f); }

std::string at_text(const nlohmann::json& at) {
    if (at.empty()) return "(base scene)";
    std::string s;
    for (auto it = at.begin(); it != at.end(); ++it)
        s += (s.empty() ? "" : ", ") + it.key() + " = " +
             (it.value().is_string() ? it.value().get<std::string>() : it.value().dump());
    return s;
}

const Rgb kColours[] = {{0.12, 0.35, 0.75}, {0.85, 0.35, 0.1}, {0.15, 0.6, 0.25},
                        {0.55, 0.2, 0.65},  {0.6, 0.5, 0.1},   {0.3, 0.3, 0.3}};
Rgb colour(std::size_t k) { return kColours[k % (sizeof kColours / sizeof kColours[0])]; }

// The evaluation the calibration's values are measured by: the verifying run, else none.
const Evaluation* verified(const ResponseSurfaceSearch& s) {
    if (!s.history().empty() && s.history().back().stage == "verify") return &s.history().back();
    return nullptr;
}

// The one numeric condition key all targets vary along (e.g. drum.omega_rpm), if there is one.
std::string common_axis(const CalibrationSpec& spec) {
    std::string key;
    for (const auto& t : spec.targets) {
        if (t.at.size() != 1 || !t.at.begin().value().is_number()) return "";
        if (key.empty()) key = t.at.begin().key();
        if (key != t.at.begin().key()) return "";
    }
    return key;
}

}  // namespace

nlohmann::json calibrated_scene(const CalibrationReportInput& in) {
    nlohmann::json doc = in.spec->base;
    const auto& fit = in.search->fit();
    for (std::size_t j = 0; j < in.spec->parameters.size(); ++j)
        set_path(
            doc, in.spec->parameters[j].key,
            in.spec->parameters[j].scene_value(in.search->has_fit() ? fit.theta[j] : in.spec->parameters[j].start));
    doc["name"] = in.spec->name + "-calibrated";
    return doc;
}

std::string verification_warning(double chi2_measured, int targets, double chi2_surface, int dof) {
    if (targets <= 0 || verification_agrees(chi2_measured, targets)) return "";
    char buf[600];
    if (std::isfinite(chi2_surface) && chi2_surface < dof + 4 * std::sqrt(2.0 * std::max(dof, 1)))
        std::snprintf(buf, sizeof buf,
                      "the verifying run misses the targets by more than their errors allow (chi^2 = %.3g over %d "
                      "targets, where the response surface predicted %.3g for %d degrees of freedom): the surface "
                      "does not describe the response here, so the calibration is not converged; evaluate around "
                      "the verified point with a smaller step, or free a parameter that changes the targets' shape",
                      chi2_measured, targets, chi2_surface, dof);
    else
        std::snprintf(buf, sizeof buf,
                      "the verifying run misses the targets by more than their errors allow (chi^2 = %.3g over %d "
                      "targets) and so does the response surface (chi^2 = %.3g for %d degrees of freedom): no "
                      "values of the free parameters fit these targets within their errors; free another "
                      "parameter, or state larger errors if the targets' scatter says so",
                      chi2_measured, targets, chi2_surface, dof);
    return buf;
}

namespace {

// calibration.json's parameters: each with its bounds, screen step and fitted value.
void parameter_values(const CalibrationReportInput& in, nlohmann::json& v) {
    const CalibrationSpec& spec = *in.spec;
    const ResponseSurfaceSearch& s = *in.search;
    const auto& fit = s.fit();
    v["parameters"] = nlohmann::json::array();
    for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
        const auto& p = spec.parameters[j];
        // A log parameter's numbers are the search's, log10 of the scene's; "scene_value" and its
        // 1-sigma interval say what they mean in the scene's units.
        nlohmann::json e = {{"key", p.key},
                            {"scale", p.log10_scale ? "log10" : "linear"},
                            {"min", p.min},
                            {"max", p.max},
                            {"start", p.start}};
        if (s.screened()) e["screen_step"] = s.sensitivity().step[j];
        if (s.has_fit()) {
            e["value"] = fit.theta[j];
            e["err"] = json_number(fit.err[j]);
            e["identified"] = bool(fit.identified[j]);
            e["at_bound"] = fit.theta[j] <= p.min || fit.theta[j] >= p.max;
            if (p.log10_scale) {
                e["scene_value"] = p.scene_value(fit.theta[j]);
                if (std::isfinite(fit.err[j]))
                    e["scene_interval"] = {p.scene_value(fit.theta[j] - fit.err[j]),
                                           p.scene_value(fit.theta[j] + fit.err[j])};
            }
        }
        v["parameters"].push_back(e);
    }
}

// The fit's correlations, covariances, chi^2 and response surface, where there is a fit.
void fit_values(const CalibrationReportInput& in, nlohmann::json& v) {
    const CalibrationSpec& spec = *in.spec;
    const ResponseSurfaceSearch& s = *in.search;
    const auto& fit = s.fit();
    if (s.has_fit()) {
        nlohmann::json cor = nlohmann::json::array(), cov = nlohmann::json::array();
        for (Eigen::Index a = 0; a < fit.correlation.rows(); ++a) {
            nlohmann::json rc = nlohmann::json::array(), rv = nlohmann::json::array();
            for (Eigen::Index b = 0; b < fit.correlation.cols(); ++b) {
                const bool known = fit.identified[std::size_t(a)] && fit.identified[std::size_t(b)];
                rc.push_back(known ? json_number(fit.correlation(a, b)) : nlohmann::json(nullptr));
                rv.push_back(known ? json_number(fit.covariance(a, b)) : nlohmann::json(nullptr));
            }
            cor.push_back(rc), cov.push_back(rv);
        }
        v["correlation"] = cor;
        v["covariance"] = cov;
        v["not_identified"] = fit.unidentified;
        v["chi2"] = json_number(fit.chi2);
        v["dof"] = fit.dof;
        v["chi2_per_dof"] = fit.dof > 0 ? json_number(fit.chi2 / fit.dof) : nlohmann::json(nullptr);
        v["fit_points"] = fit.points;
        nlohmann::json quadratic = nlohmann::json::array();
        for (std::size_t j = 0; j < spec.parameters.size() && j < fit.quadratic.size(); ++j)
            if (fit.quadratic[j]) quadratic.push_back(spec.parameters[j].key);
        v["surface"] = {{"quadratic_in", quadratic},
                        {"linear_lack_of_fit_chi2", json_number(fit.linear_chi2)},
                        {"linear_lack_of_fit_dof", fit.linear_dof}};
    }
}

// The screen's sensitivities: each parameter's slope of each target.
void screen_values(const CalibrationReportInput& in, nlohmann::json& v) {
    const CalibrationSpec& spec = *in.spec;
    const ResponseSurfaceSearch& s = *in.search;
    if (s.screened()) {
        const auto& sens = s.sensitivity();
        nlohmann::json sc = nlohmann::json::array();
        for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
            nlohmann::json per = {{"key", spec.parameters[j].key},
                                  {"moves_a_target", bool(sens.moves[j])},
                                  {"slopes", nlohmann::json::array()}};
            for (std::size_t t = 0; t < spec.targets.size(); ++t)
                per["slopes"].push_back({{"target", t},
                                         {"per_unit", json_number(sens.slope(Eigen::Index(t), Eigen::Index(j)))},
                                         {"err", json_number(sens.slope_err(Eigen::Index(t), Eigen::Index(j)))}});
            sc.push_back(per);
        }
        v["screen"] = sc;
    }
}

// Each target, its prediction and (after a verifying run) its measurement at the calibration.
void target_values(const CalibrationReportInput& in, nlohmann::json& v) {
    const CalibrationSpec& spec = *in.spec;
    const ResponseSurfaceSearch& s = *in.search;
    const auto& fit = s.fit();
    const Evaluation* ver = verified(s);
    v["targets"] = nlohmann::json::array();
    double chi2_measured = 0;
    int n_measured = 0;
    for (std::size_t t = 0; t < spec.targets.size(); ++t) {
        const auto& target = spec.targets[t];
        nlohmann::json e = {{"quantity", target.quantity->name},
                            {"at", target.at},
                            {"value", target.measured.value},
                            {"error", target.measured.error},
                            {"origin", target.origin}};
        if (s.has_fit()) {
            e["predicted"] = json_number(fit.predicted[t]);
            e["predicted_err"] = json_number(fit.predicted_err[t]);
            e["pull"] = json_number(fit.pull[t]);
        }
        if (ver && ver->values[t].ok()) {
            const Measured& m = ver->values[t];
            const double pull = (target.measured.value - m.value) / std::hypot(target.measured.error, m.error);
            e["measured_at_calibration"] = {{"value", m.value}, {"err", m.error}, {"residual_sigma", pull}};
            chi2_measured += pull * pull;
            ++n_measured;
        }
        v["targets"].push_back(e);
    }
    if (n_measured) {
        v["chi2_measured_at_calibration"] = chi2_measured, v["targets_measured_at_calibration"] = n_measured;
        const std::string warning =
            verification_warning(chi2_measured, n_measured, s.has_fit() ? fit.chi2 : NAN, s.has_fit() ? fit.dof : 0);
        if (!warning.empty()) v["verification_warning"] = warning;
    }
}

// Each evaluation, its points and its cost; the calibration's cost.
void evaluation_values(const CalibrationReportInput& in, nlohmann::json& v) {
    const ResponseSurfaceSearch& s = *in.search;
    v["evaluations"] = nlohmann::json::array();
    double core_s = 0;
    std::size_t runs = 0, cached = 0;
    for (std::size_t k = 0; k < s.history().size(); ++k) {
        const Evaluation& e = s.history()[k];
        nlohmann::json values = nlohmann::json::array();
        for (const auto& m : e.values)
            values.push_back({{"value", json_number(m.value)}, {"err", json_number(m.error)}});
        nlohmann::json row = {{"index", k},       {"stage", e.stage},
                              {"theta", e.theta}, {"objective_chi2", json_number(s.objective(e))},
                              {"values", values}, {"core_s", e.cost_core_s}};
        if (k < in.outcome->records.size()) {
            const auto& r = in.outcome->records[k];
            row["points"] = r.point_keys;
            row["status"] = r.status;
            row["models"] = r.models;
            row["not_dynamic_regimes"] = r.not_dynamic;
            runs += r.point_keys.size();
            cached += r.from_cache;
        }
        core_s += e.cost_core_s;
        v["evaluations"].push_back(row);
    }
    v["cost"] = {
        {"core_hours_measured", core_s / 3600}, {"evaluations", s.history().size()},   {"point_runs", runs},
        {"from_cache_this_session", cached},    {"session_wall_s", in.session_wall_s}, {"cache", in.cache_dir}};
}

}  // namespace

nlohmann::json calibration_values(const CalibrationReportInput& in) {
    const CalibrationSpec& spec = *in.spec;
    const ResponseSurfaceSearch& s = *in.search;
    nlohmann::json v;
    v["name"] = spec.name;
    v["source"] = spec.source;
    v["repose_version"] = REPOSE_VERSION;
    v["git_revision"] = REPOSE_GIT_REVISION;
    v["results_revision"] = in.results_revision;
    if (in.results_revision != REPOSE_RESULTS_REVISION)
        v["adopted_by_results_revision"] = REPOSE_RESULTS_REVISION;  // --adopt-revision: this build continued it
    v["status"] = search_state_name(s.state());
    v["reason"] = s.reason();
    v["method"] =
        "sequential response surface: star screen, local linear fit per target (pure quadratic terms where the linear "
        "one lacks fit), Gauss-Newton on chi2 in the identified directions, verify (a new star at half the step where "
        "the verifying run misses)";
    v["restarts"] = s.restarts();
    v["preset"] = spec.preset.empty() ? nlohmann::json(nullptr) : nlohmann::json(spec.preset);
    parameter_values(in, v);
    fit_values(in, v);
    screen_values(in, v);
    target_values(in, v);
    evaluation_values(in, v);
    return v;
}

nlohmann::json write_calibration_report(const CalibrationReportInput& in, const std::string& dir) {
    namespace fs = std::filesystem;
    const CalibrationSpec& spec = *in.spec;
    const ResponseSurfaceSearch& s = *in.search;
    const auto& fit = s.fit();
    const Evaluation* ver = verified(s);
    const nlohmann::json values = calibration_values(in);
    fs::create_directories(dir + "/figures");
    const std::size_t P = spec.parameters.size(), M = spec.targets.size();

    // ---- charts
    std::vector<std::pair<std::string, std::string>> charts;  // (id, caption)
    OffscreenCanvas canvas(in.chart_width_px, in.chart_height_px);
    auto draw = [&](const ChartSpec& c, const std::string& id, const std::string& caption) {
        write_png(render_chart(canvas, c, dir + "/figures/" + id + ".svg", dir + "/figures/" + id + ".pdf"),
                  dir + "/figures/" + id + ".png");
        charts.emplace_back(id, caption);
    };
    if (s.screened()) {
        ChartSpec c;
        c.title = "Sensitivity screen: each target's change across the parameter's screen (2 steps)";
        c.x_title = "target (numbered as in the table)";
        c.y_title = "change of the target (its unit)";
        c.legend_left = true;
        for (std::size_t j = 0; j < P; ++j) {
            ChartSeries ser;
            ser.name = spec.parameters[j].name() + " +- " + fmt(s.sensitivity().step[j], "%.3g");
            ser.colour = colour(j);
            for (std::size_t t = 0; t < M; ++t) {
                const double w = 2 * s.sensitivity().step[j];
                ser.x.push_back(double(t + 1) + 0.12 * (double(j) - 0.5 * double(P - 1)));
                ser.y.push_back(s.sensitivity().slope(Eigen::Index(t), Eigen::Index(j)) * w);
                ser.err.push_back(s.sensitivity().slope_err(Eigen::Index(t), Eigen::Index(j)) * w);
            }
            c.series.push_back(ser);
        }
        ChartSeries zero;
        zero.line = true;
        zero.colour = {0.5, 0.5, 0.5};
        zero.width_px = 1;
        zero.x = {0.5, double(M) + 0.5};
        zero.y = {0, 0};
        c.series.push_back(zero);
        draw(c, "sensitivity",
             "How far each target moves across each parameter's screen (the star's two points), with 1-sigma bars");
    }
    if (!s.history().empty()) {
        ChartSpec c;
        c.title = "Objective against evaluation";
        c.x_title = "evaluation";
        c.y_title = "chi^2 / targets (the evaluation's own measurements)";
        ChartSeries ser;
        ser.name = "chi^2 per target";
        ser.colour = colour(0);
        for (std::size_t k = 0; k < s.history().size(); ++k)
            ser.x.push_back(double(k)), ser.y.push_back(s.objective(s.history()[k]) / double(M));
        c.series.push_back(ser);
        draw(c, "objective",
             "chi^2 per target of each evaluation against the targets, in the order they ran (screen, steps, verify)");
    }
    {
        const std::string axis = common_axis(spec);
        ChartSpec c;
        c.title = "Targets and the model";
        c.x_title = axis.empty() ? "target (numbered as in the table)" : axis;
        c.y_title = "value";
        c.legend_left = true;
        std::vector<std::string> quantities;
        for (const auto& t : spec.targets)
            if (std::find(quantities.begin(), quantities.end(), t.quantity->name) == quantities.end())
                quantities.push_back(t.quantity->name);
        std::size_t colour_index = 0;
        for (const auto& q : quantities) {
            ChartSeries target, start, calibrated;
            target.name = "target: " + q;
            target.diamond = true;
            target.colour = {0, 0, 0};
            start.name = "start: " + q;
            start.colour = colour(colour_index + 1);
            calibrated.name = (ver ? "calibrated (measured): " : "best estimate (predicted): ") + q;
            calibrated.colour = colour(colour_index);
            colour_index += 2;
            for (std::size_t t = 0; t < M; ++t) {
                if (spec.targets[t].quantity->name != q) continue;
                const double x = axis.empty() ? double(t + 1) : spec.targets[t].at.begin().value().get<double>();
                target.x.push_back(x), target.y.push_back(spec.targets[t].measured.value),
                    target.err.push_back(spec.targets[t].measured.error);
                if (!s.history().empty()) {
                    const Measured& m = s.history()[0].values[t];
                    start.x.push_back(x), start.y.push_back(m.value), start.err.push_back(m.error);
                }
                if (ver) {
                    calibrated.x.push_back(x), calibrated.y.push_back(ver->values[t].value),
                        calibrated.err.push_back(ver->values[t].error);
                } else if (s.has_fit()) {
                    calibrated.x.push_back(x), calibrated.y.push_back(fit.predicted[t]),
                        calibrated.err.push_back(fit.predicted_err[t]);
                }
            }
            for (auto* ser : {&target, &start, &calibrated})
                if (!ser->x.empty()) c.series.push_back(*ser);
        }
        c.legend_room = 0.5;
        draw(c, "targets",
             "The targets (diamonds, 1-sigma bars), the model at the start, and the model at the calibrated values");
    }
    // The 68 % joint region (delta chi^2 = 2.30) of the most correlated identified pair.
    std::string region_note;
    if (s.has_fit()) {
        int a = -1, b = -1;
        double best = -1;
        for (std::size_t i = 0; i < P; ++i)
            for (std::size_t j = i + 1; j < P; ++j)
                if (fit.identified[i] && fit.identified[j] &&
                    std::abs(fit.correlation(Eigen::Index(i), Eigen::Index(j))) > best)
                    best = std::abs(fit.correlation(Eigen::Index(i), Eigen::Index(j))), a = int(i), b = int(j);
        if (a >= 0) {
            Eigen::Matrix2d C;
            C << fit.covariance(a, a), fit.covariance(a, b), fit.covariance(b, a), fit.covariance(b, b);
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> e(C);
            ChartSpec c;
            c.title = "68 % confidence region: " + spec.parameters[std::size_t(a)].name() + " and " +
                      spec.parameters[std::size_t(b)].name() + " (correlation " + fmt(fit.correlation(a, b), "%.2f") +
                      ")";
            c.x_title = spec.parameters[std::size_t(a)].name();
            c.y_title = spec.parameters[std::size_t(b)].name();
            ChartSeries ring, centre, evaluated;
            ring.name = "delta chi^2 = 2.30";
            ring.line = true;
            ring.colour = colour(0);
            const double k = std::sqrt(2.30);
            for (int n = 0; n <= 120; ++n) {
                const double phi = 2 * kPi * n / 120;
                const Eigen::Vector2d d =
                    e.eigenvectors() *
                    Eigen::Vector2d(k * std::sqrt(std::max(0.0, e.eigenvalues()(0))) * std::cos(phi),
                                    k * std::sqrt(std::max(0.0, e.eigenvalues()(1))) * std::sin(phi));
                ring.x.push_back(fit.theta[std::size_t(a)] + d(0));
                ring.y.push_back(fit.theta[std::size_t(b)] + d(1));
            }
            centre.name = "calibrated";
            centre.colour = colour(1);
            centre.x = {fit.theta[std::size_t(a)]};
            centre.y = {fit.theta[std::size_t(b)]};
            evaluated.name = "evaluations";
            evaluated.colour = {0.55, 0.55, 0.55};
            evaluated.diamond = true;
            for (const auto& ev : s.history()) {
                // Only those near the region, or the chart's scale hides it.
                const double dx = (ev.theta[std::size_t(a)] - fit.theta[std::size_t(a)]) / std::sqrt(C(0, 0));
                const double dy = (ev.theta[std::size_t(b)] - fit.theta[std::size_t(b)]) / std::sqrt(C(1, 1));
                if (std::abs(dx) < 6 && std::abs(dy) < 6)
                    evaluated.x.push_back(ev.theta[std::size_t(a)]), evaluated.y.push_back(ev.theta[std::size_t(b)]);
            }
            c.series = {ring, centre};
            if (!evaluated.x.empty()) c.series.push_back(evaluated);
            draw(c, "confidence",
                 "The joint 68 % region of the two most correlated identified parameters (and the evaluations within 6 "
                 "sigma of it)");
        } else {
            region_note = "No 2-D confidence region: fewer than two parameters are identified.";
        }
    }

    // ---- the document
    ReportDocument doc;
    doc.title = "repose calibration: " + spec.name;
    doc.provenance = std::string("repose ") + REPOSE_VERSION + ", git " + REPOSE_GIT_REVISION + ", results revision " +
                     in.results_revision +
                     (in.results_revision != REPOSE_RESULTS_REVISION
                          ? std::string(" (adopted by this build, results revision ") + REPOSE_RESULTS_REVISION + ")"
                          : std::string()) +
                     ", " + utc_now() + (spec.source.empty() ? "" : ", from " + spec.source);
    auto& summary = doc.section("Result");
    summary.paragraph(std::string("Status: ") + search_state_name(s.state()) + " (" + s.reason() + "). " +
                      std::to_string(s.history().size()) + " evaluations of " + std::to_string(spec.groups.size()) +
                      " condition(s) each, " + fmt(values["cost"]["core_hours_measured"].get<double>(), "%.3g") +
                      " core-hours measured from the runs' own records" +
                      (spec.preset.empty() ? "" : ", at preset " + spec.preset) + ".");
    if (s.has_fit()) {
        DocTable t{{"parameter", "calibrated", "start", "bounds", "identified"}, {}};
        for (std::size_t j = 0; j < P; ++j) {
            const auto& p = spec.parameters[j];
            std::string value =
                fit.identified[j] ? pm(fit.theta[j], fit.err[j]) : fmt(fit.theta[j]) + " (not determined)";
            if (p.log10_scale)
                value += " (" + p.key + " = " + fmt(p.scene_value(fit.theta[j]), "%.4g") +
                         (fit.identified[j] && std::isfinite(fit.err[j])
                              ? ", 1 sigma " + fmt(p.scene_value(fit.theta[j] - fit.err[j]), "%.3g") + "-" +
                                    fmt(p.scene_value(fit.theta[j] + fit.err[j]), "%.3g")
                              : std::string()) +
                         ")";
            t.rows.push_back({p.name(), value, fmt(p.start), "[" + fmt(p.min) + ", " + fmt(p.max) + "]",
                              fit.identified[j]
                                  ? (fit.theta[j] <= p.min || fit.theta[j] >= p.max ? "yes, at a bound" : "yes")
                                  : "no"});
        }
        summary.table(t);
        if (fit.dof > 0)
            summary.paragraph(
                "chi^2 = " + fmt(fit.chi2, "%.3g") + " for " + std::to_string(fit.dof) +
                " degrees of freedom (chi^2/dof = " + fmt(fit.chi2 / fit.dof, "%.3g") +
                "), on the response surface at the calibrated values; " +
                (values.contains("chi2_measured_at_calibration")
                     ? "the verifying run's own measurements give chi^2 = " +
                           fmt(values["chi2_measured_at_calibration"].get<double>(), "%.3g") + " over " +
                           std::to_string(values["targets_measured_at_calibration"].get<int>()) + " targets."
                     : "the calibrated values were not run (the search did not reach its verification)."));
        std::vector<std::string> open;
        if (values.contains("verification_warning"))
            open.push_back("**Warning:** " + values["verification_warning"].get<std::string>());
        for (const auto& u : fit.unidentified) open.push_back("Not identified by these targets: " + u);
        if (!values["surface"]["quadratic_in"].empty()) {
            std::string keys;
            for (const auto& k : values["surface"]["quadratic_in"])
                keys += (keys.empty() ? "" : ", ") + k.get<std::string>();
            open.push_back("The response surface is quadratic in " + keys + ": the linear one missed its " +
                           std::to_string(fit.points) + " points by chi^2 = " + fmt(fit.linear_chi2, "%.3g") + " for " +
                           std::to_string(fit.linear_dof) + " degrees of freedom.");
        }
        if (s.restarts())
            open.push_back(std::to_string(s.restarts()) +
                           " verifying run(s) missed the targets, and the search started a new star at half the step "
                           "around the best point measured so far each time.");
        summary.bullets(open);
        if (P > 1) {
            DocTable cor{{"correlation"}, {}};
            for (const auto& p : spec.parameters) cor.columns.push_back(p.name());
            for (std::size_t a = 0; a < P; ++a) {
                std::vector<std::string> row{spec.parameters[a].name()};
                for (std::size_t b = 0; b < P; ++b)
                    row.push_back(fit.identified[a] && fit.identified[b]
                                      ? fmt(fit.correlation(Eigen::Index(a), Eigen::Index(b)), "%.2f")
                                      : "-");
                cor.rows.push_back(row);
            }
            summary.table(cor);
        }
        if (!region_note.empty()) summary.paragraph(region_note);
    } else {
        summary.paragraph("No response surface could be fitted: no calibrated values.");
    }
    auto& targets = doc.section("Targets");
    {
        DocTable t{{"#", "quantity", "at", "target", "calibrated (measured)", "residual (sigma)", "response surface",
                    "pull (sigma)", "from"},
                   {}};
        for (std::size_t k = 0; k < M; ++k) {
            const auto& target = spec.targets[k];
            const auto& row = values["targets"][k];
            const bool m = row.contains("measured_at_calibration");
            t.rows.push_back({std::to_string(k + 1), target.quantity->name, at_text(target.at),
                              pm(target.measured.value, target.measured.error),
                              m ? pm(number_at(row, {"measured_at_calibration", "value"}),
                                     number_at(row, {"measured_at_calibration", "err"}))
                                : "-",
                              m ? fmt(number_at(row, {"measured_at_calibration", "residual_sigma"}), "%+.2f") : "-",
                              s.has_fit() ? pm(fit.predicted[k], fit.predicted_err[k]) : "-",
                              s.has_fit() ? fmt(fit.pull[k], "%+.2f") : "-", target.origin});
        }
        targets.table(t);
        targets.paragraph(
            "Residual: (target - the verifying run's value) / the combined error; pull: the same against the fitted "
            "response surface.");
    }
    if (s.screened()) {
        auto& screen = doc.section("Sensitivity screen (at the start)");
        DocTable t{{"target"}, {}};
        for (const auto& p : spec.parameters) t.columns.push_back("d/d " + p.name());
        for (std::size_t k = 0; k < M; ++k) {
            std::vector<std::string> row{std::to_string(k + 1) + ": " + spec.targets[k].quantity->name + " at " +
                                         at_text(spec.targets[k].at)};
            for (std::size_t j = 0; j < P; ++j)
                row.push_back(pm(s.sensitivity().slope(Eigen::Index(k), Eigen::Index(j)),
                                 s.sensitivity().slope_err(Eigen::Index(k), Eigen::Index(j)), "%.3g"));
            t.rows.push_back(row);
        }
        screen.table(t);
        std::vector<std::string> idle;
        for (std::size_t j = 0; j < P; ++j)
            if (!s.sensitivity().moves[j])
                idle.push_back(spec.parameters[j].name() + " moves no target by 2 sigma across its screen step of ±" +
                               fmt(s.sensitivity().step[j], "%.3g") +
                               ": these targets cannot determine it at this resolution");
        screen.bullets(idle);
    }
    auto& figures = doc.section("Figures");
    for (const auto& [id, caption] : charts)
        figures.figure(caption, "figures/" + id + ".png", "figures/" + id + ".svg", "figures/" + id + ".pdf");
    auto& evals = doc.section("Evaluations");
    {
        DocTable t{{"#", "stage"}, {}};
        for (const auto& p : spec.parameters) t.columns.push_back(p.name());
        t.columns.insert(t.columns.end(), {"chi^2", "core-s", "runs"});
        for (std::size_t k = 0; k < s.history().size(); ++k) {
            const Evaluation& e = s.history()[k];
            std::vector<std::string> row{std::to_string(k), e.stage};
            for (double v : e.theta) row.push_back(fmt(v));
            row.push_back(fmt(s.objective(e), "%.3g"));
            row.push_back(fmt(e.cost_core_s, "%.0f"));
            std::string status;
            if (k < in.outcome->records.size())
                for (std::size_t g = 0; g < in.outcome->records[k].status.size(); ++g) {
                    const auto& r = in.outcome->records[k];
                    status += (status.empty() ? "" : "; ") + r.models[g] + " " + r.status[g];
                    if (g < r.not_dynamic.size() && !r.not_dynamic[g].empty())
                        status += " (regime " + r.not_dynamic[g] + ": not a dynamic angle of repose)";
                }
            row.push_back(status);
            t.rows.push_back(row);
        }
        evals.table(t);
        std::string cautioned;
        for (std::size_t k = 0; k < in.outcome->records.size(); ++k)
            for (const auto& regime : in.outcome->records[k].not_dynamic)
                if (!regime.empty()) {
                    cautioned += (cautioned.empty() ? "" : ", ") + std::to_string(k) + " (" + regime + ")";
                    break;
                }
        if (!cautioned.empty())
            evals.paragraph("**Caution:** in evaluations " + cautioned +
                            " a run's angle is not a dynamic angle of repose (docs/measuring.md: for example a bed "
                            "that slips on the wall); the search used its numbers all the same. Keep the parameters' "
                            "ranges where the regime holds, or read those evaluations with care.");
        evals.paragraph("Each evaluation runs one point per condition group; its runs are cached in " + in.cache_dir +
                        " by resolved scene, so a rerun of the same command replays them without running anything.");
    }
    auto& method = doc.section("Method");
    method.paragraph(
        "A sequential response surface (docs/calibration.md): a star screen around the start (each parameter +- its "
        "step), a linear "
        "response per target fitted by weighted least squares to the evaluations around the current centre, a "
        "Gauss-Newton step on chi^2 "
        "through the eigenvectors of the Fisher matrix (a direction the targets do not pin to within half the box, or "
        "along which no "
        "target responds beyond the slopes' own noise, is left where it is and reported as not identified), a new star "
        "wherever a step "
        "goes more than half a star width, and the end when a new estimate lies within the previous one's 1-sigma "
        "ellipsoid and within half a star width of its star's centre; the "
        "estimate is then run once to be measured. Where the linear surface misses its own points by more than their "
        "errors allow (chi^2 > dof + 3 sqrt(2 dof)), it gets a u_j^2 term in each parameter sampled at three levels "
        "or more. The verifying run is checked against the targets and against the surface's prediction, each with "
        "chi^2 over its n values at most n + 4 sqrt(2 n): on the targets, converged; off them but on the surface, "
        "converged with the targets missed (no values of these parameters fit them better); off the surface, the "
        "search starts a new star at half the step around the best point measured (as often as the file's "
        "search.restarts allows) and otherwise ends as not verified. Uncertainties: the targets' errors and the "
        "surface's own through the Fisher matrix, plus the slopes' errors acting on the residuals.");

    // The result as a material a scene can name: copy it to data/materials/NAME.json.
    {
        const nlohmann::json resolved = scene_to_json(parse_scene(calibrated_scene(in)));
        nlohmann::json material = {
            {"name", spec.name + "_calibrated"},
            {"summary", "calibrated by repose calibrate (" + spec.name + ", " + search_state_name(s.state()) + ")"},
            {"source", spec.source},
            {"grains",
             {{"diameter_m", resolved["grains"]["diameter_m"]},
              {"density_kg_m3", resolved["grains"]["density_kg_m3"]}}},
            {"contact", resolved["contact"]}};
        nlohmann::json cal = nlohmann::json::array();
        for (const auto& p : values["parameters"]) cal.push_back(p);
        material["calibration"] = {
            {"status", values["status"]}, {"parameters", cal}, {"git_revision", REPOSE_GIT_REVISION}};
        write_file_atomic(dir + "/calibrated_material.json", material.dump(2) + "\n");
    }
    write_file_atomic(dir + "/calibration.json", values.dump(2) + "\n");
    write_file_atomic(dir + "/calibrated_scene.json", calibrated_scene(in).dump(2) + "\n");
    write_file_atomic(dir + "/report.md", to_markdown(doc));
    write_file_atomic(dir + "/report.html", to_html(doc));
    return values;
}

}  // namespace repose
