// The profile law with Theta_inf anchored (analysis/anchored_profile_fit.hpp): exact recovery
// on the law itself, the coverage of its chi^2 + 1 interval under noise of a stated size, and
// the shortened half drum of data/studies/paper/ refitted as its README says.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "analysis/anchored_profile_fit.hpp"
#include "analysis/profile_csv.hpp"

using namespace repose;

namespace {

// The 7 slices of a half drum of 3.85 cm (5.5 mm wide) under the law over L = 7.7 cm.
std::vector<ProfilePoint> law_slices(double theta_inf, double dtheta, double zeta, double err) {
    std::vector<ProfilePoint> pts;
    for (int k = 0; k < 7; ++k) {
        const double z = 0.00275 + 0.0055 * k;
        pts.push_back({z, profile_model(z, 0.077, theta_inf, dtheta, zeta), err});
    }
    return pts;
}

}  // namespace

TEST_CASE("anchored profile fit: the law itself gives its zeta and dTheta back", "[unit][analysis]") {
    const AnchoredProfileFit f = fit_profile_anchored(law_slices(40.4, 6.0, 0.0107, 0.2), 0.077, 40.4, 0);
    REQUIRE(f.ok);
    CHECK(f.zeta_m == Approx(0.0107).epsilon(1e-6));
    CHECK(f.delta_theta_deg == Approx(6.0).epsilon(1e-6));
    CHECK(f.chi2 == Approx(0).margin(1e-9));
    CHECK(f.zeta_low_m < f.zeta_m);
    CHECK(f.zeta_high_m > f.zeta_m);
    CHECK(f.dof == 5);
}

TEST_CASE("anchored profile fit: its chi^2 + 1 interval covers the truth about 68 % of the time", "[unit][analysis]") {
    std::mt19937 rng(12345);
    std::normal_distribution<double> noise(0.0, 1.0);
    const double sigma = 0.2, zeta = 0.0107;
    int covered = 0, fits = 0;
    for (int trial = 0; trial < 400; ++trial) {
        auto pts = law_slices(40.4, 6.0, zeta, sigma);
        for (auto& p : pts) p.theta_deg += sigma * noise(rng);
        const AnchoredProfileFit f = fit_profile_anchored(pts, 0.077, 40.4, 0);
        if (!f.ok) continue;
        ++fits;
        covered += f.zeta_low_m <= zeta && zeta <= f.zeta_high_m;
    }
    REQUIRE(fits >= 390);
    const double coverage = double(covered) / fits;
    INFO("coverage " << coverage << " over " << fits << " fits");
    CHECK(coverage > 0.60);
    CHECK(coverage < 0.76);
}

TEST_CASE("anchored profile fit: an anchor's error widens zeta's, and a flat profile is refused", "[unit][analysis]") {
    const auto pts = law_slices(40.4, 6.0, 0.0107, 0.2);
    const AnchoredProfileFit exact = fit_profile_anchored(pts, 0.077, 40.4, 0);
    const AnchoredProfileFit loose = fit_profile_anchored(pts, 0.077, 40.4, 0.2);
    REQUIRE(exact.ok);
    REQUIRE(loose.ok);
    CHECK(loose.zeta_err_m > exact.zeta_err_m);
    auto flat = law_slices(40.4, 0.0, 0.0107, 0.2);
    const AnchoredProfileFit none = fit_profile_anchored(flat, 0.077, 40.4, 0);
    CHECK_FALSE(none.ok);
    CHECK_FALSE(none.note.empty());
}

TEST_CASE("anchored profile fit: the 1.1 R half drum of the paper study gives the whole drum's zeta back",
          "[unit][analysis]") {
    // data/studies/paper/README.md: Theta_inf fixed at the whole drum's middle (40.43 deg), the
    // 7 slices give zeta 1.07 cm (0.94-1.23), where the free fit gave 0.65 and the whole drum 1.07 +- 0.06.
    const auto pts = read_profile_csv(
        std::string(REPOSE_SOURCE_DIR) + "/tests/fixtures/cache/points/527961a93d352e43/theta_profile.csv", 0.077);
    REQUIRE(pts.size() == 7);
    const AnchoredProfileFit f = fit_profile_anchored(pts, 0.077, 40.43, 0);
    REQUIRE(f.ok);
    CHECK(f.zeta_m == Approx(0.0107).margin(0.0002));
    CHECK(f.zeta_low_m == Approx(0.0094).margin(0.0002));
    CHECK(f.zeta_high_m == Approx(0.0123).margin(0.0002));
    CHECK(f.delta_theta_deg == Approx(5.35).margin(0.05));
}
