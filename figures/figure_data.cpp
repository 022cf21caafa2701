#include "figure_data.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "analysis/curve_fits.hpp"
#include "analysis/statistics.hpp"
#include "figures/figure_plan.hpp"
#include "results/json_numbers.hpp"
#include "scene/json_reader.hpp"
#include "scene/scene_json.hpp"

namespace repose {

namespace {

std::string degenerate_why(const std::vector<std::string>& params, const FitResult& f, const Series& in) {
    char buf[200];
    if (distinct_x(in) < params.size() + 1) {
        std::snprintf(buf, sizeof buf, "%zu parameters through %zu distinct x", params.size(), distinct_x(in));
        return buf;
    }
    if (!f.converged || f.value.size() != params.size()) return "it did not converge";
    for (std::size_t k = 0; k < params.size(); ++k) {
        const double e = k < f.error.size() ? f.error[k] : NAN;
        if (!(std::isfinite(e) && e > 0)) return params[k] + " has no error: the points cannot place it";
        if (std::abs(f.value[k]) > 1e6) {
            std::snprintf(buf, sizeof buf, "%s = %.3g ran away", params[k].c_str(), f.value[k]);
            return buf;
        }
    }
    return "";
}

}  // namespace

std::optional<std::string> add_fit(FigureData& d, nlohmann::json fit, const std::string& what) {
    const bool degenerate = fit.value("degenerate", false), poor = fit.value("poor_fit", false);
    const std::string why = fit.value("degenerate_why", std::string());
    char chi[96] = "";
    if (poor)
        std::snprintf(chi, sizeof chi, "chi^2/dof = %.3g on %d dof, p = %.2g", fit["reduced_chi2"].get<double>(),
                      fit["dof"].get<int>(), fit["p_value"].get<double>());
    d.fits.push_back(std::move(fit));
    if (degenerate) {
        d.notes.push_back(what + " is degenerate (" + why + "): its parameters mean nothing, its curve is not drawn");
        return std::nullopt;
    }
    if (!poor) return std::string();
    d.notes.push_back(what + " does not describe its points (" + chi + "): drawn, its parameters not a measurement");
    return std::string(" (poor: ") + chi + ")";
}

nlohmann::json fit_json(const std::string& name, const std::string& model, const std::vector<std::string>& params,
                        const FitResult& f, const Series& in) {
    const std::size_t points = in.x.size();
    nlohmann::json p = nlohmann::json::object();
    for (std::size_t k = 0; k < params.size() && k < f.value.size(); ++k)
        p[params[k]] = {{"value", f.value[k]},
                        {"err", k < f.error.size() && std::isfinite(f.error[k]) ? nlohmann::json(f.error[k])
                                                                                : nlohmann::json(nullptr)}};
    nlohmann::json j = {
        {"name", name},
        {"model", model},
        {"params", p},
        {"converged", f.converged},
        {"reduced_chi2", std::isfinite(f.reduced_chi2) ? nlohmann::json(f.reduced_chi2) : nlohmann::json(nullptr)},
        {"dof", f.dof},
        {"weighted", f.weighted},
        {"points", points}};
    const std::string why = degenerate_why(params, f, in);
    if (!why.empty()) j["degenerate"] = true, j["degenerate_why"] = why;
    const double p_value = f.weighted ? chi2_survival(f.chi2, f.dof) : NAN;
    if (std::isfinite(p_value)) j["p_value"] = p_value;
    if (why.empty() && p_value < 1e-3) j["poor_fit"] = true;
    return j;
}

std::size_t distinct_x(const Series& s) {
    std::vector<double> x = s.x;
    std::sort(x.begin(), x.end());
    return std::size_t(std::unique(x.begin(), x.end()) - x.begin());
}

std::string distinct_text(const Series& s, const std::string& what) {
    const std::size_t n = distinct_x(s);
    const std::string unit = n == 1 && !what.empty() && what.back() == 's' ? what.substr(0, what.size() - 1) : what;
    return std::to_string(n) + " " + unit + (n == s.x.size() ? "" : " (" + std::to_string(s.x.size()) + " points)");
}

// A series' finite points, sorted by x, as a curve-fit Series (errors only when all are known).
Series fit_input(const FigureSeries& s) {
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < s.x.size(); ++k)
        if (std::isfinite(s.x[k]) && std::isfinite(s.y[k]) && (s.in_fit.empty() || s.in_fit[k])) order.push_back(k);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return s.x[a] < s.x[b]; });
    Series out;
    bool errors = !s.err.empty();
    for (auto k : order) {
        out.x.push_back(s.x[k]);
        out.y.push_back(s.y[k]);
        const double e = k < s.err.size() ? s.err[k] : NAN;
        if (!(std::isfinite(e) && e > 0)) errors = false;
        out.err.push_back(e);
    }
    if (!errors) out.err.clear();
    return out;
}

