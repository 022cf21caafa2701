// The paper's fits, made on repose's points and again on the paper's own digitized points by
// the same code, so that the two can be compared parameter by parameter.
// The paper prints few of its fits' parameters: zeta/R = alpha + beta max(0, d/R - d_c/R)
// with alpha = 0.28, beta = 3.13, d_c = 0.14 R, and Rajchenbach's Omega ~ |Theta - Theta_c|^m
// with m = 0.87 at Theta_c = 34.1 deg on its 2.5 mm end-cap experiments (fig. mustard); the
// quadratic and arctan curves it draws come without numbers. Refitting its points gives each
// parameter of the paper an error bar, and the printed values check that the refit is the
// paper's own fit (the Rajchenbach refit gives 0.87 back: tests/test_analysis.cpp).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/curve_fits.hpp"
#include "figures/paper_fits.hpp"
#include "figures/paper_data.hpp"

namespace repose {

namespace {

Series pooled(const std::string& file, const std::vector<std::string>& names) {
    std::vector<std::pair<double, std::pair<double, double>>> points;
    for (const PaperSeries& s : paper_series(file))
        for (const auto& n : names)
            if (s.name == n)
                for (std::size_t k = 0; k < s.x.size(); ++k)
                    points.push_back({s.x[k], {s.y[k], k < s.err.size() ? s.err[k] : 0.0}});
    std::sort(points.begin(), points.end());
    Series out;
    bool errors = !points.empty();
    for (const auto& [x, ye] : points) {
        out.x.push_back(x), out.y.push_back(ye.first), out.err.push_back(ye.second);
        errors = errors && ye.second > 0;
    }
    if (!errors) out.err.clear();
    return out;
}

// The paper's gravity table, zeta/R against g (it gives no errors).
Series gravity_table_zeta() {
    Series out;
    for (const auto& row : paper_gravity_table()) out.x.push_back(row.g_m_s2), out.y.push_back(row.zeta_over_r);
    return out;
}

// x0: the trend's centre, repose's (so that the two levels are at the same x).
FitResult fit_by_name(const std::string& fit, const Series& s, double x0) {
    if (fit == "trend") return fit_log_trend(s, x0);
    if (fit == kRajchenbachFree) return fit_rajchenbach_free(s);
    if (fit.rfind("quadratic", 0) == 0) return fit_quadratic(s);
    if (fit.rfind("arctan", 0) == 0) return fit_arctan(s);
    if (fit.rfind("piecewise", 0) == 0) return fit_zeta_piecewise(s);
    // Rajchenbach's as the paper made it: Theta_c fixed, unweighted (its 0.87 comes back so).
    return fit_rajchenbach({s.x, s.y, {}}, kPaperRajchenbachThetaC);
}

const nlohmann::json* fit_named(const FigureData& d, const std::string& name) {
    for (const auto& f : d.fits)
        if (f.value("name", "") == name) return &f;
    return nullptr;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// Why a free-threshold Rajchenbach fit means nothing, or "": a threshold its own error does not
// place within the angles' span, or an exponent known to less than 100 %.
std::string rajchenbach_free_degenerate(const FitResult& f, const Series& s) {
    if (f.value.size() != 3 || f.error.size() != 3) return "it did not converge";
    const double span = *std::max_element(s.y.begin(), s.y.end()) - *std::min_element(s.y.begin(), s.y.end());
    char buf[200];
    if (!(f.error[0] < span)) {
        std::snprintf(buf, sizeof buf, "Theta_c = %.3g +- %.2g deg, its error beyond the angles' span of %.2g deg",
                      f.value[0], f.error[0], span);
        return buf;
    }
    if (!(f.error[2] < std::abs(f.value[2]))) {
        std::snprintf(buf, sizeof buf, "m = %.3g +- %.2g, known to less than 100 %%", f.value[2], f.error[2]);
        return buf;
    }
    return "";
}

// Rajchenbach's law with Theta_c fitted too (the "the exponent and Theta_c"), on 4
// speeds or more: the paper chose its 34.1 deg; a free threshold says what the points hold.
void add_rajchenbach_free(FigureData& d, const std::string& series, const Series& in) {
    if (distinct_x(in) < 4) {
        d.notes.push_back("Rajchenbach fit of \"" + series + "\" with Theta_c free needs 4 speeds, has " +
                          distinct_text(in, "speeds"));
        return;
    }
    const FitResult fr = fit_rajchenbach_free(in);
    if (fr.value.size() != 3) return;
    nlohmann::json fit = fit_json(
        kRajchenbachFree, "Theta = Theta_c + a Omega^(1/m), Theta_c fitted, weighted by the errors (all speeds)",
        {"Theta_c_deg", "a_deg", "m"}, fr, in);
    // Beyond the checks every fit has: a threshold or an exponent its points do not place.
    const std::string why = rajchenbach_free_degenerate(fr, in);
    if (!fit.value("degenerate", false) && !why.empty()) fit["degenerate"] = true, fit["degenerate_why"] = why;
    add_fit(d, fit, "Rajchenbach fit of \"" + series + "\" with Theta_c free");
}

}  // namespace

void add_rajchenbach_fits(FigureData& d, const std::vector<FigureSeries>& measured) {
    // Rajchenbach's exponent on repose's end caps, the paper's way (Theta_c fixed, unweighted).
    for (const auto& s : measured) {
        if (s.name != "simulation: end caps") continue;
        const Series in = fit_input(s);
        Series above;
        for (std::size_t k = 0; k < in.x.size(); ++k)
            if (in.y[k] > kPaperRajchenbachThetaC && in.x[k] > 0)
                above.x.push_back(in.x[k]), above.y.push_back(in.y[k]);
        if (distinct_x(above) < 3) {
            d.notes.push_back("Rajchenbach fit of \"" + s.name + "\" needs 3 speeds above Theta_c = 34.1 deg, has " +
                              distinct_text(above, "speeds"));
        } else {
            const FitResult fr = fit_rajchenbach(above, kPaperRajchenbachThetaC);
            if (fr.value.size() == 2)
                add_fit(
                    d,
                    fit_json("Rajchenbach, end caps",
                             "Theta - Theta_c = a Omega^(1/m), Theta_c = 34.1 deg fixed, unweighted (the paper's way)",
                             {"a_deg", "m"}, fr, above),
                    "Rajchenbach fit of \"" + s.name + "\" (Theta_c fixed)");
        }
        add_rajchenbach_free(d, s.name, in);
    }
}

void compare_paper_fits(FigureData& d, const std::vector<PaperFit>& wanted) {
    for (const PaperFit& w : wanted) {
        const nlohmann::json* mine = fit_named(d, w.fit);
        if (!mine) continue;  // repose has no such fit here (too few points): its note says why
        nlohmann::json entry = {
            {"fit", w.fit}, {"model", (*mine)["model"]}, {"paper_points", w.note}, {"params", nlohmann::json::array()}};
        if (mine->value("degenerate", false)) {
            entry["note"] = "repose's fit is degenerate: its parameters mean nothing, none compared";
            d.fit_comparisons.push_back(entry);
            continue;
        }
        const bool has_points = !w.file.empty();
        const Series paper = !has_points                 ? Series{}
                             : w.file == "table_gravity" ? gravity_table_zeta()
                                                         : pooled(w.file, w.series);
        const FitResult pf = has_points ? fit_by_name(w.fit, paper, mine->value("x0", 1.0)) : FitResult{};
        if (!has_points) {
            // Only the paper's text: compared below with its printed values.
        } else if (pf.value.size() != w.params.size() || !pf.converged) {
            entry["note"] = "the refit of the paper's points did not converge: only its printed values are shown";
        } else if (w.fit.rfind("arctan", 0) == 0) {
            const double d0 = std::abs(pf.value[2]);
            if (!(d0 >= paper.x.front() / 3 && d0 <= 3 * paper.x.back()))
                entry["note"] = "the refit of the paper's points is degenerate (no saturation in d)";
        } else if (w.fit == kRajchenbachFree) {
            const std::string why = rajchenbach_free_degenerate(pf, paper);
            if (!why.empty()) entry["note"] = "the refit of the paper's points is degenerate (" + why + ")";
        }
        const bool paper_ok = has_points && !entry.contains("note");
        // A weighted fit whose points scatter more than their errors (reduced chi^2 above 1)
        // has parameter errors too small by sqrt(chi^2/dof); the Particle Data Group's scale
        // factor S = sqrt(max(1, chi^2/dof)) corrects that (an unweighted fit's errors already
        // come from its scatter). The sigma column stays the data's own; the scaled one is
        // given beside it whenever either side's S exceeds 1.
        auto scale_of = [](bool weighted, double reduced_chi2) {
            return weighted && std::isfinite(reduced_chi2) && reduced_chi2 > 1 ? std::sqrt(reduced_chi2) : 1.0;
        };
        const double s_repose = scale_of(mine->value("weighted", false), mine->value("reduced_chi2", NAN));
        const double s_paper = paper_ok ? scale_of(pf.weighted, pf.reduced_chi2) : 1.0;
        const bool scaled = s_repose > 1 || s_paper > 1;
        std::string scaled_sigmas;
        for (std::size_t k = 0; k < w.params.size(); ++k) {
            const nlohmann::json& p = (*mine)["params"].value(w.params[k], nlohmann::json(nullptr));
            const double v = p.is_object() && p["value"].is_number() ? p["value"].get<double>() : NAN;
            const double e = p.is_object() && p["err"].is_number() ? p["err"].get<double>() : NAN;
            const double pv = paper_ok ? pf.value[k] : NAN;
            const double pe = paper_ok && k < pf.error.size() ? pf.error[k] : NAN;
            // Without the paper's points, against what its text prints.
            const double diff = v - (has_points ? pv : w.text[k]);
            const double both = std::sqrt((std::isfinite(e) ? e * e : 0) + (std::isfinite(pe) ? pe * pe : 0));
            const double both_scaled = std::sqrt((std::isfinite(e) ? e * e * s_repose * s_repose : 0) +
                                                 (std::isfinite(pe) ? pe * pe * s_paper * s_paper : 0));
            const double sigma_scaled = both_scaled > 0 ? diff / both_scaled : NAN;
            if (scaled) {
                char text[64];
                std::snprintf(text, sizeof text, "%s %+.2g", w.params[k].c_str(), sigma_scaled);
                scaled_sigmas += (scaled_sigmas.empty() ? "" : ", ") + std::string(text);
            }
            entry["params"].push_back({{"name", w.params[k]},
                                       {"repose", number_or_null(v)},
                                       {"repose_err", number_or_null(e)},
                                       {"paper", number_or_null(pv)},
                                       {"paper_err", number_or_null(pe)},
                                       {"paper_text", number_or_null(w.text[k])},
                                       {"difference", number_or_null(diff)},
                                       {"sigma", number_or_null(both > 0 ? diff / both : NAN)}});
            if (scaled) entry["params"].back()["sigma_scaled"] = number_or_null(sigma_scaled);
        }
        if (scaled) {
            char paper_chi2[32] = "-", text[320];
            if (paper_ok) std::snprintf(paper_chi2, sizeof paper_chi2, "%.3g", pf.reduced_chi2);
            std::snprintf(text, sizeof text,
                          "Reduced chi^2: repose's fit %.3g, the paper's refit %s; with each side's errors scaled by "
                          "S = sqrt(chi^2/dof) where it is above 1 (the Particle Data Group's scale factor), sigma "
                          "reads ",
                          mine->value("reduced_chi2", NAN), paper_chi2);
            entry["scaled"] = std::string(text) + scaled_sigmas;
            entry["scale_repose"] = s_repose;
            entry["scale_paper"] = s_paper;
        }
        d.fit_comparisons.push_back(entry);
    }
}

}  // namespace repose
