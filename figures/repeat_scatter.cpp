#include "repeat_scatter.hpp"

#include <cmath>

#include "results/json_numbers.hpp"
#include "figures/comma_list.hpp"
#include "results/run_result.hpp"
#include "figures/weighted_mean.hpp"
#include "scene/json_reader.hpp"
#include "figures/figure_plan.hpp"

namespace repose {

namespace {

std::vector<std::size_t> repeat_points(const RepeatSpec& r, const Plan& plan) {
    FigureSpec f;
    f.sweeps = r.sweeps;
    return figure_points(f, plan);
}

// The resolved scene without what a repeat may change: its seed, its name (a label the plan
// gives each point) and the settled bed that seed fills.
nlohmann::json without_seed(const PlannedPoint& p) {
    nlohmann::json s = p.resolved;
    s.erase("seed");
    s.erase("name");
    if (s.contains("fill") && s["fill"].is_object()) s["fill"].erase("from_bed");
    return s;
}

}  // namespace

void check_repeats(const FigureSet& set, const Plan& plan) {
    for (std::size_t k = 0; k < set.repeats.size(); ++k) {
        const RepeatSpec& r = set.repeats[k];
        const std::string where = "repeats[" + std::to_string(k) + "] (\"" + r.name + "\")";
        const auto pts = repeat_points(r, plan);
        if (pts.size() < 2)
            throw ConfigError(where + ".sweep: " + comma_list(r.sweeps) + " holds " + std::to_string(pts.size()) +
                              " point" + (pts.size() == 1 ? "" : "s") + ": expected 2 or more seeds of one scene");
        const nlohmann::json first = without_seed(plan.points[pts[0]]);
        for (std::size_t i : pts) {
            const PlannedPoint& p = plan.points[i];
            const nlohmann::json patch = nlohmann::json::diff(first, without_seed(p));
            if (!patch.empty())
                throw ConfigError(where + ": " + p.label + " differs from " + plan.points[pts[0]].label +
                                  " in more than its seed (" + patch[0].value("path", std::string("?")) +
                                  "): expected one scene under several seeds");
            if (!p.scene.analysis.enabled)
                throw ConfigError(where + ": its point " + p.label + " does not run the angle meter");
            if (r.quantity != "theta_middle" && p.scene.drum.periodic_axis)
                throw ConfigError(where + ": its point " + p.label + " is a periodic slab, which has no " + r.quantity +
                                  ": expected a drum with caps or a mirrored half drum");
        }
    }
}

std::vector<RepeatScatter> repeat_scatters(const FigureSet& set, const Plan& plan,
                                           const std::vector<PointOutcome>& outcomes) {
    std::vector<RepeatScatter> out;
    for (const RepeatSpec& spec : set.repeats) {
        RepeatScatter r;
        r.name = spec.name, r.quantity = spec.quantity, r.unit = spec.quantity == "zeta" ? "cm" : "deg";
        std::vector<ResultEstimate> measured;
        for (std::size_t i : repeat_points(spec, plan)) {
            RepeatScatter::Run run;
            run.label = plan.points[i].label;
            const PointOutcome& o = outcomes[i];
            if (!o.ok) {
                run.state = o.pending ? "not finished yet: " + o.message : "failed: " + o.message;
            } else {
                const RunResult& result = o.result;
                const ResultEstimate e = result.quantity(spec.quantity);
                run.value = e.value, run.err = e.err;
                if (!std::isfinite(e.value) || !std::isfinite(e.err) || e.err <= 0)
                    run.state = "not measured: its result has no " + spec.quantity + " with an error bar";
                else if (!result.has_dynamic_angle())
                    run.state = "left out: its regime is " + result.regime_text() + ", not a dynamic angle of repose";
                else
                    run.state = "measured";
            }
            if (run.state == "measured") measured.push_back({run.value, run.err});
            r.runs.push_back(std::move(run));
        }
        r.measured = measured.size();
        if (r.measured < 2) {
            r.state = "not measured yet: " + std::to_string(r.measured) + " of " + std::to_string(r.runs.size()) +
                      " runs measured, 2 needed";
            out.push_back(std::move(r));
            continue;
        }
        const WeightedMean m = inverse_variance_mean(measured);
        r.weighted_mean = m.mean, r.weighted_err = m.err, r.chi2_per_dof = m.chi2_per_dof;
        const double n = double(r.measured);
        double sum = 0, ss = 0, e2 = 0;
        for (const auto& x : measured) sum += x.value, e2 += x.err * x.err;
        for (const auto& x : measured) ss += (x.value - sum / n) * (x.value - sum / n);
        r.sample_sd = std::sqrt(ss / (n - 1));
        r.rms_err = std::sqrt(e2 / n);
        r.state = "measured";
        out.push_back(std::move(r));
    }
    return out;
}

nlohmann::json repeat_json(const RepeatScatter& r) {
    nlohmann::json runs = nlohmann::json::array();
    for (const auto& run : r.runs)
        runs.push_back({{"point", run.label},
                        {"value", json_number(run.value)},
                        {"err", json_number(run.err)},
                        {"state", run.state}});
    return {{"name", r.name},
            {"quantity", r.quantity},
            {"unit", r.unit},
            {"runs", runs},
            {"measured", r.measured},
            {"weighted_mean", json_number(r.weighted_mean)},
            {"weighted_err", json_number(r.weighted_err)},
            {"sample_sd", json_number(r.sample_sd)},
            {"rms_err", json_number(r.rms_err)},
            {"chi2_per_dof", json_number(r.chi2_per_dof)},
            {"state", r.state}};
}

}  // namespace repose
