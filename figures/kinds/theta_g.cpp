// Theta(g): the angles against gravity (the paper's gravity table), on a logarithmic axis.
#include <cmath>

#include "figures/figure_series.hpp"
#include "figures/paper_data.hpp"

namespace repose {

namespace {

void paper(const FigureInput&, FigureData& d, const std::vector<FigureSeries>&, double, double) {
    FigureSeries s{"paper: simulation, middle (table gravity)", "paper", {}, {}, {}, false, kPaper[0]};
    for (const auto& row : paper_gravity_table()) {
        s.x.push_back(row.g_m_s2);
        s.y.push_back(row.theta_deg);
    }
    d.series.push_back(s);
    compare_with_paper(d, {{"simulation: middle", s.name}, {"simulation", s.name}});
}

void draw(const FigureInput& in, FigureData& d) { draw_curves(in, d, {theta_series, nullptr, paper}); }

}  // namespace

const FigureKind& theta_g_kind() {
    static const FigureKind kind = [] {
        FigureKind k;
        k.name = "theta_g";
        k.x = "|g|";
        k.x_title = "g (m/s^2)";
        k.y_title = "Theta, dynamic angle of repose (deg)";
        k.title = "Angle of repose against gravity";
        k.x_log = true;
        k.x_of = [](const PlannedPoint& p) { return norm(p.scene.gravity_m_s2); };
        k.draw = draw;
        return k;
    }();
    return kind;
}

}  // namespace repose
