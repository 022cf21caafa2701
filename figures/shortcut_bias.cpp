#include "shortcut_bias.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "results/json_numbers.hpp"
#include "figures/comma_list.hpp"
#include "figures/figure_data.hpp"
#include "results/run_result.hpp"
#include "figures/weighted_mean.hpp"
#include "scene/scene_json.hpp"
#include "scene/json_reader.hpp"
#include "figures/figure_plan.hpp"

namespace repose {

namespace {

std::vector<std::size_t> selected(const PointSelection& s, const Plan& plan) {
    FigureSpec f;
    f.sweeps = {s.sweep};
    f.at = s.at;
    return figure_points(f, plan);
}

std::string selection_text(const PointSelection& s) {
    return "sweep \"" + s.sweep + "\"" + (s.at.empty() ? std::string() : " at " + s.at.dump());
}

// The one point a selection names, or ConfigError naming `where`.
std::size_t one_point(const PointSelection& s, const Plan& plan, const std::string& where) {
    const auto pts = selected(s, plan);
    if (pts.size() == 1) return pts[0];
    std::string labels;
    for (std::size_t k = 0; k < pts.size() && k < 4; ++k) labels += (k ? "; " : "") + plan.points[pts[k]].label;
    if (pts.size() > 4) labels += "; ...";
    throw ConfigError(where + ": " + selection_text(s) + " selects " + std::to_string(pts.size()) + " points" +
                      (pts.empty() ? std::string() : " (" + labels + ")") +
                      ": expected exactly one (narrow it with \"at\")");
}

bool needs_caps(const std::string& quantity) { return quantity != "theta_middle"; }

void check_measures(const PlannedPoint& p, const std::string& quantity, const std::string& where) {
    if (!p.scene.analysis.enabled)
        throw ConfigError(where + ": its point " + p.label +
                          " does not run the angle meter (analysis.enabled = false)");
    if (needs_caps(quantity) && p.scene.drum.periodic_axis)
        throw ConfigError(where + ": its point " + p.label + " is a periodic slab, which has no end caps to measure " +
                          quantity + ": expected a drum with caps or a mirrored half drum");
    if (quantity == "theta_inf" && !p.scene.analysis.needs_profile)
        throw ConfigError(where + ": its point " + p.label +
                          " does not fit the profile (analysis.needs has no \"profile\"), which theta_inf is the "
                          "plateau of");
}

struct Measured {
    double value = NAN, err = NAN;
    std::string why;  // when value is NaN
};

// q of one result, in the unit the report shows (deg, or cm for zeta).
Measured quantity_of(const RunResult& r, const std::string& q, const RunResult* slab, const std::string& slab_label) {
    Measured m;
    if (q == "zeta_anchored") {
        if (slab) {
            const auto [z, z_err] = anchored_zeta_m(r, *slab, slab_label, &m.why);
            m.value = 100 * z, m.err = 100 * z_err;
        }
    } else {
        const ResultEstimate e = r.quantity(q);
        m.value = e.value, m.err = e.err;
    }
    if (!std::isfinite(m.value) && m.why.empty()) m.why = "its result has no " + q;
    return m;
}

// Why an outcome gives no number: "not finished yet: ...", "failed: ...", or "".
std::string unusable(const PointOutcome& o) {
    if (o.ok) return "";
    return o.pending ? "not finished yet: " + o.message : "failed: " + o.message;
}

// The (shortcut, reference) point pairs of a shortcut: its one point and its reference's, or,
// with "match", each shortcut point and the one reference point with its values of the keys.
// Refuses (ConfigError naming `where`) what does not pair exactly.
std::vector<std::pair<std::size_t, std::size_t>> point_pairs(const ShortcutSpec& s, const Plan& plan,
                                                             const std::string& where) {
    if (s.match.empty()) {
        const std::size_t i = one_point(s.shortcut, plan, where + ".shortcut");
        const std::size_t j = one_point(s.reference, plan, where + ".reference");
        if (i == j)
            throw ConfigError(where + ".reference: selects the shortcut's own point (" + plan.points[i].label +
                              "): expected the point without the shortcut");
        return {{i, j}};
    }
    const auto takers = selected(s.shortcut, plan), references = selected(s.reference, plan);
    if (takers.empty()) throw ConfigError(where + ".shortcut: " + selection_text(s.shortcut) + " selects no point");
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t i : takers) {
        std::vector<std::size_t> partners;
        for (std::size_t j : references) {
            bool same = true;
            for (const auto& key : s.match) {
                const nlohmann::json a = scene_value(plan.points[i], key);
                if (a.is_null())
                    throw ConfigError(where + ".match: \"" + key + "\" is not a key of the scene of " +
                                      plan.points[i].label + ": expected a scene key path such as grains.diameter_m");
                same = same && json_values_match(a, scene_value(plan.points[j], key));
            }
            if (same) partners.push_back(j);
        }
        if (partners.size() != 1)
            throw ConfigError(where + ".reference: " + selection_text(s.reference) + " has " +
                              std::to_string(partners.size()) + " points with the " + comma_list(s.match) + " of " +
                              plan.points[i].label + ": expected exactly one to pair it with");
        if (partners[0] == i)
            throw ConfigError(where + ".reference: pairs " + plan.points[i].label +
                              " with itself: expected the point without the shortcut");
        pairs.push_back({i, partners[0]});
    }
    return pairs;
}

using PairBias = ShortcutBias::Pair;

// One pair's bias: with - without, the two runs' errors in quadrature (they are independent).
void take_difference(PairBias& b) {
    b.bias = b.shortcut - b.reference;
    const double e2 = (std::isfinite(b.shortcut_err) ? b.shortcut_err * b.shortcut_err : 0) +
                      (std::isfinite(b.reference_err) ? b.reference_err * b.reference_err : 0);
    b.bias_err = e2 > 0 ? std::sqrt(e2) : NAN;
    b.sigma = e2 > 0 ? b.bias / b.bias_err : NAN;
    b.state = "measured";
}

}  // namespace

