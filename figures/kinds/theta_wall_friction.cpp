// Theta(mu_w): the angles against the grain-wall friction (what Delta Theta follows); the
// paper shows none, so there is nothing of its to overlay.
#include "figures/figure_series.hpp"

namespace repose {

namespace {

void draw(const FigureInput& in, FigureData& d) { draw_curves(in, d, {theta_series}); }

}  // namespace

const FigureKind& theta_wall_friction_kind() {
    static const FigureKind kind = [] {
        FigureKind k;
        k.name = "theta_wall_friction";
        k.x = "contact.friction_pw";
        k.x_title = "mu_w, grain-wall friction coefficient";
        k.y_title = "Theta, dynamic angle of repose (deg)";
        k.title = "Angle of repose against the grain-wall friction (a slipping bed is marked and left out of fits)";
        k.x_of = [](const PlannedPoint& p) { return p.scene.contact.friction_pw; };
        k.draw = draw;
        return k;
    }();
    return kind;
}

}  // namespace repose
