// The speed-accuracy figure: each point's error in one quantity against one accurate
// reference run of the same set, plotted against its cost, with the Pareto front (the
// points that no other point beats on both). With average_each_sweep, each sweep (its runs
// differing only in the seed) is one entry, compared with the reference sweep's mean. Cost is in particle-steps (grains x steps of
// the rotating phases), which the machine does not change; wall seconds are in the report's
// cost table.
#include <algorithm>
#include <cmath>
#include <map>

#include "engine/scene_json.hpp"
#include "report/figure_data.hpp"
#include "report/json_numbers.hpp"

namespace repose {

namespace {

struct Measured {
    double value = NAN, err = NAN;
};

Measured quantity_of(const nlohmann::json& r, const std::string& q) {
    if (q == "theta_middle") return {number_at(r, {"theta_middle_deg", "value"}), number_at(r, {"theta_middle_deg", "err"})};
    if (q == "theta_endcap") return {number_at(r, {"theta_endcap_deg", "value"}), number_at(r, {"theta_endcap_deg", "err"})};
    if (q == "delta_theta") return {number_at(r, {"fit", "delta_theta_deg"}), number_at(r, {"fit", "delta_theta_err_deg"})};
    return {100 * number_at(r, {"fit", "zeta_m"}), 100 * number_at(r, {"fit", "zeta_err_m"})};  // zeta in cm
}

const char* quantity_title(const std::string& q) {
    if (q == "theta_middle") return "|Theta_middle - reference| (deg)";
    if (q == "theta_endcap") return "|Theta_endcap - reference| (deg)";
    if (q == "delta_theta") return "|dTheta - reference| (deg)";
    return "|zeta - reference| (cm)";
}

// The particle-steps a run cost: its grains times the steps it took (a shared settled bed's
// steps are the bed's, not the point's).
double cost_of(const nlohmann::json& r) { return number_at(r, {"derived", "particles"}) * number_at(r, {"observed", "steps"}); }

constexpr std::array<double, 3> kColours[] = {{0.12, 0.35, 0.75}, {0.80, 0.20, 0.12}, {0.15, 0.60, 0.25}, {0.55, 0.25, 0.65},
                                              {0.90, 0.55, 0.05}, {0.30, 0.30, 0.30}, {0.10, 0.60, 0.65}, {0.65, 0.45, 0.20}};
// One entry of the figure: a point, or (average_each_sweep) the points of one sweep, which
// differ only in their seed. Its value is the mean; its error the larger of the scatter's
// standard error and the propagated block errors, so that three seeds that happen to agree
// do not claim more than their blocks allow.
struct Group {
    std::string name;        // sweep name (averaged) or point label
    std::string knob;        // the series it is drawn in
    std::vector<std::size_t> points;
    Measured value;
    double cost = NAN;
    std::size_t measured = 0;
};

void summarise(Group& g, const std::string& quantity, const std::vector<PointOutcome>& outcomes) {
    double sum = 0, sum_sq = 0, err_sq = 0, cost = 0;
    std::size_t n = 0, with_err = 0;
    for (std::size_t i : g.points) {
        cost += cost_of(outcomes[i].result);
        const Measured m = quantity_of(outcomes[i].result, quantity);
        if (!std::isfinite(m.value)) continue;
        ++n;
        sum += m.value;
        sum_sq += m.value * m.value;
        if (std::isfinite(m.err)) {
            err_sq += m.err * m.err;
            ++with_err;
        }
    }
    g.cost = cost / double(g.points.size());
    g.measured = n;
    if (n == 0) return;
    const double mean = sum / double(n);
    double err = with_err ? std::sqrt(err_sq) / double(with_err) : NAN;
    if (n >= 2) {
        const double sd = std::sqrt(std::max(0.0, (sum_sq - double(n) * mean * mean) / double(n - 1)));
        err = std::isfinite(err) ? std::max(err, sd / std::sqrt(double(n))) : sd / std::sqrt(double(n));
    }
    g.value = {mean, err};
}

}  // namespace

FigureData tradeoff_figure(const FigureSpec& f, const Plan& plan, const std::vector<PointOutcome>& outcomes) {
    FigureData d;
    d.id = f.id;
    d.kind = figure_kind_name(f.kind);
    d.title = f.title.empty() ? "Speed against accuracy: " + f.quantity + " against the reference" : f.title;
    d.x_title = "cost (10^9 particle-steps)";
    d.y_title = quantity_title(f.quantity);
    FigureSpec ref_spec = f;
    ref_spec.sweeps = {f.reference};
    Group ref{f.reference, "reference", figure_points(ref_spec, plan)};
    for (std::size_t i : ref.points)
        if (!outcomes[i].ok) {
            d.notes.push_back("a reference run failed: no errors to show: " + outcomes[i].message);
            return d;
        }
    if (ref.points.empty()) {
        d.notes.push_back("the reference run is missing: no errors to show");
        return d;
    }
    summarise(ref, f.quantity, outcomes);
    const Measured r = ref.value;
    if (!std::isfinite(r.value)) {
        d.notes.push_back("the reference run did not measure " + f.quantity + ": no errors to show");
        return d;
    }
    const double ref_err = std::isfinite(r.err) ? r.err : 0.0;

    // Entries by the first of the figure's sweeps they belong to: one series per knob.
    std::vector<Group> groups;
    std::map<std::string, std::size_t> group_of_sweep;
    for (std::size_t i : figure_points(f, plan)) {
        if (std::find(ref.points.begin(), ref.points.end(), i) != ref.points.end()) continue;
        const PlannedPoint& p = plan.points[i];
        std::string knob = p.sweeps.front();
        for (const auto& s : f.sweeps)
            if (std::find(p.sweeps.begin(), p.sweeps.end(), s) != p.sweeps.end()) {
                knob = s;
                break;
            }
        if (!outcomes[i].ok) {
            d.notes.push_back("point failed, not drawn: " + p.label + ": " + outcomes[i].message);
            ++d.points_failed;
            continue;
        }
        ++d.points;
        if (f.average_each_sweep) {
            auto [it, fresh] = group_of_sweep.emplace(knob, groups.size());
            if (fresh) groups.push_back({knob, knob, {}});
            groups[it->second].points.push_back(i);
        } else {
            groups.push_back({p.label, knob, {i}});
        }
    }

    std::map<std::string, FigureSeries> by_knob;
    std::vector<std::string> knob_order;
    struct Pt {
        double cost, error;
        std::size_t index;
    };
    std::vector<Pt> all;
    auto describe = [&](const Group& g, nlohmann::json& row) {
        const Scene& s = plan.points[g.points.front()].scene;
        row["particle_steps"] = g.cost;
        if (f.average_each_sweep) {
            row["sweep"] = g.name;
            row["runs"] = g.points.size();
            row["preset"] = s.preset;
            row["axial_boundary"] = axial_boundary_name(s.drum);
        }
    };
    for (Group& g : groups) {
        summarise(g, f.quantity, outcomes);
        nlohmann::json row = {{"point", f.average_each_sweep ? g.name + " (mean of " + std::to_string(g.points.size()) + ")" : g.name}};
        describe(g, row);
        if (g.measured == 0 || !std::isfinite(g.cost)) {
            row["note"] = f.quantity + " not measured";
            d.table.push_back(row);
            d.notes.push_back(g.name + ": " + f.quantity + " not measured, not drawn");
            continue;
        }
        const Measured& m = g.value;
        const double bias = m.value - r.value;
        const double err = std::sqrt((std::isfinite(m.err) ? m.err * m.err : 0.0) + ref_err * ref_err);
        if (!by_knob.count(g.knob)) {
            knob_order.push_back(g.knob);
            by_knob[g.knob] = FigureSeries{"knob: " + g.knob, "simulation", {}, {}, {}, false, kColours[(knob_order.size() - 1) % 8]};
        }
        FigureSeries& s = by_knob[g.knob];
        s.x.push_back(g.cost / 1e9);
        s.y.push_back(std::abs(bias));
        s.err.push_back(err);
        row["value"] = m.value;
        row["err"] = json_number(m.err);
        row["bias"] = bias;
        row["error_vs_reference"] = std::abs(bias);
        row["error_err"] = err;
        row["relative_cost"] = g.cost / ref.cost;
        d.table.push_back(row);
        all.push_back({g.cost, std::abs(bias), d.table.size() - 1});
    }
    for (const auto& k : knob_order) d.series.push_back(by_knob[k]);
    d.series.push_back({"reference (its own error bar)", "simulation", {ref.cost / 1e9}, {0.0}, {ref_err}, false, {0, 0, 0}});
    nlohmann::json ref_row = {{"point", "reference: " + (f.average_each_sweep ? ref.name + " (mean of " + std::to_string(ref.points.size()) + ")"
                                                                              : plan.points[ref.points.front()].label)},
                              {"value", r.value},
                              {"err", ref_err},
                              {"error_vs_reference", 0.0},
                              {"relative_cost", 1.0},
                              {"pareto", nullptr}};
    describe(ref, ref_row);
    ref_row["reference"] = true;
    d.table.push_back(ref_row);
    // The Pareto front: by cost, each entry that is more accurate than every cheaper one.
    std::sort(all.begin(), all.end(), [](const Pt& a, const Pt& b) { return a.cost < b.cost || (a.cost == b.cost && a.error < b.error); });
    FigureSeries front{"Pareto front", "fit", {}, {}, {}, true, {0.2, 0.2, 0.2}};
    double best = INFINITY;
    for (const Pt& p : all) {
        const bool on = p.error < best;
        d.table[p.index]["pareto"] = on;
        if (!on) continue;
        best = p.error;
        front.x.push_back(p.cost / 1e9);
        front.y.push_back(p.error);
    }
    if (front.x.size() >= 2) d.series.push_back(front);
    d.empty = all.empty();
    if (d.empty) d.notes.insert(d.notes.begin(), "no point measured " + f.quantity + ": nothing to compare with the reference");
    d.notes.push_back("errors are |value - reference|; their bars combine the point's and the reference's block errors, so an "
                      "error inside its bar is not distinguishable from zero");
    if (f.average_each_sweep)
        d.notes.push_back("each entry is the mean over its sweep's runs (seeds); its error is the larger of the seeds' standard "
                          "error and the runs' block errors combined");
    return d;
}

}  // namespace repose