std::vector<std::string> check_shortcuts(const FigureSet& set, const Plan& plan) {
    std::vector<std::string> warnings;
    for (std::size_t k = 0; k < set.shortcuts.size(); ++k) {
        const ShortcutSpec& s = set.shortcuts[k];
        const std::string where = "shortcuts[" + std::to_string(k) + "] (\"" + s.name + "\")";
        const std::string& reference_quantity = s.reference_quantity.empty() ? s.quantity : s.reference_quantity;
        if (s.reference_result.empty()) {
            for (const auto& [i, j] : point_pairs(s, plan, where)) {
                check_measures(plan.points[i], s.quantity, where + ".shortcut");
                check_measures(plan.points[j], reference_quantity, where + ".reference");
            }
        } else {
            check_measures(plan.points[one_point(s.shortcut, plan, where + ".shortcut")], s.quantity,
                           where + ".shortcut");
            const std::string key = where + ".reference_result = \"" + s.reference_result + "\"";
            std::error_code ec;
            if (!std::filesystem::exists(s.reference_result, ec)) {
                warnings.push_back(key + ": not there yet: the bias is shown once its run has finished");
            } else {
                const std::string why = kept_result_problem(read_json_file(s.reference_result), true);
                if (!why.empty()) throw ConfigError(key + ": " + why);
            }
        }
        if (s.quantity == "zeta_anchored") {
            std::vector<std::pair<const PointSelection*, std::string>> anchors = {{&s.anchor, ".anchor"}};
            if (!s.reference_anchor.sweep.empty()) anchors.push_back({&s.reference_anchor, ".reference_anchor"});
            for (const auto& [selection, key] : anchors) {
                const PlannedPoint& a = plan.points[one_point(*selection, plan, where + key)];
                if (!a.scene.drum.periodic_axis || !a.scene.analysis.enabled || !a.scene.analysis.needs_theta_middle)
                    throw ConfigError(where + key + ": its point " + a.label +
                                      " is not a periodic slab that measures theta_middle: expected one");
            }
        }
    }
    return warnings;
}

