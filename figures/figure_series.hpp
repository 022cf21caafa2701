// What the figure kinds share to draw their numbers (figures/kinds/): colours, a curve over a
// range, the paper's digitized series, the point-by-point comparison with them, the end-cap and
// middle angles against x, zeta against x, and the order every curve kind draws in.
#pragma once
#include <array>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "figures/figure_data.hpp"
#include "figures/figure_kind.hpp"

namespace repose {

using Colour = std::array<double, 3>;
inline constexpr Colour kEndcap{0.80, 0.20, 0.12}, kMiddle{0.12, 0.35, 0.75};
inline constexpr Colour kPalette[] = {{0.12, 0.35, 0.75}, {0.80, 0.20, 0.12}, {0.15, 0.60, 0.25},
                                      {0.55, 0.25, 0.65}, {0.90, 0.55, 0.05}, {0.30, 0.30, 0.30}};
inline constexpr Colour kPaper[] = {{0.45, 0.45, 0.45}, {0.65, 0.55, 0.40}, {0.35, 0.55, 0.55}, {0.60, 0.60, 0.60}};
inline constexpr Colour kTheory{0.1, 0.1, 0.1};

Colour lighter(Colour c);
// The paper's series of the quantity a simulated series shows: its colour, darker (the
// paper's markers tell them apart), so a reader pairs them at a glance and in grey print.
Colour darker(Colour c);
std::string fmt(double v, int digits = 3);

// f(x) sampled over [x0, x1] (log_spaced: evenly in log x, for a logarithmic axis).
FigureSeries curve(const std::string& name, const std::string& role, double x0, double x1, Colour c,
                   const std::function<double(double)>& f, bool log_spaced = false);
// The paper's series of a digitized figure (data/paper/FILE.csv) that `names` renames.
void add_paper(FigureData& d, const std::string& file, const std::map<std::string, std::string>& names,
               double y_scale = 1.0, int first_colour = 0);
// Each simulated series against the paper's series of the same quantity, point by point
// (pairs: simulated name -> paper name): into d.comparisons.
void compare_with_paper(FigureData& d, const std::vector<std::pair<std::string, std::string>>& pairs);
// End cap minus middle at each d against the paper's own (fig. angle's Delta Theta).
void compare_delta_theta_with_paper(FigureData& d);
// The simulated series' x range.
std::pair<double, double> x_span(const FigureData& d);

// The curve kinds' order: their series, then (theory on) their fits and theory curves over
// the simulated x range, then (paper on) the paper's points and the paper's own fits.
// `measured`: the simulated series, before fits were added.
struct CurveSteps {
    void (*series)(const FigureInput& in, FigureData& d);
    void (*fits)(const FigureInput& in, FigureData& d, const std::vector<FigureSeries>& measured, double x0,
                 double x1) = nullptr;
    void (*paper)(const FigureInput& in, FigureData& d, const std::vector<FigureSeries>& measured, double x0,
                  double x1) = nullptr;
};
void draw_curves(const FigureInput& in, FigureData& d, const CurveSteps& steps);

// The end-cap and middle angles against the kind's x, a point standing for what its scene
// asks to measure; a point outside the dynamic regimes is drawn and left out of the fits.
void theta_series(const FigureInput& in, FigureData& d);
// zeta against the kind's x, divided by R (by d: per_diameter), one series per drum radius
// (one_radius: one series); anchored at a slab's middle angle when theta_inf_from says so.
void zeta_series(const FigureInput& in, FigureData& d, bool per_diameter, bool one_radius);
// A zeta figure's own key: "theta_inf_from", the sweep of slabs that anchors its profile fits.
void parse_theta_inf_from(const JsonReader& r, const std::string& base_dir, FigureSpec& f);
// A zeta figure of one radius against a condition the paper found zeta not to depend on (g,
// Omega): a level and a change per decade, and one level's chi^2.
void zeta_trend_fits(const FigureInput& in, FigureData& d, const std::vector<FigureSeries>& measured, double x0,
                     double x1, const std::string& xname, const std::string& unit);

}  // namespace repose
