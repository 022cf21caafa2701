// zeta/R against the rotation speed (the paper: zeta "did not vary" with it), with a level and
// a change per decade, beside the paper's level below d_c.
#include "figures/figure_series.hpp"
#include "figures/paper_data.hpp"
#include "figures/paper_fits.hpp"

namespace repose {

namespace {

void series(const FigureInput& in, FigureData& d) { zeta_series(in, d, false, true); }

void fits(const FigureInput& in, FigureData& d, const std::vector<FigureSeries>& measured, double x0, double x1) {
    zeta_trend_fits(in, d, measured, x0, x1, "Omega", "rpm");
}

void paper(const FigureInput&, FigureData& d, const std::vector<FigureSeries>&, double x0, double x1) {
    // The paper shows no zeta at other speeds, only says it did not vary: its level for d < d_c
    // (fig. range's line) drawn across the speeds.
    for (const PaperSeries& ps : paper_series("fig_range"))
        if (ps.name == "line_zeta_0.28R" && !ps.y.empty() && !d.empty) {
            const double paper_level = ps.y.front();
            d.series.push_back(
                curve("paper: zeta = " + fmt(paper_level, 2) + " R (fig. range's line, d < d_c; no change with Omega)",
                      "paper", x0, x1, kPaper[0], [paper_level](double) { return paper_level; }));
        }
    compare_paper_fits(d, {{"trend",
                            "",
                            {},
                            {"c", "s_per_decade"},
                            {0.28, 0.0},
                            "none: the paper shows no zeta against Omega; its text says zeta did not vary with the "
                            "rotation speed (s = 0) and gives zeta = 0.28 R below d_c (c); repose - paper is against "
                            "those"}});
}

void draw(const FigureInput& in, FigureData& d) { draw_curves(in, d, {series, fits, paper}); }

}  // namespace

const FigureKind& zeta_r_vs_omega_kind() {
    static const FigureKind kind = [] {
        FigureKind k;
        k.name = "zeta_r_vs_omega";
        k.x = "drum.omega_rpm";
        k.x_title = "Omega (rpm)";
        k.y_title = "zeta / R";
        k.title = "Boundary range zeta / R against rotation speed";
        k.needs = FigureNeeds::zeta;
        k.keys = {"theta_inf_from"};
        k.x_of = [](const PlannedPoint& p) { return p.scene.drum.omega_rpm; };
        k.parse = parse_theta_inf_from;
        k.draw = draw;
        return k;
    }();
    return kind;
}

}  // namespace repose
