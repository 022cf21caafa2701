// Windows of revolutions over a run's snapshots (repose measure --skip-rev/--window-rev).
#include <catch2/catch.hpp>

#include "analysis/measure_window.hpp"

using namespace repose;
using Catch::Matchers::Contains;

namespace {
// Ten snapshots a revolution over four revolutions from t0, with the round-off of summed steps.
std::vector<double> four_revolutions(double t0, double period) {
    std::vector<double> t;
    for (int k = 0; k <= 40; ++k) t.push_back(t0 + k * period / 10 + (k % 3 - 1) * 1e-9);
    return t;
}
}  // namespace

TEST_CASE("measure window: the snapshots of a window of revolutions", "[unit][analysis]") {
    const double T = 3.0;
    const auto t = four_revolutions(7.5, T);
    // The whole run.
    CHECK(window_snapshots(t, T, {}).size() == 41);
    // The first revolution: what a 1-revolution run takes, both ends included.
    auto one = window_snapshots(t, T, {0, 1});
    REQUIRE(one.size() == 11);
    CHECK(one.front() == 0);
    CHECK(one.back() == 10);
    // One more revolution of transient, then two averaged: snapshots 10 to 30.
    auto later = window_snapshots(t, T, {1, 2});
    REQUIRE(later.size() == 21);
    CHECK(later.front() == 10);
    CHECK(later.back() == 30);
    // From a skip to the end.
    CHECK(window_snapshots(t, T, {2.5, 0}).size() == 16);
    // A window longer than the run is refused, not shortened.
    CHECK_THROWS_WITH(window_snapshots(t, T, {1, 3.5}), Contains("does not fit") && Contains("span 4 revolutions"));
    CHECK_THROWS_WITH(window_snapshots(t, T, {5, 0}), Contains("does not fit"));
    // A drum at rest has no revolutions.
    CHECK_THROWS_WITH(window_snapshots(t, 0.0, {0, 1}), Contains("turning drum"));
}
