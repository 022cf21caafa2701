// Theta(d): the end-cap and middle angles against the grain diameter (the paper's fig. angle),
// with an arctan fit, the paper's points, and Delta Theta as end cap minus middle.
#include <cmath>

#include "analysis/curve_fits.hpp"
#include "figures/figure_series.hpp"
#include "figures/paper_fits.hpp"

namespace repose {

namespace {

void fits(const FigureInput&, FigureData& d, const std::vector<FigureSeries>& measured, double x0, double x1) {
    for (const auto& s : measured) {
        const Series in = fit_input(s);
        if (distinct_x(in) < 4) {
            d.notes.push_back("arctan fit of \"" + s.name + "\" needs 4 diameters, has " +
                              distinct_text(in, "diameters"));
            continue;
        }
        const FitResult fr = fit_arctan(in);
        if (fr.value.size() != 3) continue;
        const std::string where = s.name.substr(s.name.find(':') + 2);
        nlohmann::json fit =
            fit_json("arctan, " + where, "Theta = a + b atan(d / d0) (d in mm)", {"a_deg", "b_deg", "d0_mm"}, fr, in);
        // Beyond the checks every fit has: an arctan whose knee lies far outside the data is a
        // straight line in disguise, its parameters trading off against each other.
        const double d0 = std::abs(fr.value[2]);
        if (!fit.value("degenerate", false) && !(d0 >= in.x.front() / 3 && d0 <= 3 * in.x.back()))
            fit["degenerate"] = true, fit["degenerate_why"] = "d0 = " + fmt(fr.value[2]) + " mm, outside " +
                                                              fmt(in.x.front() / 3) + "-" + fmt(3 * in.x.back()) +
                                                              " mm: the points show no saturation in d";
        const auto label = add_fit(d, fit, "arctan fit of \"" + s.name + "\"");
        if (!label) continue;
        d.series.push_back(curve("fit: a + b atan(d/d0), " + where + *label, "fit", x0, x1, lighter(s.colour),
                                 [&](double x) { return arctan_model(x, fr.value); }));
    }
}

void paper(const FigureInput&, FigureData& d, const std::vector<FigureSeries>&, double, double) {
    add_paper(
        d, "fig_angle",
        {{"end_cap", "paper: simulation, end cap (fig. angle)"}, {"middle", "paper: simulation, middle (fig. angle)"}});
    compare_with_paper(d, {{"simulation: end caps", "paper: simulation, end cap (fig. angle)"},
                           {"simulation: middle", "paper: simulation, middle (fig. angle)"}});
    compare_delta_theta_with_paper(d);
    const double none = NAN;
    compare_paper_fits(d, {{"arctan, end caps",
                            "fig_angle",
                            {"end_cap"},
                            {"a_deg", "b_deg", "d0_mm"},
                            {none, none, none},
                            "the paper's simulated end caps (fig. angle), refitted"},
                           {"arctan, middle",
                            "fig_angle",
                            {"middle"},
                            {"a_deg", "b_deg", "d0_mm"},
                            {none, none, none},
                            "the paper's simulated middle angles (fig. angle), refitted"}});
}

void draw(const FigureInput& in, FigureData& d) { draw_curves(in, d, {theta_series, fits, paper}); }

}  // namespace

const FigureKind& theta_d_kind() {
    static const FigureKind kind = [] {
        FigureKind k;
        k.name = "theta_d";
        k.x = "grains.diameter_m";
        k.x_title = "d, grain diameter (mm)";
        k.y_title = "Theta, dynamic angle of repose (deg)";
        k.title = "Dynamic angle of repose against grain diameter";
        k.x_of = [](const PlannedPoint& p) { return 1000 * p.scene.grains.diameter_m; };
        k.draw = draw;
        return k;
    }();
    return kind;
}

}  // namespace repose
