// Analysis: the profile fit on synthetic data with known answers, the S-shape detector,
// the theory and the paper's curve fits.
#include <catch2/catch.hpp>

#include <cmath>

#include "analysis/curve_fits.hpp"
#include "analysis/profile_fit.hpp"
#include "analysis/slice_angle.hpp"
#include "analysis/statistics.hpp"
#include "analysis/theory.hpp"
#include "engine/random.hpp"
#include "paper_data.hpp"

using namespace repose;

namespace {
std::vector<ProfilePoint> synthetic_profile(double theta_inf, double dtheta, double zeta, double L, int n, double sigma,
                                            std::uint64_t seed) {
    Random rng(seed);
    std::vector<ProfilePoint> p;
    for (int k = 0; k < n; ++k) {
        double z = (k + 0.5) * L / n;
        p.push_back({z, profile_model(z, L, theta_inf, dtheta, zeta) + sigma * rng.normal(), sigma});
    }
    return p;
}
}  // namespace

TEST_CASE("profile fit recovers known parameters within their error bars", "[unit]") {
    const double L = 0.206;
    ProfileFit f = fit_profile(synthetic_profile(35.0, 4.0, 0.0097, L, 41, 0.3, 1), L);
    REQUIRE(f.ok);
    REQUIRE(f.zeta_m);
    CHECK(std::abs(f.theta_inf_deg - 35.0) < 3 * f.theta_inf_err_deg);
    CHECK(std::abs(f.delta_theta_deg - 4.0) < 3 * f.delta_theta_err_deg);
    CHECK(std::abs(*f.zeta_m - 0.0097) < 3 * *f.zeta_err_m);
    CHECK(f.reduced_chi2 == Approx(1.0).margin(0.5));
}

TEST_CASE("profile fit errors are honest: about 68 % of fits fall within 1 sigma", "[unit]") {
    const double L = 0.1;
    int inside_theta = 0, inside_zeta = 0, inside_delta = 0, runs = 400;
    for (int seed = 0; seed < runs; ++seed) {
        ProfileFit f = fit_profile(synthetic_profile(33.0, 5.0, 0.012, L, 33, 0.3, 100 + seed), L);
        REQUIRE(f.ok);
        INFO(f.zeta_note);
        REQUIRE(f.zeta_m);
        inside_theta += std::abs(f.theta_inf_deg - 33.0) < f.theta_inf_err_deg;
        inside_delta += std::abs(f.delta_theta_deg - 5.0) < f.delta_theta_err_deg;
        inside_zeta += std::abs(*f.zeta_m - 0.012) < *f.zeta_err_m;
    }
    INFO("within 1 sigma: theta_inf " << inside_theta << ", dtheta " << inside_delta << ", zeta " << inside_zeta
                                      << " of " << runs);
    // Binomial spread for 400 draws at p = 0.683: +-2.3 %; allow +-7 % for the
    // linearisation of a nonlinear model.
    for (int inside : {inside_theta, inside_delta, inside_zeta}) {
        CHECK(double(inside) / runs > 0.61);
        CHECK(double(inside) / runs < 0.75);
    }
}

TEST_CASE("a flat profile: the fit refuses to report zeta", "[unit]") {
    const double L = 0.1;
    Random rng(9);
    std::vector<ProfilePoint> p;
    for (int k = 0; k < 20; ++k) p.push_back({(k + 0.5) * L / 20, 34.0 + 0.3 * rng.normal(), 0.3});
    ProfileFit f = fit_profile(p, L);
    CHECK_FALSE(f.zeta_m.has_value());
    CHECK_FALSE(f.zeta_note.empty());
    // Too few points.
    ProfileFit g = fit_profile({{0.01, 35, 0.1}, {0.05, 34, 0.1}, {0.09, 35, 0.1}}, L);
    CHECK_FALSE(g.zeta_m.has_value());
}

TEST_CASE("block averaging: independent samples give the naive error, correlated ones a larger one", "[unit]") {
    Random rng(2);
    std::vector<double> white, walk;
    double x = 0;
    for (int i = 0; i < 1024; ++i) {
        white.push_back(rng.normal());
        x = 0.95 * x + rng.normal();  // AR(1), correlation time ~20 samples
        walk.push_back(x);
    }
    BlockAverage w = block_average(white), c = block_average(walk);
    CHECK(w.error == Approx(1.0 / std::sqrt(1024.0)).epsilon(0.35));
    // For AR(1) the true error is sigma_mean = sqrt((1 + a) / (1 - a)) * sd / sqrt(n).
    const double sd = 1.0 / std::sqrt(1 - 0.95 * 0.95);
    const double truth = std::sqrt(1.95 / 0.05) * sd / std::sqrt(1024.0);
    CHECK(c.error > 0.5 * truth);
    CHECK(c.block_length > 1);
}