namespace {

// The bias of one pair: shortcut point i against reference point j (or the kept run's
// document when j is npos).
PairBias pair_bias(const ShortcutSpec& s, const Plan& plan, const std::vector<PointOutcome>& outcomes, std::size_t i,
                   std::size_t j) {
    PairBias b;
    b.shortcut_label = plan.points[i].label;
    std::string why = unusable(outcomes[i]);
    RunResult reference;
    if (j != std::size_t(-1)) {
        b.reference_label = plan.points[j].label;
        if (why.empty()) why = unusable(outcomes[j]).empty() ? "" : "its reference " + unusable(outcomes[j]);
        reference = outcomes[j].result;
    } else {
        b.reference_label = s.reference_result;
        try {
            reference = read_run_result(read_json_file(s.reference_result));
        } catch (const std::exception& e) {
            if (why.empty()) why = std::string("its reference result: ") + e.what();
        }
    }
    // zeta_anchored: the slab of each side (the reference's is the shortcut's unless named).
    RunResult slab, reference_slab;
    std::string slab_label, reference_slab_label;
    const std::string& reference_quantity = s.reference_quantity.empty() ? s.quantity : s.reference_quantity;
    const bool anchored = s.quantity == "zeta_anchored";
    if (why.empty() && anchored) {
        const std::size_t a = selected(s.anchor, plan).at(0);
        const std::size_t ra = s.reference_anchor.sweep.empty() ? a : selected(s.reference_anchor, plan).at(0);
        slab_label = plan.points[a].label, reference_slab_label = plan.points[ra].label;
        if (!unusable(outcomes[a]).empty())
            why = "its anchor " + unusable(outcomes[a]);
        else if (!unusable(outcomes[ra]).empty())
            why = "its reference's anchor " + unusable(outcomes[ra]);
        else
            slab = outcomes[a].result, reference_slab = outcomes[ra].result;
    }
    if (why.empty()) {
        const RunResult &with = outcomes[i].result, &without = reference;
        const Measured m = quantity_of(with, s.quantity, anchored ? &slab : nullptr, slab_label);
        const Measured r = quantity_of(without, reference_quantity,
                                       anchored && reference_quantity == "zeta_anchored" ? &reference_slab : nullptr,
                                       reference_slab_label);
        b.shortcut = m.value, b.shortcut_err = m.err, b.reference = r.value, b.reference_err = r.err;
        std::vector<std::string> not_repose;
        if (!with.has_dynamic_angle()) not_repose.push_back("the shortcut's point is " + with.regime_text());
        if (!without.has_dynamic_angle()) not_repose.push_back("its reference is " + without.regime_text());
        if (!not_repose.empty())
            b.caution =
                comma_list(not_repose) + ": not a dynamic angle of repose, so this bias is not one of the model";
        if (!std::isfinite(m.value))
            why = "not measured: the shortcut's point: " + m.why;
        else if (!std::isfinite(r.value))
            why = "not measured: the reference: " + r.why;
    }
    if (why.empty())
        take_difference(b);
    else
        b.state = why;
    return b;
}

}  // namespace

std::vector<ShortcutBias> shortcut_biases(const FigureSet& set, const Plan& plan,
                                          const std::vector<PointOutcome>& outcomes) {
    std::vector<ShortcutBias> out;
    for (const ShortcutSpec& s : set.shortcuts) {
        ShortcutBias b;
        b.name = s.name, b.affects = s.affects, b.match = s.match;
        b.quantity = s.quantity + (s.reference_quantity.empty() ? "" : " against " + s.reference_quantity);
        b.unit = s.quantity == "zeta" || s.quantity == "zeta_anchored" ? "cm" : "deg";
        if (s.match.empty()) {  // one point against one point or a kept run (check_shortcuts: valid)
            const std::size_t i = selected(s.shortcut, plan).at(0);
            const std::size_t j = s.reference_result.empty()
                                      ? point_pairs(s, plan, "shortcut \"" + s.name + "\"").at(0).second
                                      : std::size_t(-1);
            const PairBias one = pair_bias(s, plan, outcomes, i, j);
            b.shortcut_label = one.shortcut_label, b.reference_label = one.reference_label;
            b.shortcut = one.shortcut, b.shortcut_err = one.shortcut_err;
            b.reference = one.reference, b.reference_err = one.reference_err;
            b.bias = one.bias, b.bias_err = one.bias_err, b.state = one.state, b.caution = one.caution;
        } else {
            // Several pairs: each bias, and their inverse-variance mean (a pair without an error
            // bar leaves the mean unweighted). chi^2/n about the mean says whether one bias
            // describes them all.
            std::vector<ResultEstimate> weighted;
            double sum = 0;
            std::size_t n = 0, not_yet = 0;
            for (const auto& [i, j] : point_pairs(s, plan, "shortcut \"" + s.name + "\"")) {
                b.pairs.push_back(pair_bias(s, plan, outcomes, i, j));
                const PairBias& one = b.pairs.back();
                if (one.state != "measured") {
                    ++not_yet;
                    continue;
                }
                if (!one.caution.empty()) {
                    ++b.pairs_left_out;
                    continue;
                }
                ++n, sum += one.bias;
                if (std::isfinite(one.bias_err) && one.bias_err > 0) weighted.push_back({one.bias, one.bias_err});
            }
            b.shortcut_label = std::to_string(b.pairs.size()) + " points of " + selection_text(s.shortcut);
            b.reference_label = selection_text(s.reference) + ", paired by " + comma_list(s.match);
            if (b.pairs_left_out)
                b.caution =
                    std::to_string(b.pairs_left_out) + " measured pair" + (b.pairs_left_out > 1 ? "s" : "") +
                    " left out of the mean: not a dynamic angle of repose (ill-defined, centrifugal or slipping)";
            if (n == 0 && b.pairs_left_out) {
                b.state = "not measured: every finished pair is left out (" + b.caution + ")";
            } else if (n == 0) {
                b.state = "not measured yet: none of its " + std::to_string(b.pairs.size()) + " pairs has finished";
            } else {
                b.pairs_measured = n;
                if (weighted.size() == n) {
                    const WeightedMean m = inverse_variance_mean(weighted);
                    b.bias = m.mean, b.bias_err = m.err, b.chi2_per_pair = m.chi2_per_dof;
                } else {
                    b.bias = sum / double(n);
                }
                b.state = "measured";
                if (not_yet) b.shortcut_label += " (" + std::to_string(n) + " measured so far)";
            }
        }
        if (b.state == "measured" && std::isfinite(b.bias_err) && b.bias_err > 0) b.sigma = b.bias / b.bias_err;
        out.push_back(std::move(b));
    }
    return out;
}

