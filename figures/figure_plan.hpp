// A figure set's plan: its study's points (study/point_plan.hpp), amended with what its
// figures need of them (renders for image figures), and the points each figure draws.
#pragma once
#include <string>
#include <vector>

#include "figures/figure_set.hpp"
#include "study/point_plan.hpp"

namespace repose {

Plan plan_points(const FigureSet& set, const std::string& revision, bool check_fill = true);

// Refuses, before anything runs, a set that would measure nothing: its figures (check_figures),
// its shortcuts that do not name one point each (check_shortcuts) and its repeats
// (check_repeats); returns the warnings.
std::vector<std::string> check_figure_needs(const FigureSet& set, const Plan& plan);

// The points a figure draws (its sweeps, then its "at" filter), as indices into plan.points.
std::vector<std::size_t> figure_points(const FigureSpec& figure, const Plan& plan);

}  // namespace repose
