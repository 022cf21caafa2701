// What each figure shows, as numbers: the points' measured series, the fits and theory
// curves, and the paper's data, each labelled by role. Pure data (no VTK): the plots are
// drawn from it (figure_plot.hpp) and values.json is written from it.
#pragma once
#include <array>
#include <optional>
#include <set>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/curve_fits.hpp"
#include "figures/figure_set.hpp"
#include "study/point_plan.hpp"
#include "results/run_result.hpp"
#include "study/point_outcome.hpp"

namespace repose {

struct FigureSeries {
    std::string name;               // legend entry
    std::string role;               // "simulation", "fit", "theory" or "paper"
    std::vector<double> x, y, err;  // err empty: no bars
    bool line = false;
    std::array<double, 3> colour{0, 0, 0};
    std::vector<bool> in_fit;  // per point: used by the figure's fits (empty: all)
};

struct FigureImage {
    std::string point, view, source;  // source: the PNG in the point's run directory
};

struct FigureData {
    std::string id, kind, title, x_title, y_title;
    std::vector<FigureSeries> series;
    nlohmann::json fits = nlohmann::json::array();   // [{name, model, params: {p: {value, err}}, reduced_chi2, dof}]
    std::vector<std::string> notes;                  // what is missing and why
    std::vector<FigureImage> images;                 // "images" figures
    nlohmann::json table = nlohmann::json::array();  // rows of a figure that also tabulates (tradeoff)
    // Point by point against the paper: [{series, paper, rows: [{x, x_paper, paper, paper_err,
    // repose, repose_err, difference, sigma}], n, chi2, paper_unmatched}] (figure_data.cpp).
    nlohmann::json comparisons = nlohmann::json::array();
    // The paper's fits made again on its own points beside repose's, parameter by parameter:
    // [{fit, model, paper_points, params: [{name, repose, repose_err, paper, paper_err,
    // paper_text, difference, sigma}], note}] (report/paper_fits.cpp).
    nlohmann::json fit_comparisons = nlohmann::json::array();
    int points = 0, points_failed = 0, points_pending = 0;
    bool empty = true;   // nothing simulated to show
    bool x_log = false;  // x spans decades (g: 1.62-274 m/s^2): a logarithmic axis
};

// The scene keys that make two runs the same physics, the drum's model (length, axial
// boundary), the numerical knobs and what is measured aside: a tradeoff's reference must share
// them with its points, and a slab stands for a half drum's Theta_inf only where it shares them.
inline constexpr const char* kPhysicsKeys[] = {
    "drum.radius_m",       "drum.omega_rpm",        "grains.diameter_m",      "grains.density_kg_m3",
    "grains.spread",       "contact.stiffness_n_m", "contact.restitution_pp", "contact.restitution_pw",
    "contact.friction_pp", "contact.friction_pw",   "fill.fraction",          "gravity_m_s2"};

// Refuses, before anything runs, figures that would measure nothing: no matching points, or
// a quantity none of their points measures (throws ConfigError naming the figure). Returns
// warnings (for example a figure whose points share one x value). The set's whole check,
// shortcuts and repeats too, is check_figure_needs (figures/figure_plan.hpp).
std::vector<std::string> check_figures(const FigureSet& set, const Plan& plan);

FigureData figure_data(const FigureSpec& figure, const Plan& plan, const std::vector<PointOutcome>& outcomes);

// zeta (m, with its error) of a half drum's profile fitted with Theta_inf fixed at its slab's
// middle angle (analysis/anchored_profile_fit.hpp); NaN with *why set when there is none
// (figures/figure_series.cpp).
std::pair<double, double> anchored_zeta_m(const RunResult& half_drum, const RunResult& slab,
                                          const std::string& slab_label, std::string* why);

// A series' finite points (those in its fit), sorted by x, as a curve-fit Series.
Series fit_input(const FigureSeries& s);
// How many different x a fit's points have: a fit of k parameters needs k of them (repeats
// at one x, say seeds at one speed, hold a level and nothing else).
std::size_t distinct_x(const Series& s);
// "N speeds" or, with repeats, "N speeds (M points)", for the notes of a fit not made.
std::string distinct_text(const Series& s, const std::string& what);
// A fit as values.json and the report hold it, checked the same way whatever its model:
// "degenerate" (with "degenerate_why") when its points cannot hold its parameters: fewer
// distinct x than parameters plus one, no convergence, a parameter the covariance gives no
// error (0 or none), or one that ran away (|value| > 1e6); "poor_fit" when a weighted fit's
// chi-square is beyond what its model allows (p < 0.001: the model does not describe the points).
nlohmann::json fit_json(const std::string& name, const std::string& model, const std::vector<std::string>& params,
                        const FitResult& f, const Series& points);
// Adds `fit` to the figure; a degenerate fit is noted (`what` names it) and gets no curve
// (nullopt), a poor one is noted and its curve's label says so (the suffix returned).
std::optional<std::string> add_fit(FigureData& d, nlohmann::json fit, const std::string& what);

// The numbers of one point's result that the report shows.
nlohmann::json point_values(const PlannedPoint& point, const PointOutcome& outcome);

}  // namespace repose
