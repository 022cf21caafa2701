// The calibration's search on stand-in models with known answers: an analytic function of
// the parameters plus Gaussian noise of a stated size, in place of drum runs.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "calibration/calibration_report.hpp"
#include "calibration/response_surface_search.hpp"

using namespace repose;

namespace {

const std::vector<double> kOmega = {8, 12, 16, 20, 24, 28};

// Theta(Omega) of a made-up material: a level set by friction mu (with some curvature) and a
// slope set by e; `z`, when present, acts on nothing.
double stand_in(double omega, const std::vector<double>& t) {
    const double mu = t[0], e = t[1];
    return 20 + 40 * mu - 15 * (mu - 0.3) * (mu - 0.3) + (0.15 + 0.4 * e) * omega;
}

struct Outcome {
    ResponseSurfaceSearch search;
    std::size_t evaluations;
};

using Model = std::function<double(double, const std::vector<double>&)>;

// The model at each proposed vector, with noise sigma (and that error bar), at every speed.
std::vector<Evaluation> evaluate(const std::vector<std::vector<double>>& batch, const Model& model, double sigma,
                                 std::mt19937& rng, std::normal_distribution<double>& n) {
    std::vector<Evaluation> out;
    for (const auto& theta : batch) {
        Evaluation e;
        for (double w : kOmega) e.values.push_back({model(w, theta) + sigma * n(rng), sigma});
        e.cost_core_s = 1;
        out.push_back(e);
    }
    return out;
}

// Runs a search to its end; the stage of every evaluation, in order.
std::vector<std::string> run_to_end(ResponseSurfaceSearch& s, const Model& model, double sigma, std::mt19937& rng,
                                    std::normal_distribution<double>& n) {
    std::vector<std::string> stages;
    for (;;) {
        const auto batch = s.propose();
        if (batch.empty()) break;
        stages.insert(stages.end(), batch.size(), s.proposed_stage());
        s.observe(evaluate(batch, model, sigma, rng, n));
    }
    return stages;
}

// Runs a whole search: targets from `truth` with noise sigma_target, every evaluation with
// noise sigma_model (and that error bar).
Outcome calibrate(std::mt19937& rng, const std::vector<FreeParameter>& params, const std::vector<double>& truth,
                  const Model& model, double sigma_target, double sigma_model, std::size_t max_evaluations = 40) {
    std::normal_distribution<double> n(0, 1);
    std::vector<Measured> targets;
    for (double w : kOmega) targets.push_back({model(w, truth) + sigma_target * n(rng), sigma_target});
    SearchSettings settings;
    settings.max_evaluations = max_evaluations;
    ResponseSurfaceSearch s(params, targets, settings);
    run_to_end(s, model, sigma_model, rng, n);
    const std::size_t evaluations = s.history().size();
    return {std::move(s), evaluations};
}

const std::vector<FreeParameter> kTwo = {{"mu", 0.05, 0.6, 0.2, 0}, {"e", 0.0, 1.0, 0.5, 0}};

}  // namespace

TEST_CASE("calibration search: finds a known answer from a distant start", "[unit][calibration]") {
    std::mt19937 rng(11);
    const std::vector<double> truth = {0.42, 0.25};
    auto r = calibrate(rng, kTwo, truth, stand_in, 0.05, 0.05);
    REQUIRE(r.search.state() == SearchState::converged);
    const auto& fit = r.search.fit();
    CHECK(fit.identified[0]);
    CHECK(fit.identified[1]);
    CHECK(std::abs(fit.theta[0] - truth[0]) < 4 * fit.err[0]);
    CHECK(std::abs(fit.theta[1] - truth[1]) < 4 * fit.err[1]);
    CHECK(fit.err[0] < 0.01);
    // The screen saw both parameters move the targets, with slopes near the analytic ones.
    REQUIRE(r.search.screened());
    const auto& sens = r.search.sensitivity();
    CHECK(sens.moves[0]);
    CHECK(sens.moves[1]);
    CHECK(sens.slope(3, 1) == Approx(0.4 * kOmega[3]).margin(4 * sens.slope_err(3, 1)));
    // The history starts with the star: 2p + 1 points, the first at the start.
    REQUIRE(r.search.history().size() >= 5);
    CHECK(r.search.history()[0].theta == std::vector<double>{0.2, 0.5});
    CHECK(r.search.history()[0].stage == "screen");
    CHECK(r.search.history().back().stage == "verify");
    CHECK(r.search.fit().chi2 / std::max(1, r.search.fit().dof) < 5);
}

