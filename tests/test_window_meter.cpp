// The angle meter's saved state (checkpoints carry it) and windows measured inside a run
// (analysis.windows), on synthetic beds of known tilt.
#include <catch2/catch.hpp>

#include <cmath>

#include "analysis/angle_meter.hpp"
#include "analysis/measure_window.hpp"
#include "analysis/window_meter.hpp"

using namespace repose;

namespace {
const double kR = 0.03, kD = 0.002, kL = 0.012, kPeriod = 2.0;

// A lattice of grains filling the disk below a surface line of slope theta through the axis.
Snapshot tilted_bed(double theta_deg, double time_s, std::uint64_t step) {
    Snapshot s;
    s.time_s = time_s;
    s.step = step;
    s.drum_radius_m = kR;
    s.drum_length_m = kL;
    s.gravity_m_s2 = {0, -9.81, 0};
    s.omega_rad_s = 2 * M_PI / kPeriod;
    const double slope = std::tan(theta_deg * M_PI / 180);
    for (double z = 0.5 * kD; z < kL; z += kD)
        for (double x = -kR; x <= kR; x += kD)
            for (double y = -kR; y <= kR; y += kD) {
                if (std::hypot(x, y) > kR - 0.5 * kD || y > slope * x) continue;
                s.id.push_back(std::uint32_t(s.id.size()));
                s.position_m.push_back({x, y, z});
                s.velocity_m_s.push_back({});
                s.diameter_m.push_back(kD);
            }
    return s;
}

// Two revolutions, ten snapshots each: 30 degrees for the first, 40 for the second.
std::vector<Snapshot> two_revolutions() {
    std::vector<Snapshot> run;
    for (int k = 0; k <= 20; ++k)
        run.push_back(tilted_bed(k < 10 ? 30.0 : 40.0, 5.0 + k * kPeriod / 10, 1000 + 100 * k));
    return run;
}

AngleMeterSpec spec(double slice_width_m = 0.004) { return {slice_width_m, {kD, 0.6, 5.0}, false}; }
}  // namespace

TEST_CASE("angle meter: a meter restored from its saved state continues exactly", "[unit][analysis]") {
    const auto run = two_revolutions();
    AngleMeter whole(spec()), first_part(spec());
    for (const auto& s : run) whole.on_snapshot(s);
    for (int k = 0; k < 7; ++k) first_part.on_snapshot(run[k]);
    // Through text, as a checkpoint header stores it.
    AngleMeter resumed = AngleMeter::from_state(nlohmann::json::parse(first_part.state().dump()));
    for (std::size_t k = 7; k < run.size(); ++k) resumed.on_snapshot(run[k]);
    CHECK(resumed.results().dump() == whole.results().dump());
    CHECK(whole.results()["theta_middle_deg"]["value"].get<double>() == Approx(35.2).margin(1.0));

    AngleMeter other(spec(0.006));
    CHECK_THROWS_WITH(other.restore(first_part.state()), Catch::Matchers::Contains("otherwise"));
    CHECK_THROWS(AngleMeter::from_state(nlohmann::json::object()));
}

TEST_CASE("window meter: the snapshots of repose measure's window, and their angle", "[unit][analysis]") {
    const auto run = two_revolutions();
    std::vector<double> times;
    for (const auto& s : run) times.push_back(s.time_s);
    WindowMeter first("first", {0, 1}, spec(), kPeriod, kPeriod / 10),
        second("second", {1, 0}, spec(), kPeriod, kPeriod / 10), wide("wide", {}, spec(0.006), kPeriod, kPeriod / 10);
    for (const auto& s : run) first.on_snapshot(s), second.on_snapshot(s), wide.on_snapshot(s);

    // The same snapshots, and so the same numbers, as window_snapshots() picks for `repose measure`.
    AngleMeter picked(spec());
    for (std::size_t k : window_snapshots(times, kPeriod, {0, 1})) picked.on_snapshot(run[k]);
    const nlohmann::json r = first.results(run[0].size());
    CHECK(r["theta_middle_deg"] == picked.results()["theta_middle_deg"]);
    CHECK(r["window"]["snapshots"] == 11);
    CHECK(r["window"]["of_snapshots"] == 21);
    CHECK(r["observed"]["steps"] == 2000);  // what a run ending with the window would have cost
    CHECK(r["observed"]["simulated_s"].get<double>() == Approx(7.0));

    // The second revolution alone reads the 40-degree bed.
    const nlohmann::json late = second.results(run[0].size());
    CHECK(late["window"]["snapshots"] == 11);
    CHECK(late["window"]["first_time_s"].get<double>() == Approx(7.0));
    CHECK(late["theta_middle_deg"]["value"].get<double>() == Approx(40.0).margin(1.0));
    CHECK(wide.results(run[0].size())["slices"] == 2);

    // Saved mid-run and restored: the same results.
    WindowMeter a("second", {1, 0}, spec(), kPeriod, kPeriod / 10), b("second", {1, 0}, spec(), kPeriod, kPeriod / 10);
    for (int k = 0; k < 13; ++k) a.on_snapshot(run[k]);
    b.restore(nlohmann::json::parse(a.state().dump()));
    for (std::size_t k = 13; k < run.size(); ++k) b.on_snapshot(run[k]);
    CHECK(b.results(run[0].size()).dump() == late.dump());
    WindowMeter renamed("other", {1, 0}, spec(), kPeriod, kPeriod / 10);
    CHECK_THROWS(renamed.restore(a.state()));
}
