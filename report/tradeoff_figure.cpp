// The speed-accuracy figure: each point's error in one quantity against one accurate
// reference run of the same set, plotted against its cost, with the Pareto front (the
// points that no other point beats on both). Cost is in particle-steps (grains x steps of
// the rotating phases), which the machine does not change; wall seconds are in the report's
// cost table.
#include <algorithm>
#include <cmath>
#include <map>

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
    const auto refs = figure_points(ref_spec, plan);
    if (refs.size() != 1 || !outcomes[refs[0]].ok) {
        d.notes.push_back("the reference run failed or is missing: no errors to show" +
                          (refs.size() == 1 ? ": " + outcomes[refs[0]].message : std::string()));
        return d;
    }
    const std::size_t ref = refs[0];
    const Measured r = quantity_of(outcomes[ref].result, f.quantity);
    if (!std::isfinite(r.value)) {
        d.notes.push_back("the reference run did not measure " + f.quantity + ": no errors to show");
        return d;
    }
    const double ref_err = std::isfinite(r.err) ? r.err : 0.0;

    // Points by the first of the figure's sweeps they belong to: one series per knob.
    std::map<std::string, FigureSeries> by_knob;
    std::vector<std::string> knob_order;
    struct Pt {
        double cost, error;
        std::size_t index;
    };
    std::vector<Pt> all;
    for (std::size_t i : figure_points(f, plan)) {
        if (i == ref) continue;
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
        const Measured m = quantity_of(outcomes[i].result, f.quantity);
        const double cost = cost_of(outcomes[i].result);
        nlohmann::json row = {{"point", p.label}, {"particle_steps", cost}};
        if (!std::isfinite(m.value) || !std::isfinite(cost)) {
            row["note"] = f.quantity + " not measured";
            d.table.push_back(row);
            d.notes.push_back(p.label + ": " + f.quantity + " not measured, not drawn");
            continue;
        }
        const double error = std::abs(m.value - r.value);
        const double err = std::sqrt((std::isfinite(m.err) ? m.err * m.err : 0.0) + ref_err * ref_err);
        if (!by_knob.count(knob)) {
            knob_order.push_back(knob);
            by_knob[knob] = FigureSeries{"knob: " + knob, "simulation", {}, {}, {}, false, kColours[(knob_order.size() - 1) % 8]};
        }
        FigureSeries& s = by_knob[knob];
        s.x.push_back(cost / 1e9);
        s.y.push_back(error);
        s.err.push_back(err);
        row["value"] = m.value;
        row["err"] = json_number(m.err);
        row["error_vs_reference"] = error;
        row["error_err"] = err;
        d.table.push_back(row);
        all.push_back({cost, error, d.table.size() - 1});
    }
    for (const auto& k : knob_order) d.series.push_back(by_knob[k]);
    d.series.push_back({"reference (its own error bar)", "simulation", {cost_of(outcomes[ref].result) / 1e9}, {0.0}, {ref_err}, false, {0, 0, 0}});
    d.table.push_back({{"point", "reference: " + plan.points[ref].label},
                       {"particle_steps", cost_of(outcomes[ref].result)},
                       {"value", r.value},
                       {"err", ref_err},
                       {"error_vs_reference", 0.0},
                       {"pareto", nullptr}});
    // The Pareto front: by cost, each point that is more accurate than every cheaper one.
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
    return d;
}

}  // namespace repose
