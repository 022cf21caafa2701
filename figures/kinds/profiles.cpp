// Theta(z) along the drum's axis, each point's profile with its fitted law (the paper's fig.
// profile).
#include <cmath>

#include "analysis/profile_fit.hpp"
#include "figures/figure_series.hpp"

namespace repose {

namespace {

void draw(const FigureInput& in, FigureData& d) {
    int c = 0;
    for (auto i : in.finished) {
        const RunResult& r = in.outcomes[i].result;
        const PlannedPoint& point = in.plan.points[i];
        if (!r.has_profile) {
            d.notes.push_back(point.label + ": no Theta(z) profile in its result");
            continue;
        }
        const Colour col = kPalette[c++ % 6];
        FigureSeries s{point.label, "simulation", {}, {}, {}, false, col};
        for (const auto& p : r.profile_raw) {
            s.x.push_back(100 * p.z_m);
            s.y.push_back(p.theta_deg);
            s.err.push_back(p.err_deg);
        }
        d.series.push_back(s);
        const double ti = r.fit.theta_inf_deg.value, dt = r.fit.delta_theta_deg.value, zeta = r.fit.zeta_m.value;
        const double law_l = r.fit.length_m;
        const double length = point.scene.drum.length_m;
        if (in.figure.theory && std::isfinite(ti) && std::isfinite(dt) && std::isfinite(zeta) && std::isfinite(law_l)) {
            d.series.push_back(curve(
                "fit: Theta_inf " + fmt(ti) + ", dTheta " + fmt(dt) + " deg, zeta " + fmt(100 * zeta) + " cm", "fit", 0,
                100 * length, col, [&](double zc) { return profile_model(zc / 100, law_l, ti, dt, zeta); }));
        } else if (r.fit.present) {
            d.notes.push_back(point.label + ": no profile law drawn: " +
                              (r.fit.zeta_note.empty() ? std::string("fit failed") : r.fit.zeta_note));
        }
    }
    d.empty = d.series.empty();
}

}  // namespace

const FigureKind& profiles_kind() {
    static const FigureKind kind = [] {
        FigureKind k;
        k.name = "profiles";
        k.x_title = "z, distance from the end cap at z = 0 (cm)";
        k.y_title = "Theta, dynamic angle of repose (deg)";
        k.title = "Theta(z) along the drum axis, with the fitted law";
        k.draw = draw;
        return k;
    }();
    return kind;
}

}  // namespace repose
