// zeta/d against d/R at each drum radius (the paper's third range figure, whose axis label is
// 10x too small: its points are drawn x 10).
#include "figures/figure_series.hpp"

namespace repose {

namespace {

void series(const FigureInput& in, FigureData& d) { zeta_series(in, d, true, false); }

void paper(const FigureInput&, FigureData& d, const std::vector<FigureSeries>&, double, double) {
    // The paper's axis is labelled 10x too small (see data/paper/README.md): drawn x 10.
    add_paper(d, "fig_range3",
              {{"R_3.5cm", "paper x 10: R = 3.5 cm"},
               {"R_7cm", "paper x 10: R = 7 cm"},
               {"R_10.5cm", "paper x 10: R = 10.5 cm"},
               {"fit_exp", "paper x 10: its fit"}},
              10.0);
    d.notes.push_back(
        "the paper's zeta/d points are drawn x 10: its axis label is 10x too small (data/paper/README.md)");
    compare_with_paper(d, {{"simulation: R = 3.5 cm", "paper x 10: R = 3.5 cm"},
                           {"simulation: R = 7 cm", "paper x 10: R = 7 cm"},
                           {"simulation: R = 10.5 cm", "paper x 10: R = 10.5 cm"}});
}

void draw(const FigureInput& in, FigureData& d) { draw_curves(in, d, {series, nullptr, paper}); }

}  // namespace

const FigureKind& zeta_d_vs_d_r_kind() {
    static const FigureKind kind = [] {
        FigureKind k;
        k.name = "zeta_d_vs_d_r";
        k.x = "d/R";
        k.x_title = "d / R";
        k.y_title = "zeta / d";
        k.title = "Boundary range zeta / d against d / R";
        k.needs = FigureNeeds::zeta;
        k.keys = {"theta_inf_from"};
        k.x_of = [](const PlannedPoint& p) { return p.scene.grains.diameter_m / p.scene.drum.radius_m; };
        k.parse = parse_theta_inf_from;
        k.draw = draw;
        return k;
    }();
    return kind;
}

}  // namespace repose