TEST_CASE("calibration search: its intervals cover the truth about 68 % of the time", "[unit][calibration]") {
    // The coverage of the stated 1-sigma intervals over seeded repeats, as the profile fit's
    // test does: too narrow intervals (errors ignored) or too wide ones fail.
    const std::vector<double> truth = {0.35, 0.3};
    int covered[2] = {0, 0}, converged = 0;
    const int repeats = 200;
    for (int k = 0; k < repeats; ++k) {
        std::mt19937 rng(1000 + k);
        auto r = calibrate(rng, kTwo, truth, stand_in, 0.3, 0.2);
        if (r.search.state() != SearchState::converged) continue;
        ++converged;
        for (int j = 0; j < 2; ++j)
            covered[j] += std::abs(r.search.fit().theta[std::size_t(j)] - truth[std::size_t(j)]) <=
                          r.search.fit().err[std::size_t(j)];
    }
    INFO("converged " << converged << " of " << repeats << "; covered mu " << covered[0] << ", e " << covered[1]);
    CHECK(converged >= repeats * 9 / 10);
    for (int j = 0; j < 2; ++j) {
        const double c = double(covered[j]) / converged;
        CHECK(c > 0.58);
        CHECK(c < 0.78);
    }
}

TEST_CASE("calibration search: a parameter that moves nothing is reported as not identifiable", "[unit][calibration]") {
    std::mt19937 rng(5);
    auto params = kTwo;
    params.push_back({"z", 0, 1, 0.5, 0});
    auto r = calibrate(rng, params, {0.35, 0.3, 0.9}, stand_in, 0.1, 0.1);
    REQUIRE(r.search.has_fit());
    const auto& fit = r.search.fit();
    CHECK(fit.identified[0]);
    CHECK(fit.identified[1]);
    CHECK_FALSE(fit.identified[2]);
    CHECK(std::isnan(fit.err[2]));
    CHECK_FALSE(r.search.sensitivity().moves[2]);
    CHECK(r.search.sensitivity().moves[0]);
    // It stays where it started: the targets give it no reason to move.
    CHECK(fit.theta[2] == Approx(0.5).margin(0.05));
    REQUIRE(fit.unidentified.size() == 1);
    CHECK(fit.unidentified[0].find("z") != std::string::npos);
}

TEST_CASE("calibration search: two parameters the targets see only as a sum are reported together",
          "[unit][calibration]") {
    std::mt19937 rng(9);
    auto sum_only = [](double omega, const std::vector<double>& t) { return 25 + 10 * (t[0] + t[1]) + 0.3 * omega; };
    const std::vector<FreeParameter> params = {{"a", 0, 1, 0.3, 0}, {"b", 0, 1, 0.3, 0}};
    auto r = calibrate(rng, params, {0.5, 0.4}, sum_only, 0.1, 0.1);
    REQUIRE(r.search.has_fit());
    const auto& fit = r.search.fit();
    CHECK_FALSE(fit.identified[0]);
    CHECK_FALSE(fit.identified[1]);
    REQUIRE(fit.unidentified.size() == 1);
    CHECK(fit.unidentified[0].find("a") != std::string::npos);
    CHECK(fit.unidentified[0].find("b") != std::string::npos);
    // The sum is what they do determine.
    CHECK(fit.theta[0] + fit.theta[1] == Approx(0.9).margin(0.05));
}

TEST_CASE("calibration search: stops at its budget and replays to the same proposals", "[unit][calibration]") {
    std::mt19937 rng(3);
    auto r = calibrate(rng, kTwo, {0.5, 0.1}, stand_in, 0.3, 0.2, 6);
    CHECK(r.search.state() == SearchState::budget_spent);
    CHECK(r.evaluations <= 6);
    CHECK_THAT(r.search.reason(), Catch::Matchers::Contains("budget"));

    // Replaying the recorded evaluations proposes the same parameter vectors again: what a
    // resumed calibration relies on (its runs come back from the cache).
    std::mt19937 rng2(21);
    auto first = calibrate(rng2, kTwo, {0.45, 0.2}, stand_in, 0.3, 0.2);
    ResponseSurfaceSearch replay(first.search.parameters(), first.search.targets());
    std::size_t k = 0;
    for (;;) {
        const auto batch = replay.propose();
        if (batch.empty()) break;
        std::vector<Evaluation> out;
        for (const auto& theta : batch) {
            REQUIRE(k < first.search.history().size());
            CHECK(theta == first.search.history()[k].theta);
            out.push_back(first.search.history()[k++]);
        }
        replay.observe(out);
    }
    CHECK(k == first.search.history().size());
    CHECK(replay.fit().theta == first.search.fit().theta);
}

