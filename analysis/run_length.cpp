#include "run_length.hpp"

#include <cmath>
#include <cstdio>

#include "analysis/stationarity.hpp"

namespace repose {

namespace {

std::string truncation_text(const char* what, const Truncation& t) {
    char buf[200];
    if (t.stationary)
        std::snprintf(buf, sizeof buf, "%s stationary after %zu of %zu snapshots", what, t.discard, t.samples);
    else
        std::snprintf(buf, sizeof buf, "%s still drifting over %zu snapshots", what, t.samples);
    return buf;
}

// A number of an object among the meter's results (theta_middle_deg's "err", fit's "zeta_m"),
// NaN where null or absent.
double number_in(const nlohmann::json& parent, const char* key, const char* field) {
    const auto it = parent.find(key);
    if (it == parent.end() || !it->is_object()) return NAN;
    const auto f = it->find(field);
    return f != it->end() && f->is_number() ? f->get<double>() : NAN;
}

std::string error_text(const char* what, double err, double target, const char* unit) {
    char buf[160];
    if (!std::isfinite(err))
        std::snprintf(buf, sizeof buf, "%s has no error yet", what);
    else
        std::snprintf(buf, sizeof buf, "%s +- %.3g %s (target %.3g)", what, err, unit, target);
    return buf;
}

}  // namespace

PhaseDecision transient_decision(const AngleMeter& meter, const RunLengthTargets& targets) {
    PhaseDecision d;
    d.done = true;
    auto check = [&](const char* what, const std::vector<double>& series) {
        const Truncation t = mser_truncation(series);
        const bool ok = t.stationary && series.size() >= kLeastSamplesToStop;
        d.done = d.done && ok;
        d.why += (d.why.empty() ? "" : "; ") + truncation_text(what, t);
    };
    if (targets.theta_middle || !targets.theta_endcap) check("the middle angle", meter.middle_series());
    if (targets.theta_endcap) check("the end-cap angle", meter.endcap_series());
    return d;
}

PhaseDecision errors_reached(const AngleMeter& meter, const RunLengthTargets& targets) {
    PhaseDecision d;
    if (meter.snapshots() < kLeastSamplesToStop) {
        d.why = "fewer than " + std::to_string(kLeastSamplesToStop) + " snapshots";
        return d;
    }
    const nlohmann::json r = meter.results();
    d.done = true;
    auto check = [&](const char* what, double err, double target, const char* unit) {
        d.done = d.done && std::isfinite(err) && err <= target;
        d.why += (d.why.empty() ? "" : "; ") + error_text(what, err, target, unit);
    };
    if (targets.theta_middle || !targets.theta_endcap)
        check("theta_middle", number_in(r, "theta_middle_deg", "err"), targets.error_deg, "deg");
    if (targets.theta_endcap)
        check("theta_endcap", number_in(r, "theta_endcap_deg", "err"),
              targets.endcap_error_deg > 0 ? targets.endcap_error_deg : targets.error_deg, "deg");
    if (targets.profile && targets.zeta_rel > 0) {
        const double zeta = number_in(r, "fit", "zeta_m"), err = number_in(r, "fit", "zeta_err_m");
        check("zeta / its value", zeta > 0 ? err / zeta : NAN, targets.zeta_rel, "");
    }
    return d;
}

PhaseDecision MeasureRule::decide(const AngleMeter& meter, const RunLengthTargets& targets) {
    return hold(errors_reached(meter, targets), meter.snapshots());
}

PhaseDecision MeasureRule::hold(PhaseDecision d, std::size_t n) {
    if (!d.done) {
        passing_since = 0;
        return d;
    }
    if (passing_since == 0) passing_since = n;
    // Held since the series was at most 4/5 of its length: over its last fifth.
    d.done = 5 * passing_since <= 4 * n;
    char buf[120];
    std::snprintf(buf, sizeof buf, "; at the targets since snapshot %zu of %zu", passing_since, n);
    d.why += buf;
    return d;
}

bool worth_asking(std::size_t n) {
    if (n < kLeastSamplesToStop) return false;
    if (n <= 64) return true;
    return n % (n / 32) == 0;
}

}  // namespace repose
