// The paper's fits, made again on its own digitized points beside repose's, parameter by
// parameter (figures/paper_fits.cpp): what a figure kind lists of them, and Rajchenbach's law
// on the end caps, which the paper fitted only on its experiments.
#pragma once
#include <string>
#include <vector>

#include "figures/figure_data.hpp"

namespace repose {

// The paper's Theta_c for Rajchenbach's law (its text, for the 2.5 mm end caps).
inline constexpr double kPaperRajchenbachThetaC = 34.1;
// repose's Rajchenbach fit with the threshold fitted too, and the paper's points refitted so.
inline constexpr const char* kRajchenbachFree = "Rajchenbach, end caps, Theta_c free";

struct PaperFit {
    std::string fit;                  // the name of repose's fit it stands beside
    std::string file;                 // the digitized figure
    std::vector<std::string> series;  // its series, pooled
    std::vector<std::string> params;
    std::vector<double> text;  // the values the paper prints (NaN: none)
    std::string note;
};

// repose's Rajchenbach fits on its end caps: Theta_c fixed at the paper's 34.1 deg (its way)
// and Theta_c free (4 speeds or more), into d.fits.
void add_rajchenbach_fits(FigureData& d, const std::vector<FigureSeries>& measured);
// Each of the paper's fits in `wanted` beside repose's fit of the same name (when it made one),
// the paper's points refitted by the same code: into d.fit_comparisons.
void compare_paper_fits(FigureData& d, const std::vector<PaperFit>& wanted);

}  // namespace repose