std::vector<std::string> check_figures(const FigureSet& set, const Plan& plan) {
    std::vector<std::string> warnings;
    std::set<std::string> missing_files;  // kept results not there yet, each warned once
    for (std::size_t fi = 0; fi < set.figures.size(); ++fi) {
        const FigureSpec& f = set.figures[fi];
        const std::string where = "figures[" + std::to_string(fi) + "] (\"" + f.id + "\", " + f.kind->name + ")";
        const auto pts = figure_points(f, plan);
        if (pts.empty())
            throw ConfigError(where + ": no point matches" +
                              (f.sweeps.empty() ? std::string() : " sweep \"" + f.sweeps.front() + "\"") +
                              (f.at.empty() ? std::string() : " at " + f.at.dump()) +
                              ": expected a selection that names at least one point");
        if (f.kind->check) {
            for (auto& w : f.kind->check(f, plan, where, missing_files)) warnings.push_back(std::move(w));
            continue;
        }
        if (f.kind->needs == FigureNeeds::nothing) continue;
        std::size_t measured = 0, with_caps = 0;
        std::set<double> xs;
        for (auto i : pts) {
            const Scene& s = plan.points[i].scene;
            if (!s.analysis.enabled) continue;
            ++measured;
            if (!s.drum.periodic_axis) ++with_caps;
            if (f.kind->x_of) xs.insert(f.kind->x_of(plan.points[i]));
        }
        if (measured == 0)
            throw ConfigError(where + ": needs the angle meter, which none of its " + std::to_string(pts.size()) +
                              " points runs (analysis.enabled = false): expected points that measure Theta");
        if (f.kind->needs == FigureNeeds::zeta && with_caps == 0)
            throw ConfigError(where +
                              ": needs zeta from the end-cap profile, which none of its points measures "
                              "(drum.axial_boundary = \"periodic\" has no end caps): expected points with end caps "
                              "(\"caps\" or \"mirror\")");
        if (!f.theta_inf_from.empty()) {
            for (auto j : select_points({f.theta_inf_from}, nlohmann::json::object(), plan))
                if (!plan.points[j].scene.analysis.enabled || !plan.points[j].scene.analysis.needs_theta_middle)
                    throw ConfigError(where + ".theta_inf_from = \"" + f.theta_inf_from + "\": its point " +
                                      plan.points[j].label +
                                      " does not measure theta_middle: expected a sweep of slabs with "
                                      "analysis.needs [\"theta_middle\"]");
        }
        if (f.kind->x_of && xs.size() < 2)
            warnings.push_back(where + ": its points share one value of " + f.kind->x + ", so it shows one x");
    }
    return warnings;
}

