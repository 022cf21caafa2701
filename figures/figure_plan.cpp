#include "figure_plan.hpp"

#include "figures/figure_data.hpp"
#include "figures/repeat_scatter.hpp"
#include "figures/shortcut_bias.hpp"

namespace repose {

std::vector<std::size_t> figure_points(const FigureSpec& figure, const Plan& plan) {
    return select_points(figure.sweeps, figure.at, plan);
}

std::vector<std::string> check_figure_needs(const FigureSet& set, const Plan& plan) {
    std::vector<std::string> warnings = check_figures(set, plan);
    for (auto& w : check_shortcuts(set, plan)) warnings.push_back(std::move(w));
    check_repeats(set, plan);
    return warnings;
}

Plan plan_points(const FigureSet& set, const std::string& revision, bool check_fill) {
    return plan_study(set, revision, check_fill, [&set](Plan& plan) {
        for (const FigureSpec& f : set.figures)
            if (f.kind->amend) f.kind->amend(f, set, plan);
    });
}

}  // namespace repose
