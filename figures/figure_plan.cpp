#include "figure_plan.hpp"

namespace repose {

std::vector<std::size_t> figure_points(const FigureSpec& figure, const Plan& plan) {
    return select_points(figure.sweeps, figure.at, plan);
}

Plan plan_points(const FigureSet& set, const std::string& revision, bool check_fill) {
    return plan_study(set, revision, check_fill, [&set](Plan& plan) {
        for (const FigureSpec& f : set.figures)
            if (f.kind->amend) f.kind->amend(f, set, plan);
    });
}

}  // namespace repose