TEST_CASE("an S-shaped surface: both slopes recovered and classified S-shaped", "[unit]") {
    // Surface heights along the chord: 20 deg on the lower half, 40 deg on the upper half.
    Snapshot s;
    s.drum_radius_m = 0.05;
    s.drum_length_m = 0.01;
    s.gravity_m_s2 = {0, -9.81, 0};
    s.omega_rad_s = 1.0;
    const double d = 0.002, t1 = std::tan(20 * M_PI / 180), t2 = std::tan(40 * M_PI / 180);
    for (double x = -0.03; x <= 0.03; x += d) {
        double h = x < 0 ? t1 * x : t2 * x;
        for (double depth = 0; depth < 0.01; depth += d) {  // a few grains under each surface point
            s.id.push_back(std::uint32_t(s.id.size()));
            s.position_m.push_back({x + 0.5 * d, h - depth, 0.005});
            s.velocity_m_s.push_back({});
            s.diameter_m.push_back(d);
        }
    }
    SliceAngle a = measure_slice(s, 0.0, 0.01, {d, 0.6, 5.0});
    REQUIRE(a.valid);
    CHECK(a.s_shaped);
    CHECK(a.theta_lower_deg == Approx(20.0).margin(0.5));
    CHECK(a.theta_upper_deg == Approx(40.0).margin(0.5));
    CHECK(a.theta_steeper_deg == Approx(40.0).margin(0.5));
    CHECK(a.break_across_m == Approx(0.0).margin(2 * d));
}

TEST_CASE("Zik theory: Theta0 = atan(mu) at rest, and the paper's plotted theory curve", "[unit]") {
    CHECK(zik_theta_deg(0.0, 0.035) == Approx(std::atan(0.51) * 180 / M_PI).margin(1e-9));
    Series curve = test::paper_series("fig_fit.csv", "theory_zik");
    REQUIRE(curve.x.size() == 7);
    for (std::size_t i = 0; i < curve.x.size(); ++i) {
        INFO("Omega " << curve.x[i] << " rpm: plotted " << curve.y[i]);
        CHECK(zik_theta_deg(rpm_to_rad_s(curve.x[i]), 0.035) == Approx(curve.y[i]).margin(0.2));
    }
    // With c read in the printed unit s/m^2 the curve would stay near Theta0.
    CHECK(zik_theta_deg(rpm_to_rad_s(30), 0.035, 0.0111) < 27.1);
    // The integrated surface passes through the centre with the closed-form slope.
    auto surface = zik_surface(rpm_to_rad_s(20), 0.035, kZikPaperC_s_m2, kZikPaperMu);
    REQUIRE(surface.size() > 100);
    double x_end = surface.back().first, y_end = surface.back().second;
    CHECK(std::hypot(x_end, y_end) == Approx(0.035).epsilon(0.02));
}

TEST_CASE("Rajchenbach on the paper's 2.5 mm end-cap data gives m = 0.87 +- 0.05 for Theta_c = 34.1", "[unit]") {
    Series s = test::paper_series("fig_mustard.csv", "yellow_2.5mm");
    REQUIRE(s.x.size() == 12);
    FitResult r = fit_rajchenbach(s, 34.1);
    FitResult unweighted = fit_rajchenbach({s.x, s.y, {}}, 34.1);
    FitResult loglog = fit_rajchenbach_loglog(s, 34.1);
    INFO("weighted m = " << r.value[1] << " +- " << r.error[1] << "; unweighted " << unweighted.value[1] << " +- "
                         << unweighted.error[1] << "; log-log " << loglog.value[1]);
    CHECK(unweighted.value[1] == Approx(0.87).margin(0.05));
    CHECK(loglog.value[1] == Approx(0.80).margin(0.05));
}

TEST_CASE("the paper's quadratic and arctan fits", "[unit]") {
    // The dotted "quadratic fit" of fig_fit is Theta = 29.83 + 0.01659 Omega^2; a fit to its
    // own vertices must give that back.
    Series q = test::paper_series("fig_fit.csv", "fit_quadratic");
    FitResult r = fit_quadratic(q);
    CHECK(r.value[0] == Approx(29.83).margin(0.02));
    CHECK(r.value[1] == Approx(0.01659).margin(0.0002));
    // The arctan fit of fig_angle's middle points passes within their spread.
    Series m = test::paper_series("fig_angle.csv", "middle");
    for (auto& x : m.x) x *= 1e-3;  // mm -> m
    FitResult a = fit_arctan(m);
    REQUIRE(a.converged);
    CHECK(a.reduced_chi2 < 10);
    // Piecewise zeta(d) on fig_range's R = 3.5 cm points: alpha near the paper's 0.28.
    Series z = test::paper_series("fig_range.csv", "R_3.5cm");
    FitResult p = fit_zeta_piecewise(z);
    INFO("alpha " << p.value[0] << " beta " << p.value[1] << " dc/R " << p.value[2]);
    CHECK(p.value[0] == Approx(0.28).margin(0.05));
    CHECK(centrifugal_omega_c(0.45, 0.035, 27.0) ==
          Approx(std::sqrt(std::sqrt(2) * 0.45 / (0.035 * std::sin(27 * M_PI / 180)))));
}

TEST_CASE("chi2_survival matches the chi-square table", "[unit]") {
    // 95th percentiles (the table's 0.05 column) and the mean of 1 dof.
    CHECK(chi2_survival(3.841459, 1) == Approx(0.05).epsilon(1e-5));
    CHECK(chi2_survival(5.991465, 2) == Approx(0.05).epsilon(1e-5));
    CHECK(chi2_survival(18.307038, 10) == Approx(0.05).epsilon(1e-5));
    CHECK(chi2_survival(124.342113, 100) == Approx(0.05).epsilon(1e-5));
    CHECK(chi2_survival(2.0, 2) == Approx(std::exp(-1.0)).epsilon(1e-12));  // 2 dof: exp(-chi2/2)
    CHECK(chi2_survival(0.0, 3) == 1.0);
    CHECK(chi2_survival(23.5, 1) == Approx(1.25e-6).epsilon(0.02));
    CHECK(std::isnan(chi2_survival(1.0, 0)));
}