TEST_CASE("calibration search: identifiability is right in nearly every seeded repeat", "[unit][calibration]") {
    // Rates over 100 repeats each (measured 200 of 200, 200 of 200 and 199 of 200 when written):
    // a parameter acting on nothing, and a pair seen only as a sum, are never called
    // identified; two that act are.
    auto sum_only = [](double omega, const std::vector<double>& t) { return 25 + 10 * (t[0] + t[1]) + 0.3 * omega; };
    int idle_right = 0, sum_right = 0, both_identified = 0;
    const int repeats = 100;
    for (int k = 0; k < repeats; ++k) {
        std::mt19937 rng(500 + k);
        auto params = kTwo;
        params.push_back({"z", 0, 1, 0.5, 0});
        const auto a = calibrate(rng, params, {0.35, 0.3, 0.9}, stand_in, 0.1, 0.1);
        idle_right += a.search.fit().identified[0] && a.search.fit().identified[1] && !a.search.fit().identified[2];
        const auto b = calibrate(rng, {{"a", 0, 1, 0.3, 0}, {"b", 0, 1, 0.3, 0}}, {0.5, 0.4}, sum_only, 0.1, 0.1);
        sum_right += !b.search.fit().identified[0] && !b.search.fit().identified[1];
        const auto c = calibrate(rng, kTwo, {0.35, 0.3}, stand_in, 0.3, 0.2);
        both_identified += c.search.fit().identified[0] && c.search.fit().identified[1];
    }
    CHECK(idle_right >= 95);
    CHECK(sum_right >= 95);
    CHECK(both_identified >= 95);
}

TEST_CASE("calibration search: a curved response gets a quadratic surface and is still found", "[unit][calibration]") {
    // The level saturates in mu as the paper drum's angle does in wall friction: steep below
    // 0.3, flat above, so a line through a star of +-0.09 around 0.3 misses its centre by
    // 0.9 deg against 0.05 deg of noise.
    auto saturating = [](double omega, const std::vector<double>& t) {
        const double mu = t[0], e = t[1];
        return 30 - 100 * std::max(0.0, 0.32 - mu) * std::max(0.0, 0.32 - mu) + 20 * mu + (0.15 + 0.4 * e) * omega;
    };
    const std::vector<FreeParameter> params = {{"mu", 0.05, 0.6, 0.3, 0.09}, {"e", 0.0, 1.0, 0.5, 0}};
    int quadratic = 0, found = 0;
    const int repeats = 20;
    for (int k = 0; k < repeats; ++k) {
        std::mt19937 rng(70 + k);
        auto r = calibrate(rng, params, {0.27, 0.35}, saturating, 0.05, 0.05);
        if (r.search.state() != SearchState::converged) continue;
        const auto& fit = r.search.fit();
        bool any = false;
        for (const auto& e : r.search.history()) any = any || e.stage == "verify";
        quadratic += std::find(fit.quadratic.begin(), fit.quadratic.end(), true) != fit.quadratic.end();
        found += fit.identified[0] && std::abs(fit.theta[0] - 0.27) < 4 * fit.err[0] &&
                 std::abs(fit.theta[1] - 0.35) < 4 * fit.err[1] && any;
    }
    INFO("quadratic " << quadratic << ", found " << found << " of " << repeats);
    CHECK(found >= repeats * 9 / 10);
    // The first fit, on the star alone, is the curved one.
    std::mt19937 rng(70);
    std::normal_distribution<double> n(0, 1);
    std::vector<Measured> targets;
    for (double w : kOmega) targets.push_back({saturating(w, {0.27, 0.35}), 0.05});
    ResponseSurfaceSearch s(params, targets);
    s.observe(evaluate(s.propose(), saturating, 0.05, rng, n));
    REQUIRE(s.has_fit());
    CHECK(s.fit().quadratic[0]);
    CHECK(s.fit().linear_chi2 > s.fit().linear_dof + 3 * std::sqrt(2.0 * s.fit().linear_dof));
}

// The centre of the star the evaluations before `k` belong to, from its arms: the arms of
// parameter j hold every other parameter at the centre.
std::vector<double> star_centre(const std::vector<Evaluation>& h, std::size_t k) {
    std::size_t first = k;
    while (first > 0 && h[first - 1].stage == "screen") --first;
    const std::size_t arms = k - first;  // 2p arms, or 2p + 1 with the centre run first
    const std::size_t p = h[k].theta.size();
    const std::size_t a = first + (arms == 2 * p + 1 ? 1 : 0);
    std::vector<double> c(p);
    for (std::size_t j = 0; j < p; ++j) c[j] = h[a + 2 * ((j + 1) % p)].theta[j];
    return c;
}

