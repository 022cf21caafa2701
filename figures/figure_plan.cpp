#include "figure_plan.hpp"

namespace repose {

std::vector<std::size_t> figure_points(const FigureSpec& figure, const Plan& plan) {
    return select_points(figure.sweeps, figure.at, plan);
}

Plan plan_points(const FigureSet& set, const std::string& revision, bool check_fill) {
    return plan_study(set, revision, check_fill, [&set](Plan& plan) {
        // Images: the chosen points render the asked views of their last snapshot.
        for (const FigureSpec& f : set.figures) {
            if (f.kind != FigureKind::images) continue;
            for (std::size_t i : figure_points(f, plan)) {
                PlannedPoint& p = plan.points[i];
                nlohmann::json renders = p.document["output"].value("renders", nlohmann::json::array());
                for (const auto& view : f.views) {
                    bool have = false;
                    for (const auto& r : renders) have = have || r.value("view", "") == view;
                    if (!have)
                        renders.push_back({{"view", view},
                                           {"images", "last"},
                                           {"width_px", set.image_width_px},
                                           {"height_px", set.image_height_px}});
                }
                p.document["output"]["renders"] = renders;
                reparse_point(p, "figure \"" + f.id + "\" images of " + p.label);
            }
        }
    });
}

}  // namespace repose
