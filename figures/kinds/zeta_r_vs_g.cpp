// zeta/R against gravity (the paper's gravity table: zeta "did not change"), on a logarithmic
// axis, with a level and a change per decade.
#include <cmath>

#include "figures/figure_series.hpp"
#include "figures/paper_data.hpp"
#include "figures/paper_fits.hpp"

namespace repose {

namespace {

void series(const FigureInput& in, FigureData& d) { zeta_series(in, d, false, true); }

void fits(const FigureInput& in, FigureData& d, const std::vector<FigureSeries>& measured, double x0, double x1) {
    zeta_trend_fits(in, d, measured, x0, x1, "g", "m/s^2");
}

void paper(const FigureInput&, FigureData& d, const std::vector<FigureSeries>&, double, double) {
    FigureSeries s{"paper: simulation, middle (table gravity)", "paper", {}, {}, {}, false, kPaper[0]};
    for (const auto& row : paper_gravity_table()) {
        s.x.push_back(row.g_m_s2);
        s.y.push_back(row.zeta_over_r);
    }
    d.series.push_back(s);
    compare_with_paper(d, {{"simulation: middle", s.name}, {"simulation", s.name}});
    compare_paper_fits(d, {{"trend",
                            "table_gravity",
                            {},
                            {"c", "s_per_decade"},
                            {NAN, NAN},
                            "the paper's gravity table (no errors), refitted unweighted about repose's centre; its "
                            "text: zeta did not change with g"}});
}

void draw(const FigureInput& in, FigureData& d) { draw_curves(in, d, {series, fits, paper}); }

}  // namespace

const FigureKind& zeta_r_vs_g_kind() {
    static const FigureKind kind = [] {
        FigureKind k;
        k.name = "zeta_r_vs_g";
        k.x = "|g|";
        k.x_title = "g (m/s^2)";
        k.y_title = "zeta / R";
        k.title = "Boundary range zeta / R against gravity";
        k.x_log = true;
        k.needs = FigureNeeds::zeta;
        k.keys = {"theta_inf_from"};
        k.x_of = [](const PlannedPoint& p) { return norm(p.scene.gravity_m_s2); };
        k.parse = parse_theta_inf_from;
        k.draw = draw;
        return k;
    }();
    return kind;
}

}  // namespace repose