TEST_CASE("calibration search: targets no parameters reach end as converged with the targets missed",
          "[unit][calibration]") {
    // Targets no parameters reach: a slope of 0.9 deg/rpm where the model's is 0.15-0.55. The
    // surface describes the model well, so the verifying run agrees with it and the search
    // ends there, at the best fit, without new stars (it used to restart: its verification
    // looked at the targets only).
    std::mt19937 rng(4);
    std::vector<Measured> targets;
    for (double w : kOmega) targets.push_back({20 + 0.9 * w, 0.1});
    SearchSettings settings;
    settings.max_evaluations = 40;
    ResponseSurfaceSearch s(kTwo, targets, settings);
    std::normal_distribution<double> n(0, 1);
    const std::vector<std::string> stages = run_to_end(s, stand_in, 0.1, rng, n);
    CHECK(s.state() == SearchState::targets_missed);
    CHECK(s.restarts() == 0);
    CHECK(std::count(stages.begin(), stages.end(), "verify") == 1);
    CHECK_THAT(s.reason(), Catch::Matchers::Contains("missed the targets"));
    CHECK_THAT(s.reason(), Catch::Matchers::Contains("no values of these parameters fit the targets"));
    // The verified point lies where its star measured the surface: within half a star width
    // of the centre in each parameter (the residuals are huge here, so the estimate's
    // ellipsoid is wide, and a far estimate would otherwise pass for converged).
    const auto& h = s.history();
    const std::size_t k = h.size() - 1;
    REQUIRE(h[k].stage == "verify");
    std::size_t last_screen = k;
    while (last_screen > 0 && h[last_screen].stage != "screen") --last_screen;
    const std::vector<double> c = star_centre(h, last_screen + 1);
    for (std::size_t j = 0; j < 2; ++j) {
        const double half_star = (kTwo[j].max - kTwo[j].min) / 6 / 2;
        CHECK(std::abs(h[k].theta[j] - c[j]) <= half_star * (1 + 1e-9));
    }
}

TEST_CASE("calibration search: a verifying run off the surface starts a new star, then ends as not verified",
          "[unit][calibration]") {
    // Reachable targets, but every verifying run reads 3 deg high: the surface does not
    // describe the model there.
    std::mt19937 rng(4);
    std::normal_distribution<double> n(0, 1);
    const std::vector<double> truth = {0.3, 0.5};
    std::vector<Measured> targets;
    for (double w : kOmega) targets.push_back({stand_in(w, truth), 0.1});
    auto run = [&](ResponseSurfaceSearch& s) {
        std::vector<std::string> stages;
        for (;;) {
            const auto batch = s.propose();
            if (batch.empty()) break;
            stages.insert(stages.end(), batch.size(), s.proposed_stage());
            auto evaluations = evaluate(batch, stand_in, 0.1, rng, n);
            if (s.proposed_stage() == "verify")
                for (auto& e : evaluations)
                    for (auto& v : e.values) v.value += 3;
            s.observe(evaluations);
        }
        return stages;
    };
    SearchSettings settings;
    settings.max_evaluations = 60;
    ResponseSurfaceSearch s(kTwo, targets, settings);
    const std::vector<std::string> stages = run(s);
    CHECK(s.state() == SearchState::unverified);
    CHECK(s.restarts() == 1);
    CHECK(std::count(stages.begin(), stages.end(), "verify") == 2);
    // After the first verifying run, a star of half the step: 2p points, the centre known.
    const auto first_verify = std::find(stages.begin(), stages.end(), "verify") - stages.begin();
    REQUIRE(std::size_t(first_verify + 5) <= stages.size());
    for (int k = 1; k <= 4; ++k) CHECK(stages[std::size_t(first_verify + k)] == "screen");
    const auto& h = s.history();
    CHECK(std::abs(h[std::size_t(first_verify + 1)].theta[0] - h[std::size_t(first_verify + 2)].theta[0]) ==
          Approx((0.6 - 0.05) / 6).epsilon(1e-9));
    CHECK_THAT(s.reason(), Catch::Matchers::Contains("departs from the response surface"));

    // Told to make no new star, it ends at the first miss.
    settings.restarts = 0;
    ResponseSurfaceSearch once(kTwo, targets, settings);
    const std::vector<std::string> once_stages = run(once);
    CHECK(once.state() == SearchState::unverified);
    CHECK(std::count(once_stages.begin(), once_stages.end(), "verify") == 1);
}

TEST_CASE("calibration report: a verifying run far off its targets is flagged, whatever the search says",
          "[unit][calibration]") {
    // chi^2 of 8 targets with honest errors stays below 8 + 4 sqrt(16) = 24 but for 0.1 %.
    CHECK(verification_warning(6.0, 8, 5.0, 6).empty());
    CHECK(verification_warning(23.0, 8, 5.0, 6).empty());
    // The paper calibration's stage 2 verify: 50.6 measured where the surface said 12.6.
    CHECK_THAT(verification_warning(50.6, 8, 12.6, 7), Catch::Contains("does not describe the response"));
    // Both far off: no parameter values fit.
    CHECK_THAT(verification_warning(50.0, 8, 45.0, 7), Catch::Contains("no values of the free parameters"));
    CHECK(verification_warning(50.0, 0, 45.0, 7).empty());
}
