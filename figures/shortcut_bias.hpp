// A figure set's shortcuts and their measured bias (a shortcut's bias is measured, not
// assumed). Where a cheaper model stands in for the full one (a periodic slab
// for the middle angle, a shortened half drum for the end cap, softened contacts for small
// grains, fewer revolutions), the set names one point that takes the shortcut and one that
// does not (a point of the set or a kept run's result.json); the report puts the difference,
// with its error, in a table and beside every figure that draws a point taking the shortcut.
//
//   bias = q(shortcut) - q(reference),  bias_err = sqrt(err_shortcut^2 + err_reference^2)
//
// (the two runs are independent), sigma = bias / bias_err. zeta_anchored refits both profiles
// with Theta_inf fixed at the same slab, as the zeta figures with theta_inf_from do. With
// "match" a shortcut is measured at every point of a sweep, each against the reference point
// of the same values of the match keys, and the bias is their inverse-variance mean.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study/point_outcome.hpp"
#include "figures/figure_set.hpp"
#include "study/point_plan.hpp"

namespace repose {

// Refuses, before anything runs, a shortcut whose selection does not name exactly one point,
// or whose points cannot measure its quantity (ConfigError naming shortcuts[k]); warns when a
// reference_result is not there yet.
std::vector<std::string> check_shortcuts(const FigureSet& set, const Plan& plan);

struct ShortcutBias {
    std::string name, quantity, unit;  // unit: "deg" or "cm"
    std::string shortcut_label, reference_label;
    double shortcut = NAN, shortcut_err = NAN, reference = NAN, reference_err = NAN;
    double bias = NAN, bias_err = NAN, sigma = NAN;
    std::string state;  // "measured", or why not: "not finished yet: ...", "failed: ...", "not measured: ..."
    // Set when a measured side's angle is not a dynamic angle of repose (its regime is
    // "ill-defined", "centrifugal" or "slipping"): the number stands, with this beside it, and a pair with
    // one is left out of a match's mean, as the figures leave such points out of their fits.
    std::string caution;
    std::vector<std::string> affects;
    // A shortcut measured at several pairs ("match"): each pair's bias; bias is then their
    // inverse-variance mean and chi2_per_pair the pairs' scatter about it (n - 1 degrees).
    struct Pair {
        std::string shortcut_label, reference_label;
        double shortcut = NAN, shortcut_err = NAN, reference = NAN, reference_err = NAN;
        double bias = NAN, bias_err = NAN, sigma = NAN;
        std::string state, caution;
    };
    std::vector<std::string> match;
    std::vector<Pair> pairs;
    std::size_t pairs_measured = 0;  // in the mean: measured, without a caution
    std::size_t pairs_left_out = 0;  // measured, left out of the mean for their caution
    double chi2_per_pair = NAN;
};

std::vector<ShortcutBias> shortcut_biases(const FigureSet& set, const Plan& plan,
                                          const std::vector<PointOutcome>& outcomes);

nlohmann::json shortcut_json(const ShortcutBias& bias);

// The notes a figure gets for the shortcuts its points take (its sweeps meet `affects`).
std::vector<std::string> shortcut_notes(const FigureSpec& figure, const Plan& plan,
                                        const std::vector<ShortcutBias>& biases);

}  // namespace repose
