#include "figure_series.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "analysis/anchored_profile_fit.hpp"
#include "analysis/curve_fits.hpp"
#include "analysis/profile_fit.hpp"
#include "figures/figure_plan.hpp"
#include "figures/paper_data.hpp"
#include "figures/weighted_mean.hpp"
#include "scene/json_reader.hpp"
#include "scene/scene_json.hpp"

namespace repose {

Colour lighter(Colour c) { return {0.5 + 0.5 * c[0], 0.5 + 0.5 * c[1], 0.5 + 0.5 * c[2]}; }
Colour darker(Colour c) { return {0.6 * c[0], 0.6 * c[1], 0.6 * c[2]}; }

namespace {

struct ValueErr {
    double value = NAN, err = NAN;
};

ValueErr value_of(const ResultEstimate& e) { return {e.value, e.err}; }

// zeta of the end-cap fit, metres, with its reason when there is none.
ValueErr zeta_of(const RunResult& r, std::string* why) {
    const ValueErr v{r.fit.zeta_m.value, r.fit.zeta_m.err};
    if (!std::isfinite(v.value) && why)
        *why = r.fit.present && r.fit.document.is_object()
                   ? (r.fit.zeta_note.empty() ? std::string("zeta not fitted") : r.fit.zeta_note)
                   : std::string("no profile fit");
    return v;
}

}  // namespace

// log_spaced: samples even in log x, for a logarithmic axis.
FigureSeries curve(const std::string& name, const std::string& role, double x0, double x1, Colour c,
                   const std::function<double(double)>& f, bool log_spaced) {
    FigureSeries s{name, role, {}, {}, {}, true, c};
    for (int k = 0; k <= 120; ++k) {
        const double x = log_spaced && x0 > 0 ? x0 * std::pow(x1 / x0, k / 120.0) : x0 + (x1 - x0) * k / 120.0;
        s.x.push_back(x);
        s.y.push_back(f(x));
    }
    return s;
}

void add_paper(FigureData& d, const std::string& file, const std::map<std::string, std::string>& names, double y_scale,
               int first_colour) {
    int k = first_colour;
    for (const PaperSeries& ps : paper_series(file)) {
        auto it = names.find(ps.name);
        if (it == names.end()) continue;
        const bool is_curve =
            ps.name.rfind("line", 0) == 0 || ps.name.rfind("fit", 0) == 0 || ps.name.rfind("theory", 0) == 0;
        FigureSeries s{it->second, "paper",        ps.x, ps.y, is_curve ? std::vector<double>{} : ps.err,
                       is_curve,   kPaper[k++ % 4]};
        for (auto& y : s.y) y *= y_scale;
        for (auto& e : s.err) e *= y_scale;
        d.series.push_back(std::move(s));
    }
}

std::string fmt(double v, int digits) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

// How close in x a repose point must be to a paper point to be compared with it: 1 % (the
// digitized x are good to about 0.1 %; the paper's speeds are 0.5-3.25 rad/s, 4.77-31.0 rpm,
// so a point at 20 rpm is not compared with the paper's 19.1).
constexpr double kCompareRelativeX = 0.01;

// Each simulated series against the paper's series that shows the same quantity, point by
// point: the difference, in sigma of both errors combined (the paper's where it gives one),
// and chi^2 over the compared points. pairs: simulated series name -> paper series names.
void compare_with_paper(FigureData& d, const std::vector<std::pair<std::string, std::string>>& pairs) {
    auto find = [&](const std::string& name) -> FigureSeries* {
        for (auto& s : d.series)
            if (s.name == name) return &s;
        return nullptr;
    };
    for (const auto& [sim_name, paper_name] : pairs) {
        const FigureSeries* sim = find(sim_name);
        FigureSeries* paper = find(paper_name);
        if (!sim || !paper || paper->line) continue;
        paper->colour = darker(sim->colour);
        nlohmann::json rows = nlohmann::json::array();
        double chi2 = 0;
        std::size_t n = 0;
        std::vector<bool> used(paper->x.size(), false);
        for (std::size_t i = 0; i < sim->x.size(); ++i) {
            std::size_t best = paper->x.size();
            for (std::size_t j = 0; j < paper->x.size(); ++j) {
                const double dx = std::abs(paper->x[j] - sim->x[i]);
                if (dx <= kCompareRelativeX * std::abs(paper->x[j]) &&
                    (best == paper->x.size() || dx < std::abs(paper->x[best] - sim->x[i])))
                    best = j;
            }
            if (best == paper->x.size()) continue;
            used[best] = true;
            const double pe = best < paper->err.size() ? paper->err[best] : 0.0;
            const double re = i < sim->err.size() ? sim->err[i] : NAN;
            const double diff = sim->y[i] - paper->y[best];
            const double sigma_total = std::sqrt((std::isfinite(re) ? re * re : 0.0) + pe * pe);
            const double sigma = sigma_total > 0 ? diff / sigma_total : NAN;
            if (std::isfinite(sigma)) chi2 += sigma * sigma, ++n;
            rows.push_back({{"x", sim->x[i]},
                            {"x_paper", paper->x[best]},
                            {"paper", paper->y[best]},
                            {"paper_err", pe > 0 ? nlohmann::json(pe) : nlohmann::json(nullptr)},
                            {"repose", sim->y[i]},
                            {"repose_err", std::isfinite(re) ? nlohmann::json(re) : nlohmann::json(nullptr)},
                            {"difference", diff},
                            {"sigma", std::isfinite(sigma) ? nlohmann::json(sigma) : nlohmann::json(nullptr)}});
        }
        std::size_t unmatched = 0;
        for (bool u : used) unmatched += !u;
        if (rows.empty()) {
            d.notes.push_back("no point of \"" + sim_name + "\" lies within " + fmt(100 * kCompareRelativeX) +
                              " % in x of a point of \"" + paper_name + "\": not compared");
            continue;
        }
        d.comparisons.push_back({{"series", sim_name},
                                 {"paper", paper_name},
                                 {"rows", rows},
                                 {"n", n},
                                 {"chi2", n ? nlohmann::json(chi2) : nlohmann::json(nullptr)},
                                 {"paper_unmatched", unmatched},
                                 {"x_tolerance_relative", kCompareRelativeX}});
    }
}

namespace {

// The series `name` of d, or null.
const FigureSeries* series_named(const FigureData& d, const std::string& name) {
    for (const auto& s : d.series)
        if (s.name == name) return &s;
    return nullptr;
}

// a - b at each x where both have a point (within the comparison's 1 %), errors in quadrature.
FigureSeries difference_series(const std::string& name, const FigureSeries& a, const FigureSeries& b) {
    FigureSeries out{name, a.role, {}, {}, {}, false, a.colour};
    for (std::size_t i = 0; i < a.x.size(); ++i)
        for (std::size_t j = 0; j < b.x.size(); ++j) {
            if (!(std::abs(a.x[i] - b.x[j]) <= kCompareRelativeX * std::abs(b.x[j]))) continue;
            if (!std::isfinite(a.y[i]) || !std::isfinite(b.y[j])) continue;
            const double ea = i < a.err.size() ? a.err[i] : 0.0, eb = j < b.err.size() ? b.err[j] : 0.0;
            out.x.push_back(a.x[i]);
            out.y.push_back(a.y[i] - b.y[j]);
            out.err.push_back(std::sqrt((std::isfinite(ea) ? ea * ea : 0) + (std::isfinite(eb) ? eb * eb : 0)));
            break;
        }
    return out;
}

}  // namespace

// Delta Theta as the paper's fig. angle shows it, end cap minus middle at each d, against the
// paper's own end cap minus middle: the comparison the issue's "Delta Theta within 1 deg" means
// where the profile's fitted Delta Theta depends on the slices (data/studies/paper/README.md).
void compare_delta_theta_with_paper(FigureData& d) {
    const FigureSeries* caps = series_named(d, "simulation: end caps");
    const FigureSeries* middle = series_named(d, "simulation: middle");
    const FigureSeries* paper_caps = series_named(d, "paper: simulation, end cap (fig. angle)");
    const FigureSeries* paper_middle = series_named(d, "paper: simulation, middle (fig. angle)");
    if (!caps || !middle || !paper_caps || !paper_middle) return;
    FigureData both;
    both.series.push_back(difference_series("simulation: end caps - middle", *caps, *middle));
    both.series.push_back(
        difference_series("paper: simulation, end cap - middle (fig. angle)", *paper_caps, *paper_middle));
    if (both.series[0].x.empty()) {
        d.notes.push_back("Delta Theta (end cap - middle) not compared: no diameter has both angles yet");
        return;
    }
    compare_with_paper(both, {{both.series[0].name, both.series[1].name}});
    for (auto& c : both.comparisons) d.comparisons.push_back(std::move(c));
    for (auto& n : both.notes) d.notes.push_back(std::move(n));
}

std::pair<double, double> x_span(const FigureData& d) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& s : d.series)
        if (s.role == "simulation")
            for (double x : s.x)
                if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    return {lo, hi};
}

