// Surface images: the views its points rendered of their last snapshot, which the plan asks of
// them, and the report copies beside it.
#include <algorithm>

#include "figures/figure_series.hpp"
#include "figures/figure_plan.hpp"

namespace repose {

namespace {

const std::vector<std::string> kViews = {"endcap", "middle", "3d", "profile"};

void parse(const JsonReader& r, const std::string&, FigureSpec& f) {
    if (r.has("views")) {
        const nlohmann::json& v = r.raw("views");
        if (v.is_string()) {
            f.views = {v.get<std::string>()};
        } else {
            if (!v.is_array()) r.fail("views", "a name or a list of names");
            for (const auto& e : v) {
                if (!e.is_string()) r.fail("views", "a list of names (strings)");
                f.views.push_back(e.get<std::string>());
            }
        }
    }
    if (f.views.empty()) f.views = {"endcap", "middle"};
    for (const auto& view : f.views)
        if (std::find(kViews.begin(), kViews.end(), view) == kViews.end())
            r.fail("views", "views among endcap, middle, 3d, profile (got \"" + view + "\")");
}

// The chosen points render the asked views of their last snapshot.
void amend(const FigureSpec& f, const FigureSet& set, Plan& plan) {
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

void draw(const FigureInput& in, FigureData& d) {
    const FigureSpec& f = in.figure;
    for (auto i : in.finished) {
        for (const ResultRender& rr : in.outcomes[i].result.renders) {
            if (std::find(f.views.begin(), f.views.end(), rr.view) == f.views.end()) continue;
            for (const std::string& file : rr.files)
                if (file.size() > 4 && file.compare(file.size() - 4, 4, ".png") == 0 &&
                    file.find('*') == std::string::npos)
                    d.images.push_back({in.plan.points[i].label, rr.view, in.outcomes[i].dir + "/" + file});
        }
    }
    d.empty = d.images.empty();
    if (d.empty) d.notes.push_back("no point rendered an image (no snapshots in the measurement?)");
}

}  // namespace

const FigureKind& images_kind() {
    static const FigureKind kind = [] {
        FigureKind k;
        k.name = "images";
        k.title = "Surface images";
        k.needs = FigureNeeds::nothing;
        k.copies_images = true;
        k.keys = {"views"};
        k.parse = parse;
        k.amend = amend;
        k.draw = draw;
        return k;
    }();
    return kind;
}

}  // namespace repose
