#include "report_writer.hpp"

#include "report/report_document.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <sstream>

#include "io/atomic_file.hpp"
#include "results/json_numbers.hpp"
#include "report/measured_presets.hpp"
#include "study/plan_runs.hpp"
#include "results/run_result.hpp"
#include "version.hpp"

namespace repose {

namespace {

std::string fmt(double v, const char* f = "%.3g") { return number_text(v, f); }

std::string pm(double v, double e, const char* f = "%.2f") { return plus_minus_text(v, e, f); }

// One row per point of what the report's tables show.
struct Row {
    std::string label, status;
    double endcap, endcap_err, middle, middle_err, dtheta, dtheta_err, zeta_cm, zeta_err_cm, inf, inf_err;
    double wall_speed, wall_speed_err;
    std::string regime;
    double particles, steps, wall_s, core_s, k_n, dt_over_tc, transient_rev, measure_rev, slice_mm, length_cm;
    std::string boundary;
    std::string transient_ended, measure_ended;  // an accuracy-driven point's reasons; "" at fixed lengths
    double target_error_deg;
    bool cached, shared_bed;
};

// From the point's entry in values.json, so that the tables show exactly what values.json
// holds; only the status, the wall time and the core time come from the outcome.
Row row_of(const nlohmann::json& v, const PointOutcome& o) {
    Row w{};
    w.label = v["label"].get<std::string>();
    w.status = o.ok        ? (o.cached ? "ok (cached)" : "ok")
               : o.pending ? "not finished: " + o.message
                           : "FAILED: " + o.message;
    w.endcap = number_at(v, {"theta_endcap_deg", "value"}), w.endcap_err = number_at(v, {"theta_endcap_deg", "err"});
    w.middle = number_at(v, {"theta_middle_deg", "value"}), w.middle_err = number_at(v, {"theta_middle_deg", "err"});
    w.dtheta = number_at(v, {"fit", "delta_theta_deg"}), w.dtheta_err = number_at(v, {"fit", "delta_theta_err_deg"});
    w.zeta_cm = 100 * number_at(v, {"fit", "zeta_m"}), w.zeta_err_cm = 100 * number_at(v, {"fit", "zeta_err_m"});
    w.inf = number_at(v, {"fit", "theta_inf_deg"}), w.inf_err = number_at(v, {"fit", "theta_inf_err_deg"});
    w.regime = v.contains("regime") && v["regime"].is_string() ? v["regime"].get<std::string>() : "-";
    w.wall_speed = number_at(v, {"wall_speed_ratio", "value"});
    w.wall_speed_err = number_at(v, {"wall_speed_ratio", "err"});
    w.particles = number_at(v, {"particles"});
    w.steps = number_at(v, {"steps"});
    w.wall_s = o.wall_s;
    w.core_s = result_core_s(o.result);
    const nlohmann::json& st = v["settings"];
    w.k_n = number_at(st, {"stiffness_n_m"});
    w.dt_over_tc = number_at(st, {"dt_over_contact_time"});
    w.transient_rev = number_at(st, {"transient_rev"});
    w.measure_rev = number_at(st, {"measure_rev"});
    w.transient_ended = st.value("transient_ended", "");
    w.measure_ended = st.value("measure_ended", "");
    w.target_error_deg = number_at(st, {"target_error_deg"});
    w.slice_mm = 1000 * number_at(st, {"slice_width_m"});
    w.length_cm = 100 * number_at(st, {"length_m"});
    w.boundary = st["axial_boundary"].get<std::string>();
    if (w.boundary == "mirror") w.boundary = "mirror (half drum)";
    w.cached = o.cached;
    w.shared_bed = v["shared_bed"].get<bool>();
    return w;
}

std::string now_utc() { return utc_now(); }

// A figure's own table (rows of one object each): the columns in the order of first use.
std::vector<std::string> table_columns(const nlohmann::json& rows) {
    std::vector<std::string> cols;
    for (const auto& row : rows)
        for (auto it = row.begin(); it != row.end(); ++it)
            if (std::find(cols.begin(), cols.end(), it.key()) == cols.end()) cols.push_back(it.key());
    return cols;
}

std::string cell_text(const nlohmann::json& v) {
    if (v.is_null()) return "-";
    if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
    if (v.is_number()) return fmt(v.get<double>(), "%.4g");
    if (v.is_string()) return v.get<std::string>();
    return v.dump();
}

std::string fit_params_text(const nlohmann::json& fit) {
    // A degenerate fit's parameters trade off against each other: numbers that mean nothing
    // are not shown (values.json keeps them, marked).
    if (fit.value("degenerate", false)) return "degenerate: no meaningful parameters (see the notes)";
    std::string s;
    for (auto it = fit["params"].begin(); it != fit["params"].end(); ++it) {
        const double v = it.value()["value"].is_number() ? it.value()["value"].get<double>() : NAN;
        const double e = it.value()["err"].is_number() ? it.value()["err"].get<double>() : NAN;
        s += (s.empty() ? "" : ", ") + it.key() + " = " + measured_text(v, e);
    }
    if (fit.value("poor_fit", false))
        s += " (poor: the model does not describe the points, p = " + fmt(fit.value("p_value", NAN), "%.2g") + ")";
    return s;
}

// A figure's point-by-point comparison with one paper series: its caption and rows.
struct ComparisonText {
    std::string caption;
    std::vector<std::string> columns;
    std::vector<std::vector<std::string>> rows;
};

ComparisonText comparison_text(const nlohmann::json& c, const std::string& x_title) {
    ComparisonText t;
    const double chi2 = number_at(c, {"chi2"}), n = number_at(c, {"n"}), unmatched = number_at(c, {"paper_unmatched"});
    t.caption = c["series"].get<std::string>() + " against " + c["paper"].get<std::string>() +
                ": chi^2 = " + fmt(chi2, "%.3g") + " over " + fmt(n, "%.0f") + " points";
    if (unmatched > 0)
        t.caption += fmt(unmatched, "; %.0f paper points have no repose point within ") +
                     fmt(100 * number_at(c, {"x_tolerance_relative"}), "%g %% in x");
    t.columns = {x_title, "paper", "repose", "repose - paper", "sigma"};
    for (const auto& r : c["rows"]) {
        const double x = number_at(r, {"x"}), xp = number_at(r, {"x_paper"});
        std::string xs = fmt(x, "%.4g");
        if (std::abs(x - xp) > 1e-9 * std::abs(xp)) xs += " (paper " + fmt(xp, "%.4g") + ")";
        t.rows.push_back({xs, measured_text(number_at(r, {"paper"}), number_at(r, {"paper_err"})),
                          measured_text(number_at(r, {"repose"}), number_at(r, {"repose_err"})),
                          fmt(number_at(r, {"difference"}), "%+.3g"), fmt(number_at(r, {"sigma"}), "%+.2f")});
    }
    return t;
}

// Every tradeoff figure of the set side by side, one quantity a column: a row per entry in
// the order the figures list them (the references last), its cost, and its error against the
// reference +- the combined bar, * on that quantity's Pareto front; a reference row shows its
// own values. So a study's table comes out of the report, not by hand. Empty without
// tradeoff figures.
struct SummaryTable {
    std::vector<std::string> columns;
    std::vector<std::vector<std::string>> rows;
};

const char* quantity_header(const std::string& q) {
    if (q == "theta_middle") return "Theta_middle (deg)";
    if (q == "theta_endcap") return "Theta_endcap (deg)";
    if (q == "delta_theta") return "dTheta (deg)";
    return "zeta (cm)";
}

SummaryTable tradeoff_summary(const ReportInput& in, const std::vector<Row>& points) {
    SummaryTable t;
    std::vector<std::size_t> figures;
    for (std::size_t k = 0; k < in.figures.size() && k < in.set->figures.size(); ++k)
        if (in.set->figures[k].kind->tabulates) figures.push_back(k);
    if (figures.empty()) return t;
    t.columns = {"entry", "cost (1e9 particle-steps)", "cost (x reference)", "wall (s per run)"};
    const std::size_t first = t.columns.size();
    for (std::size_t k : figures) {
        std::string header = quantity_header(in.set->figures[k].quantity);
        if (std::find(t.columns.begin(), t.columns.end(), header) != t.columns.end())
            header += " [" + in.figures[k].id + "]";
        t.columns.push_back(header);
    }
    std::vector<std::string> order, references;
    std::map<std::string, std::vector<std::string>> cells;
    for (std::size_t c = 0; c < figures.size(); ++c) {
        for (const auto& row : in.figures[figures[c]].table) {
            const std::string point = row.value("point", std::string("?"));
            const bool reference = row.value("reference", false);
            // The reference may also be one of the set's points: its row is kept apart.
            const std::string label = reference ? "reference: " + point : point;
            auto [it, fresh] = cells.try_emplace(label, std::vector<std::string>(t.columns.size(), "-"));
            std::vector<std::string>& cell = it->second;
            if (fresh) {
                (reference ? references : order).push_back(label);
                cell[0] = label;
                for (const Row& w : points)
                    if (w.label == point) cell[3] = fmt(w.wall_s, "%.0f");
                if (row.contains("sweep"))
                    cell[3] = fmt(sweep_mean_wall_s(in, row["sweep"]), "%.0f");  // a mean over seeds
            }
            const double steps = number_at(row, {"particle_steps"}), cost = number_at(row, {"relative_cost"});
            if (std::isfinite(steps)) cell[1] = fmt(steps / 1e9, "%.3g");
            if (std::isfinite(cost)) cell[2] = fmt(cost, "%.3g");
            if (reference)
                cell[first + c] = pm(number_at(row, {"value"}), number_at(row, {"err"})) + " (value)";
            else if (std::isfinite(number_at(row, {"error_vs_reference"})))
                cell[first + c] = pm(number_at(row, {"error_vs_reference"}), number_at(row, {"error_err"})) +
                                  (row.value("pareto", nlohmann::json(false)) == true ? " *" : "");
            const double runs = number_at(row, {"runs"}), measured = number_at(row, {"measured_runs"});
            if (cell[first + c] != "-" && measured < runs)
                cell[first + c] += fmt(measured, " (%.0f") + fmt(runs, " of %.0f runs)");
        }
    }
    order.insert(order.end(), references.begin(), references.end());
    for (const auto& label : order) t.rows.push_back(cells[label]);
    return t;
}

}  // namespace

nlohmann::json report_values(const ReportInput& in) {
    const Plan& plan = *in.plan;
    nlohmann::json points = nlohmann::json::array(), cost_points = nlohmann::json::array(),
                   cost_beds = nlohmann::json::array();
    for (std::size_t i = 0; i < plan.points.size(); ++i) {
        const PointOutcome& o = in.points[i];
        points.push_back(point_values(plan.points[i], o));
        const RunResult& r = o.result;
        cost_points.push_back({{"key", plan.points[i].key},
                               {"label", plan.points[i].label},
                               {"cached", o.cached},
                               {"wall_seconds", o.wall_s},
                               {"core_seconds", json_number(result_core_s(r))},
                               {"particles", json_number(r.particles_number())},
                               {"steps", json_number(r.steps_number())},
                               {"particle_steps_per_second", json_number(r.cost.particle_steps_per_second)},
                               {"run_wall_seconds", phase_seconds_json(r.cost.wall_seconds)}});
    }
    for (std::size_t b = 0; b < plan.beds.size(); ++b)
        cost_beds.push_back({{"key", plan.beds[b].key},
                             {"cached", in.beds[b].cached},
                             {"ok", in.beds[b].ok},
                             {"not_needed", in.beds[b].not_needed},
                             {"wall_seconds", in.beds[b].wall_s}});
    nlohmann::json shortcuts = nlohmann::json::array();
    for (const auto& b : in.shortcuts) shortcuts.push_back(shortcut_json(b));
    nlohmann::json repeats = nlohmann::json::array();
    for (const auto& r : in.repeats) repeats.push_back(repeat_json(r));
    nlohmann::json figures = nlohmann::json::array();
    for (std::size_t k = 0; k < in.figures.size(); ++k) {
        const FigureData& f = in.figures[k];
        nlohmann::json series = nlohmann::json::array();
        for (const auto& s : f.series) {
            nlohmann::json x = nlohmann::json::array(), y = nlohmann::json::array(), e = nlohmann::json::array();
            for (double v : s.x) x.push_back(json_number(v));
            for (double v : s.y) y.push_back(json_number(v));
            for (double v : s.err) e.push_back(json_number(v));
            series.push_back({{"name", s.name}, {"role", s.role}, {"x", x}, {"y", y}, {"err", e}});
        }
        nlohmann::json images = nlohmann::json::array();
        for (const auto& im : in.files[k].images) images.push_back({{"caption", im.first}, {"file", im.second}});
        figures.push_back({{"id", f.id},
                           {"kind", f.kind},
                           {"title", f.title},
                           {"x_title", f.x_title},
                           {"y_title", f.y_title},
                           {"points", f.points},
                           {"points_failed", f.points_failed},
                           {"points_pending", f.points_pending},
                           {"empty", f.empty},
                           {"notes", f.notes},
                           {"fits", f.fits},
                           {"table", f.table},
                           {"comparisons", f.comparisons},
                           {"fit_comparisons", f.fit_comparisons},
                           {"series", series},
                           {"files", in.files[k].charts},
                           {"images", images}});
    }
    return {{"format", "repose figure-set values"},
            {"figure_set", in.set->name},
            {"repose_version", REPOSE_VERSION},
            {"git_revision", REPOSE_GIT_REVISION},
            {"results_revision", results_revision_of(in)},
            {"warnings", in.warnings},
            // A report --so-far: drawn from the finished runs while others are not done.
            {"partial", in.so_far},
            {"points_pending", pending_points(in)},
            {"points", points},
            {"shortcuts", shortcuts},
            {"repeats", repeats},
            {"figures", figures},
            {"cost",
             {{"session_wall_seconds", in.session_wall_s},
              {"ranks", in.ranks},
              {"jobs_per_rank", in.jobs},
              {"points", cost_points},
              {"beds", cost_beds}}}};
}

void write_report(const ReportInput& in, const std::string& dir) {
    const Plan& plan = *in.plan;
    const nlohmann::json values = report_values(in);
    std::vector<Row> rows;
    std::size_t failed = 0, cached = 0;
    const std::size_t pending = pending_points(in);
    for (std::size_t i = 0; i < plan.points.size(); ++i) {
        rows.push_back(row_of(values["points"][i], in.points[i]));
        failed += !in.points[i].ok && !in.points[i].pending;
        cached += in.points[i].cached;
    }
    const std::string title = "repose figure set: " + in.set->name + (in.so_far ? " (so far)" : "");
    char summary[512];
    std::snprintf(summary, sizeof summary,
                  "%zu points (%zu from the cache, %zu failed%s), %zu shared settled beds; %d rank(s) x %d runs at "
                  "once; %.0f s of wall time in this call",
                  plan.points.size(), cached, failed,
                  in.so_far ? (", " + std::to_string(pending) + " not finished yet").c_str() : "", plan.beds.size(),
                  in.ranks, in.jobs, in.session_wall_s);
    const std::string provenance = std::string("repose ") + REPOSE_VERSION + ", git " + REPOSE_GIT_REVISION + ", " +
                                   now_utc() + (in.set->source.empty() ? std::string() : ", from " + in.set->source) +
                                   (results_revision_of(in) != REPOSE_RESULTS_REVISION
                                        ? ", drawing the runs of results revision " + results_revision_of(in) +
                                              " (this build's is " + REPOSE_RESULTS_REVISION + ")"
                                        : std::string());

    ReportDocument doc;
    doc.title = title;
    doc.provenance = provenance;
    DocSection& top = doc.section("");
    top.paragraph(summary);
    if (in.so_far) {
        char partial[512];
        std::snprintf(partial, sizeof partial,
                      "A report of the runs finished so far (--so-far): %zu of %zu points have not finished and are "
                      "not drawn; the fits and the comparisons with the paper use the finished points only. The "
                      "complete report is written beside this directory when every run is done.",
                      pending, plan.points.size());
        top.paragraph(partial, true);
    }
    if (!in.warnings.empty()) doc.section("Warnings").bullets(in.warnings, true);
    const SummaryTable summary_table = tradeoff_summary(in, rows);
    if (!summary_table.rows.empty())
        doc.section("Speed against accuracy: every quantity")
            .paragraph(
                "Errors are |value - reference| ± the combined error bar; * marks that quantity's Pareto front; a "
                "reference row shows its own values.")
            .table({summary_table.columns, summary_table.rows});
    if (!in.shortcuts.empty()) {
        // A bias as it is quoted, with the caution of an angle that is not a dynamic angle of
        // repose beside it.
        auto bias_text = [](const std::string& state, double bias, double err, const std::string& unit,
                            const std::string& caution) {
            if (state != "measured") return state;
            return measured_text(bias, err, true) + " " + unit + (caution.empty() ? "" : " (" + caution + ")");
        };
        DocTable t{{"shortcut", "quantity", "with it", "without it", "bias", "sigma", "points that take it"}, {}};
        for (const auto& b : in.shortcuts) {
            auto value = [&](double v, double e, const std::string& label) {
                return std::isfinite(v) ? measured_text(v, e) + " " + b.unit + " (" + label + ")" : label;
            };
            t.rows.push_back({b.name, b.quantity, value(b.shortcut, b.shortcut_err, b.shortcut_label),
                              value(b.reference, b.reference_err, b.reference_label),
                              bias_text(b.state, b.bias, b.bias_err, b.unit, b.caution), fmt(b.sigma, "%+.2g"),
                              comma_list(b.affects)});
        }
        DocSection& section =
            doc.section("Shortcuts: their bias, measured")
                .paragraph(
                    "Each shortcut the set takes for a cheaper run, measured at one point against the model without it "
                    "(bias = with - without; the error combines both runs'), or at each point of a sweep against the "
                    "point of the same values of its match keys (the bias is then their inverse-variance mean, without "
                    "the pairs whose angle is not a dynamic angle of repose). Each figure that draws a point taking a "
                    "shortcut repeats its bias in its notes.")
                .table(std::move(t));
        for (const auto& b : in.shortcuts) {
            if (b.pairs.empty()) continue;
            DocTable pairs{{"with it", "without it", "bias", "sigma"}, {}};
            for (const auto& p : b.pairs)
                pairs.rows.push_back(
                    {p.shortcut_label +
                         (std::isfinite(p.shortcut) ? ": " + measured_text(p.shortcut, p.shortcut_err) : ""),
                     p.reference_label +
                         (std::isfinite(p.reference) ? ": " + measured_text(p.reference, p.reference_err) : ""),
                     bias_text(p.state, p.bias, p.bias_err, b.unit, p.caution) +
                         (p.caution.empty() || p.state != "measured" ? "" : "; not in the mean"),
                     fmt(p.sigma, "%+.2g")});
            section
                .paragraph("\"" + b.name + "\", pair by pair (" + comma_list(b.match) + "; " +
                           std::to_string(b.pairs_measured) + " of " + std::to_string(b.pairs.size()) + " in the mean" +
                           (b.pairs_left_out ? ", " + std::to_string(b.pairs_left_out) + " left out" : std::string()) +
                           (std::isfinite(b.chi2_per_pair) ? "; chi^2 / (n - 1) about the mean " + fmt(b.chi2_per_pair)
                                                           : std::string()) +
                           "):")
                .table(std::move(pairs));
        }
    }
    if (!in.repeats.empty()) {
        DocTable t{{"repeat", "quantity", "runs", "weighted mean", "seeds' sd", "rms error bar", "sd / error bar",
                    "chi^2 / (n - 1)"},
                   {}};
        for (const auto& r : in.repeats) {
            const bool ok = r.state == "measured";
            t.rows.push_back({r.name, r.quantity, std::to_string(r.measured) + " of " + std::to_string(r.runs.size()),
                              ok ? measured_text(r.weighted_mean, r.weighted_err) + " " + r.unit : r.state,
                              ok ? fmt(r.sample_sd) + " " + r.unit : "", ok ? fmt(r.rms_err) + " " + r.unit : "",
                              ok ? fmt(r.sample_sd / r.rms_err) : "",
                              ok ? fmt(r.chi2_per_dof) + " (expected 1 +- " +
                                       fmt(std::sqrt(2.0 / double(r.measured - 1)), "%.2g") + ")"
                                 : ""});
        }
        DocSection& section =
            doc.section("Repeats: one scene under several seeds")
                .paragraph(
                    "The seeds of one scene are independent samples of the same physics, so their scatter tests the "
                    "runs' own error bars, which every comparison in this report uses: chi^2 / (n - 1) about the "
                    "weighted mean stays near 1 (within about sqrt(2 / (n - 1))) when the bars are right and rises "
                    "when they are too small.")
                .table(std::move(t));
        for (const auto& r : in.repeats) {
            DocTable runs{{"run", r.quantity + " (" + r.unit + ")", "state"}, {}};
            for (const auto& run : r.runs)
                runs.rows.push_back({run.label, measured_text(run.value, run.err), run.state});
            section.paragraph("\"" + r.name + "\", run by run:").table(std::move(runs));
        }
    }
    doc.section("Figures");
    for (std::size_t k = 0; k < in.figures.size(); ++k) {
        const FigureData& f = in.figures[k];
        DocSection& s = doc.subsection(f.title + " (" + f.id + ")", f.id);
        if (f.empty) s.paragraph("No simulated data in this figure.", true);
        if (!in.files[k].charts.empty())
            s.figure(f.title, in.files[k].charts[0], in.files[k].charts[1],
                     in.files[k].charts.size() > 2 ? in.files[k].charts[2] : "");
        for (const auto& im : in.files[k].images) s.figure(im.first, im.second);
        s.bullets(f.notes, true);
        if (!f.fits.empty()) {
            DocTable t{{"fit", "model", "parameters", "reduced chi^2", "points"}, {}};
            for (const auto& fit : f.fits)
                t.rows.push_back({fit["name"].get<std::string>(), fit["model"].get<std::string>(), fit_params_text(fit),
                                  fmt(fit["reduced_chi2"].is_number() ? fit["reduced_chi2"].get<double>() : NAN),
                                  fit["points"].dump()});
            s.table(std::move(t));
        }
        for (const auto& c : f.comparisons) {
            const ComparisonText t = comparison_text(c, f.x_title);
            s.paragraph("Point by point: " + t.caption).table({t.columns, t.rows});
        }
        for (const auto& c : f.fit_comparisons) {
            DocTable t{
                {"parameter", "repose", "paper (its points refitted)", "paper (its text)", "repose - paper", "sigma"},
                {}};
            auto num = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
            for (const auto& p : c["params"])
                t.rows.push_back({p["name"].get<std::string>(), measured_text(num(p["repose"]), num(p["repose_err"])),
                                  measured_text(num(p["paper"]), num(p["paper_err"])),
                                  fmt(num(p["paper_text"]), "%.3g"), fmt(num(p["difference"]), "%+.3g"),
                                  fmt(num(p["sigma"]), "%+.2g")});
            std::string caption =
                "The paper's fit \"" + c["fit"].get<std::string>() + "\" (" + c["model"].get<std::string>() +
                "), parameter by parameter; the paper's side: " + c["paper_points"].get<std::string>();
            if (c.contains("note")) caption += ". " + c["note"].get<std::string>();
            if (c.contains("scaled")) caption += ". " + c["scaled"].get<std::string>();
            s.paragraph(caption + ".");
            if (!t.rows.empty()) s.table(std::move(t));
        }
        if (!f.table.empty()) {
            DocTable t{table_columns(f.table), {}};
            for (const auto& row : f.table) {
                std::vector<std::string> cells;
                for (const auto& c : t.columns) cells.push_back(cell_text(row.value(c, nlohmann::json(nullptr))));
                t.rows.push_back(std::move(cells));
            }
            s.table(std::move(t));
        }
    }
    DocTable measured{{"point", "Theta end caps (deg)", "Theta middle (deg)", "dTheta (deg)", "zeta (cm)",
                       "Theta_inf (deg)", "regime", "wall grains' speed / wall's", "status"},
                      {}};
    DocTable settings{{"point", "k_n (N/m)", "dt / t_c", "transient (rev)", "measured (rev)", "slice (mm)", "L (cm)",
                       "axial boundary", "shared bed"},
                      {}};
    DocTable cost{{"point", "grains", "steps", "wall (s)", "core (s)", "cached"}, {}};
    double core_total_s = 0;
    std::size_t core_counted = 0;
    for (const Row& w : rows) {
        measured.rows.push_back({w.label, pm(w.endcap, w.endcap_err), pm(w.middle, w.middle_err),
                                 pm(w.dtheta, w.dtheta_err), pm(w.zeta_cm, w.zeta_err_cm, "%.3g"), pm(w.inf, w.inf_err),
                                 w.regime, pm(w.wall_speed, w.wall_speed_err, "%.3f"), w.status});
        // An accuracy-driven point's revolutions are what it ran, with why its phase ended.
        auto ended = [](const std::string& why) { return why.empty() ? std::string() : " (" + why + ")"; };
        const std::string target =
            std::isfinite(w.target_error_deg) && w.measure_ended == "target" ? " +- " + fmt(w.target_error_deg) : "";
        settings.rows.push_back({w.label, fmt(w.k_n), fmt(w.dt_over_tc),
                                 fmt(w.transient_rev) + ended(w.transient_ended),
                                 fmt(w.measure_rev) + ended(w.measure_ended.empty() ? "" : w.measure_ended + target),
                                 fmt(w.slice_mm), fmt(w.length_cm), w.boundary, w.shared_bed ? "yes" : "no"});
        cost.rows.push_back({w.label, fmt(w.particles, "%.0f"), fmt(w.steps, "%.0f"), fmt(w.wall_s, "%.1f"),
                             fmt(w.core_s, "%.1f"), w.cached ? "yes" : "no"});
        if (std::isfinite(w.core_s)) core_total_s += w.core_s, ++core_counted;
    }
    doc.section("Points: measured values").table(std::move(measured));
    doc.section("Speed and accuracy settings").table(std::move(settings));
    DocSection& cost_section = doc.section("Cost");
    cost_section.table(std::move(cost));
    if (core_counted > 0) {
        char line[256];
        std::snprintf(line, sizeof line,
                      "The %zu points with a cost record took %.3g core-hours by their own records (core: the run's "
                      "CPU seconds where its record has them, else its wall seconds times its threads; shared "
                      "settled beds not included).",
                      core_counted, core_total_s / 3600);
        cost_section.paragraph(line);
    }
    DocSection& scenes = doc.section("Resolved scenes");
    for (std::size_t i = 0; i < plan.points.size(); ++i)
        scenes.code_block(plan.points[i].label + ": key " + plan.points[i].key + ", run directory " + in.points[i].dir,
                          plan.points[i].resolved.dump(2), "json");
    scenes.paragraph("Every number in this report is in values.json (also as report.md and report.html).");

    write_file_atomic(dir + "/values.json", values.dump(2) + "\n");
    write_file_atomic(dir + "/report.md", to_markdown(doc));
    // Presets are measured from a whole study, never from part of one.
    const nlohmann::json presets = in.so_far ? nlohmann::json(nullptr) : measured_presets(in);
    if (!presets.is_null()) write_file_atomic(dir + "/measured_presets.json", presets.dump(2) + "\n");
    write_file_atomic(dir + "/report.html", to_html(doc));  // last: its presence means the report is complete
}

}  // namespace repose