namespace {

// The points of a zeta figure's theta_inf_from sweep.
std::vector<std::size_t> anchor_points(const FigureSpec& f, const Plan& plan) {
    FigureSpec a = f;
    a.sweeps = {f.theta_inf_from};
    a.at = nlohmann::json::object();
    return figure_points(a, plan);
}

// The anchor point for point i: the one of `anchors` whose physics match, and whose time step
// too (a slab at another preset's t_c/N reads another angle: fast's t_c/10 about 0.6 deg
// high on the calibrated material, which would move zeta by about 0.5 cm), or -1.
long anchor_for(std::size_t i, const std::vector<std::size_t>& anchors, const Plan& plan) {
    auto same_at = [&](std::size_t j, const char* key) {
        const nlohmann::json* a = find_path(plan.points[i].resolved, key);
        const nlohmann::json* b = find_path(plan.points[j].resolved, key);
        return (a == nullptr) == (b == nullptr) && (!a || json_values_match(*a, *b));
    };
    for (std::size_t j : anchors) {
        bool same = same_at(j, "time.steps_per_contact");
        for (const char* key : kPhysicsKeys) same = same && same_at(j, key);
        if (same) return long(j);
    }
    return -1;
}

// zeta of a half drum's profile with Theta_inf fixed at its slab's middle angle, with why not.
ValueErr anchored_zeta(const RunResult& r, const RunResult& slab, const std::string& slab_label, std::string* why) {
    if (!std::isfinite(slab.theta_middle_deg.value)) {
        *why = "its slab (" + slab_label + ") has no middle angle";
        return {NAN, NAN};
    }
    if (!std::isfinite(r.fit.length_m)) {
        *why = "no profile fit length in its result";
        return {NAN, NAN};
    }
    std::vector<ProfilePoint> slices;
    for (const auto& q : r.profile_raw)
        if (std::isfinite(q.theta_deg) && q.err_deg > 0) slices.push_back({q.z_m, q.theta_deg, q.err_deg});
    const double anchor_err = std::isfinite(slab.theta_middle_deg.err) ? slab.theta_middle_deg.err : 0.0;
    const AnchoredProfileFit a = fit_profile_anchored(slices, r.fit.length_m, slab.theta_middle_deg.value, anchor_err);
    if (!a.ok) {
        *why = "the anchored fit: " + a.note;
        return {NAN, NAN};
    }
    return {a.zeta_m, a.zeta_err_m};
}

}  // namespace