nlohmann::json point_values(const PlannedPoint& point, const PointOutcome& o) {
    const RunResult& r = o.result;  // absent when the run failed: its numbers come out null
    nlohmann::json v = {
        {"key", point.key}, {"label", point.label},    {"sweeps", point.sweeps},      {"parameters", point.parameters},
        {"ok", o.ok},       {"scene", point.resolved}, {"shared_bed", point.bed >= 0}};
    // The speed-accuracy settings the report tabulates.
    v["settings"] = {{"stiffness_n_m", json_number(r.stiffness_n_m)},
                     {"dt_over_contact_time", json_number(r.dt_over_contact_time)},
                     {"transient_rev", point.scene.phases.transient_rev},
                     {"measure_rev", point.scene.phases.measure_rev},
                     {"slice_width_m", json_number(r.slice_width_m)},
                     {"length_m", point.scene.drum.length_m},
                     {"axial_boundary", axial_boundary_name(point.scene.drum)}};
    // An accuracy-driven point: the revolutions it ran, why each phase ended, its target.
    if (r.run_length && r.run_length->mode == "accuracy") {
        for (const auto& p : r.run_length->phases) {  // "transient", "measure"
            v["settings"][p.name + "_rev"] = json_number(p.rev);
            v["settings"][p.name + "_ended"] = p.ended;
        }
        v["settings"]["target_error_deg"] = json_number(r.run_length->target_error_deg);
    }
    if (o.pending) {
        v["pending"] = o.message;  // how far it is: a report --so-far
        return v;
    }
    if (!o.ok) {
        v["error"] = o.message;
        return v;
    }
    auto pick = [&](const ResultEstimate& e) {
        return nlohmann::json{{"value", json_number(e.value)}, {"err", json_number(e.err)}};
    };
    v["theta_endcap_deg"] = pick(r.theta_endcap_deg);
    v["theta_middle_deg"] = pick(r.theta_middle_deg);
    v["fit"] = r.fit.present ? r.fit.document : nlohmann::json(nullptr);
    v["regime"] = r.regime ? nlohmann::json(*r.regime) : nlohmann::json(nullptr);
    v["wall_speed_ratio"] = pick(r.wall_speed_ratio);
    v["warnings"] = r.warnings;
    v["particles"] = r.particles ? nlohmann::json(*r.particles) : nlohmann::json(nullptr);
    v["simulated_s"] = json_number(r.simulated_s);
    v["steps"] = r.steps ? nlohmann::json(*r.steps) : nlohmann::json(nullptr);
    return v;
}

FigureData figure_data(const FigureSpec& f, const Plan& plan, const std::vector<PointOutcome>& outcomes) {
    FigureData d;
    d.id = f.id;
    d.kind = f.kind->name;
    d.title = f.title.empty() ? f.kind->title : f.title;
    d.x_title = f.kind->x_title;
    d.y_title = f.kind->y_title;
    d.x_log = f.kind->x_log;
    const auto pts = figure_points(f, plan);
    d.points = int(pts.size());
    std::vector<std::size_t> good;
    std::vector<std::string> pending;
    for (auto i : pts) {
        if (outcomes[i].ok)
            good.push_back(i);
        else if (outcomes[i].pending) {
            ++d.points_pending;
            pending.push_back("not finished yet, not drawn: " + plan.points[i].label + " (" + outcomes[i].message +
                              ")");
        } else {
            ++d.points_failed;
            d.notes.push_back("point failed, not drawn: " + plan.points[i].label + ": " + outcomes[i].message);
        }
    }
    // A long set's report --so-far names a few pending points; the points table says how far each is.
    if (pending.size() <= 3)
        d.notes.insert(d.notes.end(), pending.begin(), pending.end());
    else
        d.notes.push_back(std::to_string(pending.size()) + " of " + std::to_string(pts.size()) +
                          " points not finished yet, not drawn (the points table says how far each is)");
    if (good.empty()) {
        d.notes.insert(d.notes.begin(),
                       d.points_pending == 0  ? "every point of this figure failed: nothing simulated to draw"
                       : d.points_failed == 0 ? "no point of this figure has finished yet: nothing simulated to draw"
                                              : "no point of this figure finished (some failed, the others have not "
                                                "finished yet): nothing simulated to draw");
        return d;
    }

    f.kind->draw({f, plan, outcomes, good}, d);
    return d;
}

}  // namespace repose
