// A figure set's plan: its study's points (study/point_plan.hpp), amended with what its
// figures need of them (renders for image figures), and the points each figure draws.
#pragma once
#include <string>
#include <vector>

#include "figures/figure_set.hpp"
#include "study/point_plan.hpp"

namespace repose {

Plan plan_points(const FigureSet& set, const std::string& revision, bool check_fill = true);

// The points a figure draws (its sweeps, then its "at" filter), as indices into plan.points.
std::vector<std::size_t> figure_points(const FigureSpec& figure, const Plan& plan);

}  // namespace repose