std::pair<double, double> anchored_zeta_m(const RunResult& half_drum, const RunResult& slab,
                                          const std::string& slab_label, std::string* why) {
    const ValueErr z = anchored_zeta(half_drum, slab, slab_label, why);
    return {z.value, z.err};
}

void draw_curves(const FigureInput& in, FigureData& d, const CurveSteps& steps) {
    steps.series(in, d);
    d.empty = d.series.empty();
    if (d.empty) d.notes.insert(d.notes.begin(), "none of the points measured what this figure shows");
    // Fits and theory over the simulated x range.
    const auto [x0, x1] = x_span(d);
    const std::vector<FigureSeries> measured = d.series;
    if (in.figure.theory && !d.empty && steps.fits) steps.fits(in, d, measured, x0, x1);
    if (in.figure.paper && steps.paper) steps.paper(in, d, measured, x0, x1);
}

void theta_series(const FigureInput& in, FigureData& d) {
    const FigureSpec& f = in.figure;
    const Plan& plan = in.plan;
    const std::vector<PointOutcome>& outcomes = in.outcomes;
    const std::vector<std::size_t>& good = in.finished;
    FigureSeries endcap{"simulation: end caps", "simulation", {}, {}, {}, false, kEndcap};
    FigureSeries middle{"simulation: middle", "simulation", {}, {}, {}, false, kMiddle};
    for (auto i : good) {
        const double x = f.kind->x_of(plan.points[i]);
        const RunResult& r = outcomes[i].result;
        const ValueErr e = value_of(r.theta_endcap_deg), m = value_of(r.theta_middle_deg);
        const bool fit_ok = r.has_dynamic_angle();
        // A point stands for what its scene asks to measure: a shortened half drum run for
        // its end cap does not stand for the middle of the drum, nor a slab for an end cap.
        const AnalysisSpec& asked = plan.points[i].scene.analysis;
        if (std::isfinite(e.value) && asked.needs_theta_endcap)
            endcap.x.push_back(x), endcap.y.push_back(e.value), endcap.err.push_back(e.err),
                endcap.in_fit.push_back(fit_ok);
        if (std::isfinite(m.value) && asked.needs_theta_middle)
            middle.x.push_back(x), middle.y.push_back(m.value), middle.err.push_back(m.err),
                middle.in_fit.push_back(fit_ok);
        if (!fit_ok)
            d.notes.push_back(plan.points[i].label + ": regime \"" + r.regime_text() +
                              "\": its angle is not a dynamic angle of repose; drawn, left out of the fits");
    }
    if (endcap.x.empty())
        d.notes.push_back("no end-cap angle: its points have no end caps (periodic axis) or none was measured");
    for (auto* s : {&endcap, &middle})
        if (!s->x.empty()) d.series.push_back(*s);
}

