// An accuracy-driven run length (phases.length "accuracy"): the transient ends when every
// angle the scene needs has become stationary, and the measurement when every quantity it
// needs has reached its target error, each phase between a floor and a ceiling of revolutions
// (engine/run_phases.hpp asks at each snapshot past the floor).
#pragma once
#include <string>

#include "analysis/angle_meter.hpp"

namespace repose {

struct RunLengthTargets {
    double error_deg = 0;         // analysis.target_error_deg: each needed angle's block standard error
    double endcap_error_deg = 0;  // analysis.target_error_endcap_deg: the end caps' own (0: error_deg)
    double zeta_rel = 0;          // analysis.target_error_zeta_rel: zeta's fit error over zeta (0: none)
    // What analysis.needs asks for: a profile needs both angles (and zeta, when zeta_rel is set).
    bool theta_middle = false, theta_endcap = false, profile = false;
};

struct PhaseDecision {
    bool done = false;
    std::string why;  // in words, for result.json and the log: what held, or what did not yet
};

// The transient: the MSER rule (analysis/stationarity.hpp) finds a truncation point in the
// first half of the series of every needed angle (the middle's; the end caps' too when the
// scene needs them) measured on the transient's snapshots.
PhaseDecision transient_decision(const AngleMeter& transient_meter, const RunLengthTargets& targets);

// Whether every needed quantity's error is at most its target now (the angles' block errors;
// zeta's profile-fit error over zeta), from at least kLeastSamplesToStop snapshots.
PhaseDecision errors_reached(const AngleMeter& meter, const RunLengthTargets& targets);

// The measurement's rule: the errors must have stayed at their targets over the last fifth of
// the snapshots (every check since the series was 4/5 of its length passed). Stopping at the
// first check that passes would stop on an error estimate at a low fluctuation, and report it
// (the stopping-rule study, data/studies/run_length/, measures the coverage this rule gives).
// Its state (since when the checks pass) is a checkpoint's, so a resumed run decides alike.
struct MeasureRule {
    std::size_t passing_since = 0;  // snapshots when the current run of passing checks began; 0: none
    PhaseDecision decide(const AngleMeter& meter, const RunLengthTargets& targets);
    // The rule on one check: `now` (errors_reached after the n-th snapshot) held long enough.
    PhaseDecision hold(PhaseDecision now, std::size_t snapshots);
};

// Whether the measure rule should be asked after the n-th snapshot: at every snapshot while
// there are few, then at about every 1/32 of the series (the meter's results grow with n).
bool worth_asking(std::size_t snapshots);

}  // namespace repose