nlohmann::json shortcut_json(const ShortcutBias& b) {
    nlohmann::json j = {
        {"name", b.name},
        {"quantity", b.quantity},
        {"unit", b.unit},
        {"shortcut",
         {{"point", b.shortcut_label}, {"value", json_number(b.shortcut)}, {"err", json_number(b.shortcut_err)}}},
        {"reference",
         {{"point", b.reference_label}, {"value", json_number(b.reference)}, {"err", json_number(b.reference_err)}}},
        {"bias", json_number(b.bias)},
        {"bias_err", json_number(b.bias_err)},
        {"sigma", json_number(b.sigma)},
        {"state", b.state},
        {"affects", b.affects}};
    if (!b.caution.empty()) j["caution"] = b.caution;
    if (!b.match.empty()) {
        j["match"] = b.match;
        j["pairs_measured"] = b.pairs_measured;
        j["pairs_left_out"] = b.pairs_left_out;
        j["chi2_per_pair"] = json_number(b.chi2_per_pair);
        j["pairs"] = nlohmann::json::array();
        for (const auto& p : b.pairs)
            j["pairs"].push_back({{"shortcut",
                                   {{"point", p.shortcut_label},
                                    {"value", json_number(p.shortcut)},
                                    {"err", json_number(p.shortcut_err)}}},
                                  {"reference",
                                   {{"point", p.reference_label},
                                    {"value", json_number(p.reference)},
                                    {"err", json_number(p.reference_err)}}},
                                  {"bias", json_number(p.bias)},
                                  {"bias_err", json_number(p.bias_err)},
                                  {"sigma", json_number(p.sigma)},
                                  {"state", p.state}});
        for (std::size_t k = 0; k < b.pairs.size(); ++k)
            if (!b.pairs[k].caution.empty()) j["pairs"][k]["caution"] = b.pairs[k].caution;
    }
    return j;
}

std::vector<std::string> shortcut_notes(const FigureSpec& f, const Plan& plan,
                                        const std::vector<ShortcutBias>& biases) {
    std::vector<std::string> notes;
    const auto pts = figure_points(f, plan);
    for (const ShortcutBias& b : biases) {
        std::string takers;
        for (const auto& sweep : b.affects) {
            bool drawn = false;
            for (std::size_t i : pts)
                for (const auto& s : plan.points[i].sweeps) drawn = drawn || s == sweep;
            if (drawn) takers += (takers.empty() ? "" : ", ") + sweep;
        }
        if (takers.empty()) continue;
        char text[256];
        if (b.state == "measured")
            std::snprintf(text, sizeof text, "%+.3g +- %.2g %s (%+.1f sigma)", b.bias, b.bias_err, b.unit.c_str(),
                          b.sigma);
        std::string note = "shortcut \"" + b.name + "\" (points of " + takers + "): bias of " + b.quantity + " " +
                           (b.state == "measured" ? std::string(text) + ", measured at " + b.shortcut_label +
                                                        " against " + b.reference_label
                                                  : "not measured yet (" + b.state + ")");
        if (b.state == "measured" && !b.caution.empty()) note += " (" + b.caution + ")";
        notes.push_back(note);
    }
    return notes;
}

}  // namespace repose