void zeta_series(const FigureInput& in, FigureData& d, bool per_diameter, bool one_radius) {
    const FigureSpec& f = in.figure;
    const Plan& plan = in.plan;
    const std::vector<PointOutcome>& outcomes = in.outcomes;
    const std::vector<std::size_t>& good = in.finished;
    // zeta: one series per drum radius (d/R figures) or one series (g).
    std::map<double, FigureSeries> by_r;
    const std::vector<std::size_t> anchors =
        f.theta_inf_from.empty() ? std::vector<std::size_t>{} : anchor_points(f, plan);
    if (!f.theta_inf_from.empty())
        d.notes.push_back("zeta from the profile fitted with Theta_inf anchored at the middle angle of sweep \"" +
                          f.theta_inf_from +
                          "\"'s slab of the same physics (its chi^2 + 1 interval, the anchor's error added)");
    for (auto i : good) {
        const PlannedPoint& p = plan.points[i];
        const RunResult& result = outcomes[i].result;
        std::string why;
        ValueErr z{NAN, NAN};
        if (f.theta_inf_from.empty()) {
            z = zeta_of(result, &why);
        } else {
            const long j = anchor_for(i, anchors, plan);
            if (j < 0)
                why = "no point of sweep \"" + f.theta_inf_from + "\" has its physics and its time step";
            else if (!outcomes[std::size_t(j)].ok)
                why = "its slab (" + plan.points[std::size_t(j)].label +
                      (outcomes[std::size_t(j)].pending ? ") has not finished yet" : ") failed");
            else
                z = anchored_zeta(result, outcomes[std::size_t(j)].result, plan.points[std::size_t(j)].label, &why);
        }
        if (!std::isfinite(z.value)) {
            d.notes.push_back(p.label + ": zeta not drawn: " + why);
            continue;
        }
        const double scale = per_diameter ? p.scene.grains.diameter_m : p.scene.drum.radius_m;
        const double r_key = one_radius ? 0.0 : p.scene.drum.radius_m;
        auto it = by_r.find(r_key);
        if (it == by_r.end()) {
            const std::string name = one_radius ? "simulation" : "simulation: R = " + fmt(100 * r_key) + " cm";
            it = by_r.emplace(r_key, FigureSeries{name, "simulation", {}, {}, {}, false, kPalette[by_r.size() % 6]})
                     .first;
        }
        it->second.x.push_back(f.kind->x_of(p));
        it->second.y.push_back(z.value / scale);
        it->second.err.push_back(std::isfinite(z.err) ? z.err / scale : NAN);
        it->second.in_fit.push_back(result.has_dynamic_angle());
        if (!result.has_dynamic_angle())
            d.notes.push_back(p.label + ": regime \"" + result.regime_text() + "\": drawn, left out of the fits");
    }
    for (auto& [r, s] : by_r) d.series.push_back(s);
}

