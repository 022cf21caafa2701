// The run-length rules on synthetic series with known answers: MSER's truncation point
// (analysis/stationarity.hpp) and the measure rule's hold of its targets (run_length.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "analysis/run_length.hpp"
#include "analysis/stationarity.hpp"

using namespace repose;

namespace {
std::vector<double> noise(std::size_t n, double sigma, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, sigma);
    std::vector<double> x(n);
    for (auto& v : x) v = 35.0 + g(rng);
    return x;
}
}  // namespace

TEST_CASE("MSER finds no transient in white noise and a constant", "[unit][run_length]") {
    int early = 0;
    for (unsigned seed = 1; seed <= 50; ++seed) {
        const Truncation t = mser_truncation(noise(60, 0.5, seed));
        CHECK(t.stationary);
        early += t.discard <= 15;
    }
    CHECK(early >= 45);  // a truncation in the first quarter nearly always
    const Truncation c = mser_truncation(std::vector<double>(20, 35.0));
    CHECK(c.stationary);
    CHECK(c.discard == 0);
}

TEST_CASE("MSER cuts an exponential start-up where it has decayed into the noise", "[unit][run_length]") {
    // Theta rising from the settled bed's 25 deg to 35 deg with a time constant of 5 samples:
    // at 15 samples the start-up is 0.5 deg off, the noise's size.
    for (unsigned seed = 1; seed <= 20; ++seed) {
        std::vector<double> x = noise(80, 0.5, seed);
        for (std::size_t i = 0; i < x.size(); ++i) x[i] -= 10.0 * std::exp(-double(i) / 5.0);
        const Truncation t = mser_truncation(x);
        CHECK(t.stationary);
        CHECK(t.discard >= 8);
        CHECK(t.discard <= 30);
    }
}

TEST_CASE("MSER calls a drifting series not yet stationary", "[unit][run_length]") {
    int drifting = 0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
        std::vector<double> x = noise(40, 0.2, seed);
        for (std::size_t i = 0; i < x.size(); ++i) x[i] += 0.2 * double(i);  // 8 deg over the series
        drifting += !mser_truncation(x).stationary;
    }
    CHECK(drifting == 20);
    CHECK_FALSE(mser_truncation({1.0, 2.0, 3.0}).stationary);  // too short to decide
}

TEST_CASE("the measure rule stops only on targets held over the last fifth", "[unit][run_length]") {
    MeasureRule rule;
    auto check = [&](bool reached, std::size_t n) { return rule.hold({reached, "errors"}, n).done; };
    CHECK_FALSE(check(true, 40));   // the first passing check: held over nothing yet
    CHECK_FALSE(check(true, 45));   // since 40 of 45: not a fifth
    CHECK(check(true, 50));         // since 40 of 50: the last fifth
    CHECK_FALSE(check(false, 51));  // a failing check starts again
    CHECK_FALSE(check(true, 60));
    CHECK_FALSE(check(true, 74));
    CHECK(check(true, 75));  // since 60 of 75
    CHECK(rule.passing_since == 60);
}
