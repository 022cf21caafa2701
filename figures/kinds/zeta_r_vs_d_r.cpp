// zeta/R against d/R at each drum radius (the paper's fig. range), with its piecewise law
// zeta/R = alpha + beta max(0, d/R - d_c/R).
#include <cmath>

#include "analysis/curve_fits.hpp"
#include "figures/figure_series.hpp"
#include "figures/paper_fits.hpp"

namespace repose {

namespace {

void series(const FigureInput& in, FigureData& d) { zeta_series(in, d, false, false); }

void fits(const FigureInput&, FigureData& d, const std::vector<FigureSeries>& measured, double x0, double x1) {
    FigureSeries all{"all", "simulation", {}, {}, {}, false, {}};
    for (const auto& s : measured) {
        all.x.insert(all.x.end(), s.x.begin(), s.x.end());
        all.y.insert(all.y.end(), s.y.begin(), s.y.end());
        all.err.insert(all.err.end(), s.err.begin(), s.err.end());
        all.in_fit.insert(all.in_fit.end(), s.in_fit.begin(), s.in_fit.end());
    }
    const Series in = fit_input(all);
    if (distinct_x(in) < 4) {
        d.notes.push_back("piecewise fit needs 4 values of d/R with zeta, has " + distinct_text(in, "values"));
        return;
    }
    const FitResult fr = fit_zeta_piecewise(in);
    if (fr.value.size() != 3) return;
    const auto label = add_fit(
        d, fit_json("piecewise", "zeta/R = alpha + beta max(0, d/R - d_c/R)", {"alpha", "beta", "dc_over_R"}, fr, in),
        "the piecewise fit");
    if (!label) return;
    if (fr.value[2] < in.x.front() || fr.value[2] > in.x.back())
        d.notes.push_back("the piecewise fit's d_c/R = " + fmt(fr.value[2]) + " lies outside the points' d/R (" +
                          fmt(in.x.front()) + "-" + fmt(in.x.back()) + "): the data do not locate the kink");
    d.series.push_back(curve("fit: alpha + beta max(0, d/R - d_c/R)" + *label, "fit", x0, x1, kTheory,
                             [&](double x) { return zeta_piecewise_model(x, fr.value); }));
}

void paper(const FigureInput&, FigureData& d, const std::vector<FigureSeries>&, double, double) {
    add_paper(d, "fig_range",
              {{"R_3.5cm", "paper: R = 3.5 cm"},
               {"R_7cm", "paper: R = 7 cm"},
               {"R_10.5cm", "paper: R = 10.5 cm"},
               {"line_zeta_0.28R", "paper: zeta = 0.28 R"}});
    compare_with_paper(d, {{"simulation: R = 3.5 cm", "paper: R = 3.5 cm"},
                           {"simulation: R = 7 cm", "paper: R = 7 cm"},
                           {"simulation: R = 10.5 cm", "paper: R = 10.5 cm"}});
    compare_paper_fits(d, {{"piecewise",
                            "fig_range",
                            {"R_3.5cm", "R_7cm", "R_10.5cm"},
                            {"alpha", "beta", "dc_over_R"},
                            {0.28, 3.13, 0.14},
                            "the paper's points of all three radii (fig. range), refitted"}});
}

void draw(const FigureInput& in, FigureData& d) { draw_curves(in, d, {series, fits, paper}); }

}  // namespace

const FigureKind& zeta_r_vs_d_r_kind() {
    static const FigureKind kind = [] {
        FigureKind k;
        k.name = "zeta_r_vs_d_r";
        k.x = "d/R";
        k.x_title = "d / R";
        k.y_title = "zeta / R";
        k.title = "Boundary range zeta / R against d / R";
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