void parse_theta_inf_from(const JsonReader& r, const std::string&, FigureSpec& f) {
    if (!r.has("theta_inf_from")) return;
    f.theta_inf_from = r.string("theta_inf_from", "");
    if (f.theta_inf_from.empty()) r.fail("theta_inf_from", "the name of a sweep of periodic slabs");
}

// The paper: zeta "did not vary when the length of the drum or the rotation speed was
// changed" and "did not change when ... the gravitational constant was changed by more than
// one order of magnitude". A level and a change per decade test that on repose's points; one
// level's chi^2 says whether a constant holds them.
void zeta_trend_fits(const FigureInput&, FigureData& d, const std::vector<FigureSeries>& measured, double x0, double x1,
                     const std::string& xname, const std::string& unit) {
    for (const auto& s : measured) {
        const Series in = fit_input(s);
        if (distinct_x(in) < 3) {
            d.notes.push_back("trend fit of zeta/R needs 3 values of " + xname + " with zeta, has " +
                              distinct_text(in, "values"));
            continue;
        }
        double log_sum = 0;
        for (double x : in.x) log_sum += std::log10(x);
        const double centre = std::pow(10.0, log_sum / double(in.x.size()));
        const FitResult trend = fit_log_trend(in, centre);
        if (trend.value.size() != 2) continue;
        if (in.err.empty()) {
            d.notes.push_back("trend fit of zeta/R not made: a point's zeta has no error bar");
            continue;
        }
        // One level: the points' inverse-variance mean, as repeats and matched shortcuts take it.
        std::vector<ResultEstimate> points;
        for (std::size_t k = 0; k < in.y.size(); ++k) points.push_back({in.y[k], in.err[k]});
        const WeightedMean mean = inverse_variance_mean(points);
        FitResult level;
        level.value = {mean.mean}, level.error = {mean.err};
        level.dof = int(points.size()) - 1;
        level.reduced_chi2 = mean.chi2_per_dof, level.chi2 = mean.chi2_per_dof * level.dof;
        level.converged = true;
        nlohmann::json j = fit_json("trend",
                                    "zeta/R = c + s log10(" + xname + " / " + fmt(centre) + " " + unit + ") (" +
                                        fmt(centre) + " " + unit + ": the points' geometric mean)",
                                    {"c", "s_per_decade"}, trend, in);
        j["x0"] = centre;
        const auto label = add_fit(d, j, "the trend fit of zeta/R");
        d.fits.push_back(fit_json("one level", "zeta/R = c (the weighted mean)", {"c"}, level, in));
        if (!label) continue;
        const double s_err = trend.error.size() == 2 ? trend.error[1] : NAN;
        const double pull = s_err > 0 ? trend.value[1] / s_err : NAN;
        d.notes.push_back("zeta/R changes by " + fmt(trend.value[1], 2) + " +- " + fmt(s_err, 2) + " per decade of " +
                          xname + ", " + fmt(pull, 2) + " sigma from no change (the paper found none); one level, " +
                          fmt(level.value[0]) + ", has chi^2 " + fmt(level.chi2) + " over " +
                          std::to_string(level.dof) + " degrees of freedom");
        d.series.push_back(curve(
            "fit: c + s log10(" + xname + " / " + fmt(centre) + ")" + *label, "fit", x0, x1, kTheory,
            [&](double x) { return log_trend_model(x, trend.value, centre); }, d.x_log));
    }
}

}  // namespace repose
