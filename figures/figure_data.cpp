#include "figure_data.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "analysis/curve_fits.hpp"
#include "analysis/profile_fit.hpp"
#include "analysis/theory.hpp"
#include "figures/repeat_scatter.hpp"
#include "scene/json_reader.hpp"
#include "scene/scene_json.hpp"
#include "results/json_numbers.hpp"
#include "results/run_result.hpp"
#include "analysis/anchored_profile_fit.hpp"
#include "figures/paper_data.hpp"
#include "figures/shortcut_bias.hpp"
#include "figures/weighted_mean.hpp"
#include "figures/figure_plan.hpp"

namespace repose {

namespace {

using Colour = std::array<double, 3>;
constexpr Colour kEndcap{0.80, 0.20, 0.12}, kMiddle{0.12, 0.35, 0.75};
constexpr Colour kPalette[] = {{0.12, 0.35, 0.75}, {0.80, 0.20, 0.12}, {0.15, 0.60, 0.25},
                               {0.55, 0.25, 0.65}, {0.90, 0.55, 0.05}, {0.30, 0.30, 0.30}};
constexpr Colour kPaper[] = {{0.45, 0.45, 0.45}, {0.65, 0.55, 0.40}, {0.35, 0.55, 0.55}, {0.60, 0.60, 0.60}};
constexpr Colour kTheory{0.1, 0.1, 0.1};

Colour lighter(Colour c) { return {0.5 + 0.5 * c[0], 0.5 + 0.5 * c[1], 0.5 + 0.5 * c[2]}; }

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

const char* x_title_of(FigureKind k) {
    switch (k) {
        case FigureKind::theta_omega:
        case FigureKind::zeta_r_vs_omega: return "Omega (rpm)";
        case FigureKind::theta_d: return "d, grain diameter (mm)";
        case FigureKind::zeta_r_vs_d_r:
        case FigureKind::zeta_d_vs_d_r: return "d / R";
        case FigureKind::theta_g:
        case FigureKind::zeta_r_vs_g: return "g (m/s^2)";
        case FigureKind::theta_wall_friction: return "mu_w, grain-wall friction coefficient";
        case FigureKind::profiles: return "z, distance from the end cap at z = 0 (cm)";
        default: return "";
    }
}

const char* y_title_of(FigureKind k) {
    switch (k) {
        case FigureKind::theta_omega:
        case FigureKind::theta_d:
        case FigureKind::theta_g:
        case FigureKind::theta_wall_friction:
        case FigureKind::profiles: return "Theta, dynamic angle of repose (deg)";
        case FigureKind::zeta_r_vs_d_r:
        case FigureKind::zeta_r_vs_g:
        case FigureKind::zeta_r_vs_omega: return "zeta / R";
        case FigureKind::zeta_d_vs_d_r: return "zeta / d";
        default: return "";
    }
}

const char* default_title(FigureKind k) {
    switch (k) {
        case FigureKind::theta_omega: return "Dynamic angle of repose against rotation speed";
        case FigureKind::theta_d: return "Dynamic angle of repose against grain diameter";
        case FigureKind::zeta_r_vs_d_r: return "Boundary range zeta / R against d / R";
        case FigureKind::zeta_d_vs_d_r: return "Boundary range zeta / d against d / R";
        case FigureKind::theta_g: return "Angle of repose against gravity";
        case FigureKind::theta_wall_friction:
            return "Angle of repose against the grain-wall friction (a slipping bed is marked and left out of fits)";
        case FigureKind::zeta_r_vs_g: return "Boundary range zeta / R against gravity";
        case FigureKind::zeta_r_vs_omega: return "Boundary range zeta / R against rotation speed";
        case FigureKind::profiles: return "Theta(z) along the drum axis, with the fitted law";
        case FigureKind::images: return "Surface images";
        case FigureKind::tradeoff: return "Speed against accuracy";
    }
    return "";
}

double x_of(FigureKind k, const PlannedPoint& p) {
    switch (k) {
        case FigureKind::theta_omega:
        case FigureKind::zeta_r_vs_omega: return p.scene.drum.omega_rpm;
        case FigureKind::theta_d: return 1000 * p.scene.grains.diameter_m;
        case FigureKind::zeta_r_vs_d_r:
        case FigureKind::zeta_d_vs_d_r: return p.scene.grains.diameter_m / p.scene.drum.radius_m;
        case FigureKind::theta_g:
        case FigureKind::zeta_r_vs_g: return norm(p.scene.gravity_m_s2);
        case FigureKind::theta_wall_friction: return p.scene.contact.friction_pw;
        default: return NAN;
    }
}

bool needs_zeta(FigureKind k) {
    return k == FigureKind::zeta_r_vs_d_r || k == FigureKind::zeta_d_vs_d_r || k == FigureKind::zeta_r_vs_g ||
           k == FigureKind::zeta_r_vs_omega;
}

// A zeta figure of one radius, against a condition the paper found zeta not to depend on.
bool one_radius_zeta(FigureKind k) { return k == FigureKind::zeta_r_vs_g || k == FigureKind::zeta_r_vs_omega; }

}  // namespace

nlohmann::json fit_json(const std::string& name, const std::string& model, const std::vector<std::string>& params,
                        const FitResult& f, std::size_t points) {
    nlohmann::json p = nlohmann::json::object();
    for (std::size_t k = 0; k < params.size() && k < f.value.size(); ++k)
        p[params[k]] = {{"value", f.value[k]},
                        {"err", k < f.error.size() && std::isfinite(f.error[k]) ? nlohmann::json(f.error[k])
                                                                                : nlohmann::json(nullptr)}};
    return {{"name", name},
            {"model", model},
            {"params", p},
            {"converged", f.converged},
            {"reduced_chi2", std::isfinite(f.reduced_chi2) ? nlohmann::json(f.reduced_chi2) : nlohmann::json(nullptr)},
            {"dof", f.dof},
            {"weighted", f.weighted},
            {"points", points}};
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

namespace {

// log_spaced: samples even in log x, for a logarithmic axis.
FigureSeries curve(const std::string& name, const std::string& role, double x0, double x1, Colour c,
                   const std::function<double(double)>& f, bool log_spaced = false) {
    FigureSeries s{name, role, {}, {}, {}, true, c};
    for (int k = 0; k <= 120; ++k) {
        const double x = log_spaced && x0 > 0 ? x0 * std::pow(x1 / x0, k / 120.0) : x0 + (x1 - x0) * k / 120.0;
        s.x.push_back(x);
        s.y.push_back(f(x));
    }
    return s;
}

void add_paper(FigureData& d, const std::string& file, const std::map<std::string, std::string>& names,
               double y_scale = 1.0, int first_colour = 0) {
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

std::string fmt(double v, int digits = 3) {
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
    auto find = [&](const std::string& name) -> const FigureSeries* {
        for (const auto& s : d.series)
            if (s.name == name) return &s;
        return nullptr;
    };
    for (const auto& [sim_name, paper_name] : pairs) {
        const FigureSeries* sim = find(sim_name);
        const FigureSeries* paper = find(paper_name);
        if (!sim || !paper || paper->line) continue;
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

std::vector<std::string> check_figure_needs(const FigureSet& set, const Plan& plan) {
    std::vector<std::string> warnings;
    std::set<std::string> missing_files;  // kept results not there yet, each warned once
    for (std::size_t fi = 0; fi < set.figures.size(); ++fi) {
        const FigureSpec& f = set.figures[fi];
        const std::string where =
            "figures[" + std::to_string(fi) + "] (\"" + f.id + "\", " + figure_kind_name(f.kind) + ")";
        const auto pts = figure_points(f, plan);
        if (pts.empty())
            throw ConfigError(where + ": no point matches" +
                              (f.sweeps.empty() ? std::string() : " sweep \"" + f.sweeps.front() + "\"") +
                              (f.at.empty() ? std::string() : " at " + f.at.dump()) +
                              ": expected a selection that names at least one point");
        if (f.kind == FigureKind::images) continue;
        if (f.kind == FigureKind::tradeoff) {
            for (auto& w : check_reference_result(f, plan, where, missing_files)) warnings.push_back(std::move(w));
            if (!f.reference_result.empty()) continue;
            FigureSpec ref = f;
            ref.sweeps = {f.reference};
            const auto refs = figure_points(ref, plan);
            if (refs.size() != 1 && !(f.average_each_sweep && !refs.empty()))
                throw ConfigError(where + ".reference = \"" + f.reference +
                                  "\": expected a sweep of exactly one point (the reference run; "
                                  "several seeds need \"average_each_sweep\": true), it has " +
                                  std::to_string(refs.size()));
            const Scene& s = plan.points[refs[0]].scene;
            if (!s.analysis.enabled)
                throw ConfigError(where +
                                  ": its reference point does not run the angle meter (analysis.enabled = false)");
            if ((f.quantity != "theta_middle") && s.drum.periodic_axis)
                throw ConfigError(where + ".quantity = \"" + f.quantity +
                                  "\": the reference point has a periodic axis, which has no end caps to measure it");
            continue;
        }
        std::size_t measured = 0, with_caps = 0;
        std::set<double> xs;
        for (auto i : pts) {
            const Scene& s = plan.points[i].scene;
            if (!s.analysis.enabled) continue;
            ++measured;
            if (!s.drum.periodic_axis) ++with_caps;
            xs.insert(x_of(f.kind, plan.points[i]));
        }
        if (measured == 0)
            throw ConfigError(where + ": needs the angle meter, which none of its " + std::to_string(pts.size()) +
                              " points runs (analysis.enabled = false): expected points that measure Theta");
        if (needs_zeta(f.kind) && with_caps == 0)
            throw ConfigError(where +
                              ": needs zeta from the end-cap profile, which none of its points measures "
                              "(drum.axial_boundary = \"periodic\" has no end caps): expected points with end caps "
                              "(\"caps\" or \"mirror\")");
        if (!f.theta_inf_from.empty()) {
            for (auto j : anchor_points(f, plan))
                if (!plan.points[j].scene.analysis.enabled || !plan.points[j].scene.analysis.needs_theta_middle)
                    throw ConfigError(where + ".theta_inf_from = \"" + f.theta_inf_from + "\": its point " +
                                      plan.points[j].label +
                                      " does not measure theta_middle: expected a sweep of slabs with "
                                      "analysis.needs [\"theta_middle\"]");
        }
        if (f.kind != FigureKind::profiles && xs.size() < 2)
            warnings.push_back(where + ": its points share one value of " + figure_kind_x(f.kind) +
                               ", so it shows one x");
    }
    for (auto& w : check_shortcuts(set, plan)) warnings.push_back(std::move(w));
    check_repeats(set, plan);
    return warnings;
}

std::pair<double, double> anchored_zeta_m(const RunResult& half_drum, const RunResult& slab,
                                          const std::string& slab_label, std::string* why) {
    const ValueErr z = anchored_zeta(half_drum, slab, slab_label, why);
    return {z.value, z.err};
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
    v["regime"] = r.regime;
    v["wall_speed_ratio"] = pick(r.wall_speed_ratio);
    v["warnings"] = r.warnings;
    v["particles"] = r.particles;
    v["simulated_s"] = r.simulated_s;
    v["steps"] = r.steps;
    return v;
}

FigureData figure_data(const FigureSpec& f, const Plan& plan, const std::vector<PointOutcome>& outcomes) {
    FigureData d;
    d.id = f.id;
    d.kind = figure_kind_name(f.kind);
    d.title = f.title.empty() ? default_title(f.kind) : f.title;
    d.x_title = x_title_of(f.kind);
    d.y_title = y_title_of(f.kind);
    d.x_log = f.kind == FigureKind::theta_g || f.kind == FigureKind::zeta_r_vs_g;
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

    if (f.kind == FigureKind::tradeoff) return tradeoff_figure(f, plan, outcomes);
    if (f.kind == FigureKind::images) {
        for (auto i : good) {
            for (const ResultRender& rr : outcomes[i].result.renders) {
                if (std::find(f.views.begin(), f.views.end(), rr.view) == f.views.end()) continue;
                for (const std::string& file : rr.files)
                    if (file.size() > 4 && file.compare(file.size() - 4, 4, ".png") == 0 &&
                        file.find('*') == std::string::npos)
                        d.images.push_back({plan.points[i].label, rr.view, outcomes[i].dir + "/" + file});
            }
        }
        d.empty = d.images.empty();
        if (d.empty) d.notes.push_back("no point rendered an image (no snapshots in the measurement?)");
        return d;
    }

    if (f.kind == FigureKind::profiles) {
        int c = 0;
        for (auto i : good) {
            const RunResult& r = outcomes[i].result;
            if (!r.has_profile) {
                d.notes.push_back(plan.points[i].label + ": no Theta(z) profile in its result");
                continue;
            }
            const Colour col = kPalette[c++ % 6];
            FigureSeries s{plan.points[i].label, "simulation", {}, {}, {}, false, col};
            for (const auto& p : r.profile_raw) {
                s.x.push_back(100 * p.z_m);
                s.y.push_back(p.theta_deg);
                s.err.push_back(p.err_deg);
            }
            d.series.push_back(s);
            const double ti = r.fit.theta_inf_deg.value, dt = r.fit.delta_theta_deg.value, zeta = r.fit.zeta_m.value;
            const double law_l = r.fit.length_m;
            const double length = plan.points[i].scene.drum.length_m;
            if (f.theory && std::isfinite(ti) && std::isfinite(dt) && std::isfinite(zeta) && std::isfinite(law_l)) {
                d.series.push_back(
                    curve("fit: Theta_inf " + fmt(ti) + ", dTheta " + fmt(dt) + " deg, zeta " + fmt(100 * zeta) + " cm",
                          "fit", 0, 100 * length, col,
                          [&](double zc) { return profile_model(zc / 100, law_l, ti, dt, zeta); }));
            } else if (r.fit.present) {
                d.notes.push_back(plan.points[i].label + ": no profile law drawn: " +
                                  (r.fit.zeta_note.empty() ? std::string("fit failed") : r.fit.zeta_note));
            }
        }
        d.empty = d.series.empty();
        return d;
    }

    // Curves against x: the measured series.
    const bool theta_kind = f.kind == FigureKind::theta_omega || f.kind == FigureKind::theta_d ||
                            f.kind == FigureKind::theta_g || f.kind == FigureKind::theta_wall_friction;
    if (theta_kind) {
        FigureSeries endcap{"simulation: end caps", "simulation", {}, {}, {}, false, kEndcap};
        FigureSeries middle{"simulation: middle", "simulation", {}, {}, {}, false, kMiddle};
        for (auto i : good) {
            const double x = x_of(f.kind, plan.points[i]);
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
    } else {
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
            const double scale =
                f.kind == FigureKind::zeta_d_vs_d_r ? p.scene.grains.diameter_m : p.scene.drum.radius_m;
            const double r_key = one_radius_zeta(f.kind) ? 0.0 : p.scene.drum.radius_m;
            auto it = by_r.find(r_key);
            if (it == by_r.end()) {
                const std::string name =
                    one_radius_zeta(f.kind) ? "simulation" : "simulation: R = " + fmt(100 * r_key) + " cm";
                it = by_r.emplace(r_key, FigureSeries{name, "simulation", {}, {}, {}, false, kPalette[by_r.size() % 6]})
                         .first;
            }
            it->second.x.push_back(x_of(f.kind, p));
            it->second.y.push_back(z.value / scale);
            it->second.err.push_back(std::isfinite(z.err) ? z.err / scale : NAN);
            it->second.in_fit.push_back(result.has_dynamic_angle());
            if (!result.has_dynamic_angle())
                d.notes.push_back(p.label + ": regime \"" + result.regime_text() + "\": drawn, left out of the fits");
        }
        for (auto& [r, s] : by_r) d.series.push_back(s);
    }
    d.empty = d.series.empty();
    if (d.empty) d.notes.insert(d.notes.begin(), "none of the points measured what this figure shows");

    // Fits and theory over the simulated x range.
    const auto [x0, x1] = x_span(d);
    const std::vector<FigureSeries> measured = d.series;
    if (f.theory && !d.empty) {
        if (f.kind == FigureKind::theta_omega) {
            for (const auto& s : measured) {
                const Series in = fit_input(s);
                if (distinct_x(in) < 3) {
                    d.notes.push_back("quadratic fit of \"" + s.name + "\" needs 3 speeds, has " +
                                      distinct_text(in, "speeds"));
                    continue;
                }
                const FitResult fr = fit_quadratic(in);
                if (!fr.converged && fr.value.empty()) continue;
                const std::string where = s.name.substr(s.name.find(':') + 2);
                d.fits.push_back(fit_json("quadratic, " + where, "Theta = Theta_c + alpha Omega^2 (Omega in rpm)",
                                          {"Theta_c_deg", "alpha_deg_per_rpm2"}, fr, in.x.size()));
                d.series.push_back(curve("fit: Theta_c + alpha Omega^2, " + where, "fit", x0, x1, lighter(s.colour),
                                         [&](double x) { return quadratic_model(x, fr.value); }));
            }
            std::set<double> radii;
            for (auto i : good) radii.insert(plan.points[i].scene.drum.radius_m);
            if (radii.size() == 1) {
                const double r = *radii.begin();
                d.series.push_back(curve("theory: Zik et al., the paper's c and mu, R = " + fmt(100 * r) + " cm",
                                         "theory", std::min(x0, 0.0), x1, kTheory,
                                         [&](double x) { return zik_theta_deg(rpm_to_rad_s(x), r); }));
            } else {
                d.notes.push_back("Zik theory not drawn: its points have " + std::to_string(radii.size()) +
                                  " drum radii");
            }
        } else if (f.kind == FigureKind::theta_d) {
            for (const auto& s : measured) {
                const Series in = fit_input(s);
                if (distinct_x(in) < 4) {
                    d.notes.push_back("arctan fit of \"" + s.name + "\" needs 4 diameters, has " +
                                      distinct_text(in, "diameters"));
                    continue;
                }
                const FitResult fr = fit_arctan(in);
                if (fr.value.size() != 3) continue;
                const std::string where = s.name.substr(s.name.find(':') + 2);
                d.fits.push_back(fit_json("arctan, " + where, "Theta = a + b atan(d / d0) (d in mm)",
                                          {"a_deg", "b_deg", "d0_mm"}, fr, in.x.size()));
                // An arctan whose knee lies far outside the data is a straight line in disguise:
                // its parameters trade off against each other and mean nothing.
                const double d0 = std::abs(fr.value[2]);
                if (!(d0 >= in.x.front() / 3 && d0 <= 3 * in.x.back())) {
                    d.fits.back()["degenerate"] = true;
                    d.notes.push_back("arctan fit of \"" + s.name + "\" is degenerate (d0 = " + fmt(fr.value[2]) +
                                      " mm, outside " + fmt(in.x.front() / 3) + "-" + fmt(3 * in.x.back()) +
                                      " mm): the points show no saturation in d; its parameters mean nothing, its "
                                      "curve is not drawn");
                    continue;
                }
                d.series.push_back(curve("fit: a + b atan(d/d0), " + where, "fit", x0, x1, lighter(s.colour),
                                         [&](double x) { return arctan_model(x, fr.value); }));
            }
        } else if (f.kind == FigureKind::zeta_r_vs_d_r) {
            FigureSeries all{"all", "simulation", {}, {}, {}, false, {}};
            for (const auto& s : measured) {
                all.x.insert(all.x.end(), s.x.begin(), s.x.end());
                all.y.insert(all.y.end(), s.y.begin(), s.y.end());
                all.err.insert(all.err.end(), s.err.begin(), s.err.end());
                all.in_fit.insert(all.in_fit.end(), s.in_fit.begin(), s.in_fit.end());
            }
            const Series in = fit_input(all);
            if (distinct_x(in) < 4) {
                d.notes.push_back("piecewise fit needs 4 values of d/R with zeta, has " + distinct_text(in, "values"));
            } else {
                const FitResult fr = fit_zeta_piecewise(in);
                if (fr.value.size() == 3) {
                    d.fits.push_back(fit_json("piecewise", "zeta/R = alpha + beta max(0, d/R - d_c/R)",
                                              {"alpha", "beta", "dc_over_R"}, fr, in.x.size()));
                    if (fr.value[2] < in.x.front() || fr.value[2] > in.x.back())
                        d.notes.push_back("the piecewise fit's d_c/R = " + fmt(fr.value[2]) +
                                          " lies outside the points' d/R (" + fmt(in.x.front()) + "-" +
                                          fmt(in.x.back()) + "): the data do not locate the kink");
                    d.series.push_back(curve("fit: alpha + beta max(0, d/R - d_c/R)", "fit", x0, x1, kTheory,
                                             [&](double x) { return zeta_piecewise_model(x, fr.value); }));
                }
            }
        } else if (one_radius_zeta(f.kind)) {
            // The paper: zeta "did not vary when the length of the drum or the rotation speed was
            // changed" and "did not change when ... the gravitational constant was changed by more
            // than one order of magnitude". A level and a change per decade test that on repose's
            // points; one level's chi^2 says whether a constant holds them.
            const bool by_g = f.kind == FigureKind::zeta_r_vs_g;
            const std::string xname = by_g ? "g" : "Omega", unit = by_g ? "m/s^2" : "rpm";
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
                                            {"c", "s_per_decade"}, trend, in.x.size());
                j["x0"] = centre;
                d.fits.push_back(j);
                d.fits.push_back(fit_json("one level", "zeta/R = c (the weighted mean)", {"c"}, level, in.x.size()));
                const double s_err = trend.error.size() == 2 ? trend.error[1] : NAN;
                const double pull = s_err > 0 ? trend.value[1] / s_err : NAN;
                d.notes.push_back("zeta/R changes by " + fmt(trend.value[1], 2) + " +- " + fmt(s_err, 2) +
                                  " per decade of " + xname + ", " + fmt(pull, 2) +
                                  " sigma from no change (the paper found none); one level, " + fmt(level.value[0]) +
                                  ", has chi^2 " + fmt(level.chi2) + " over " + std::to_string(level.dof) +
                                  " degrees of freedom");
                d.series.push_back(curve(
                    "fit: c + s log10(" + xname + " / " + fmt(centre) + ")", "fit", x0, x1, kTheory,
                    [&](double x) { return log_trend_model(x, trend.value, centre); }, d.x_log));
            }
        }
    }
    if (f.paper) {
        switch (f.kind) {
            case FigureKind::theta_omega:
                add_paper(d, "fig_fit",
                          {{"simulation", "paper: simulation (fig. fit)"},
                           {"experiment_MRI", "paper: MRI experiment (fig. fit)"}});
                add_paper(d, "fig_mri", {{"nonMRI_endcap", "paper: experiment, end cap (fig. mri)"}}, 1.0, 2);
                compare_with_paper(d, {{"simulation: middle", "paper: simulation (fig. fit)"},
                                       {"simulation: middle", "paper: MRI experiment (fig. fit)"},
                                       {"simulation: end caps", "paper: experiment, end cap (fig. mri)"}});
                break;
            case FigureKind::theta_d:
                add_paper(d, "fig_angle",
                          {{"end_cap", "paper: simulation, end cap (fig. angle)"},
                           {"middle", "paper: simulation, middle (fig. angle)"}});
                compare_with_paper(d, {{"simulation: end caps", "paper: simulation, end cap (fig. angle)"},
                                       {"simulation: middle", "paper: simulation, middle (fig. angle)"}});
                compare_delta_theta_with_paper(d);
                break;
            case FigureKind::zeta_r_vs_d_r:
                add_paper(d, "fig_range",
                          {{"R_3.5cm", "paper: R = 3.5 cm"},
                           {"R_7cm", "paper: R = 7 cm"},
                           {"R_10.5cm", "paper: R = 10.5 cm"},
                           {"line_zeta_0.28R", "paper: zeta = 0.28 R"}});
                compare_with_paper(d, {{"simulation: R = 3.5 cm", "paper: R = 3.5 cm"},
                                       {"simulation: R = 7 cm", "paper: R = 7 cm"},
                                       {"simulation: R = 10.5 cm", "paper: R = 10.5 cm"}});
                break;
            case FigureKind::zeta_d_vs_d_r:
                // The paper's axis is labelled 10x too small (see data/paper/README.md): drawn x 10.
                add_paper(d, "fig_range3",
                          {{"R_3.5cm", "paper x 10: R = 3.5 cm"},
                           {"R_7cm", "paper x 10: R = 7 cm"},
                           {"R_10.5cm", "paper x 10: R = 10.5 cm"},
                           {"fit_exp", "paper x 10: its fit"}},
                          10.0);
                d.notes.push_back(
                    "the paper's zeta/d points are drawn x 10: its axis label is 10x too small (data/paper/README.md)");
                compare_with_paper(d, {{"simulation: R = 3.5 cm", "paper x 10: R = 3.5 cm"},
                                       {"simulation: R = 7 cm", "paper x 10: R = 7 cm"},
                                       {"simulation: R = 10.5 cm", "paper x 10: R = 10.5 cm"}});
                break;
            case FigureKind::zeta_r_vs_omega:
                // The paper shows no zeta at other speeds, only says it did not vary: its level
                // for d < d_c (fig. range's line) drawn across the speeds.
                for (const PaperSeries& ps : paper_series("fig_range"))
                    if (ps.name == "line_zeta_0.28R" && !ps.y.empty() && !d.empty) {
                        const double paper_level = ps.y.front();
                        d.series.push_back(curve("paper: zeta = " + fmt(paper_level, 2) +
                                                     " R (fig. range's line, d < d_c; no change with Omega)",
                                                 "paper", x0, x1, kPaper[0],
                                                 [paper_level](double) { return paper_level; }));
                    }
                break;
            case FigureKind::theta_g:
            case FigureKind::zeta_r_vs_g: {
                FigureSeries s{"paper: simulation, middle (table gravity)", "paper", {}, {}, {}, false, kPaper[0]};
                for (const auto& row : paper_gravity_table()) {
                    s.x.push_back(row.g_m_s2);
                    s.y.push_back(f.kind == FigureKind::theta_g ? row.theta_deg : row.zeta_over_r);
                }
                d.series.push_back(s);
                compare_with_paper(d, {{"simulation: middle", s.name}, {"simulation", s.name}});
                break;
            }
            default: break;
        }
        add_paper_fit_comparisons(d, f.kind, measured);
    }
    return d;
}

}  // namespace repose
