// The search of `repose calibrate`: free parameters in a box, targets with errors, and a
// model whose every evaluation is itself a noisy measurement (an angle of repose carries a
// statistical error of 0.1-0.3 deg). It knows nothing of scenes or runs: it proposes
// parameter vectors and is told what the model measured there, so a unit test can drive it
// with an analytic function and `repose calibrate` with figure-set runs.
//
// The method, a sequential response surface (docs/calibration.md says why this one):
//  1. Screen: a star design around the start, c and c +- h_j e_j for each parameter j. The
//     star's finite differences are the sensitivities dy_i/dtheta_j with their errors; a
//     parameter that moves no target by 2 sigma across its star is reported as such.
//  2. Fit: per target, a linear response y_i(theta) = a_i + J_i (theta - c) by weighted least
//     squares (weights 1/s^2, s the model's own error bar) on the evaluations of the current
//     star and every step since. When the linear surface scatters more than its errors allow
//     (pooled chi2 > dof + 3 sqrt(2 dof): curvature, as friction showed on the paper's drum,
//     where the star's centre stood 1.8 deg off the line through its arms), the surface gets a
//     pure quadratic term u_j^2 in every parameter the design holds at three levels or more
//     (a second-order surface without cross terms: the star cannot see those); what
//     scatter remains scales its covariance by chi2/dof.
//  3. Step: Gauss-Newton on chi2(theta) = sum_i (y_i - a_i - J_i u)^2 / (sigma_i^2 + var a_i(u)),
//     u the scaled offset (theta - c)/(max - min), through the eigenvectors of the Fisher matrix
//     F = J^T V^-1 J: a direction whose 1-sigma length exceeds `identifiable_fraction` of the box
//     is not identified by the targets, gets no step, and its parameters are reported as not
//     identifiable. The step is limited to 4 star widths and clipped into the box.
//  4. A step that lands more than h/2 from the star's centre starts a new star around it (a
//     step that joins a star fitted far from it makes a lopsided design whose errors were
//     measured to be understated 1.7x on the stand-in model); one inside
//     joins the current fit. The search has converged when a new estimate moves less than
//     its own 1-sigma ellipsoid ((d theta)^T C^-1 d theta < 1) from the previous one; it then
//     runs the estimate once more ("verify"), so the calibrated point is measured, not only
//     predicted.
//  5. The verifying run is checked twice, each with chi2 over its n measured values at most
//     n + 4 sqrt(2 n): against the targets, and against the surface's own prediction there
//     (the run's and the prediction's errors in quadrature). On the targets: converged. Off
//     the targets but on the surface: the surface holds and these parameters cannot fit the
//     targets any better, which is a result ("targets missed", with the targets that miss),
//     not a reason to search on. Off the surface: the surface was wrong there, and the search
//     starts a new star at half the step around the best point measured so far, at most
//     `restarts` times, and then ends as "not verified" with the best estimate it has.
//     (Checked on the targets alone, a model that cannot reach them restarted until its
//     budget or its restarts ran out, wherever the surface stood.)
//  Convergence also asks that the estimate lie within half a star width of the star's centre
//  in every parameter: a far estimate with a wide ellipsoid (large residuals make large slope
//  errors), or one moved along a direction that mixes parameters none of which is identified
//  alone, is a step to a new star, not a point to verify: a surface's prediction beyond its
//  star has errors wide enough to agree with any run.
// Everything is a function of the evaluations told so far, so replaying them (a resumed
// calibration, whose runs are all in the cache) proposes the same points again.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace repose {

struct FreeParameter {
    std::string key;  // a scene key path ("contact.friction_pp")
    double min = 0, max = 0, start = 0;
    double step = 0;  // the star's half-width; 0: a sixth of max - min
    // The search moves log10 of the scene's value ("scale": "log" in the file): min, max, start
    // and step above are then log10 values, the step in decades. For a parameter whose effect
    // spans decades (a damping ratio), where a linear star would be all one end of the range.
    bool log10_scale = false;
    double scene_value(double search_value) const { return log10_scale ? std::pow(10.0, search_value) : search_value; }
    // What reports call it: the search's own coordinate.
    std::string name() const { return log10_scale ? "log10(" + key + ")" : key; }
};

struct Measured {
    double value = NAN, error = NAN;
    bool ok() const { return std::isfinite(value) && std::isfinite(error) && error > 0; }
};

struct Evaluation {
    std::vector<double> theta;
    std::vector<Measured> values;  // the model's, one per target (not ok: that target failed there)
    std::string stage;             // "screen", "step", "verify"
    double cost_core_s = 0;        // what it cost (the runs' own records)
};

struct SearchSettings {
    std::size_t max_evaluations = 40;
    double max_core_s = std::numeric_limits<double>::infinity();
    double identifiable_fraction = 0.5;
    bool screen_only = false;  // end after the screen (its sensitivities and the first estimate, not run)
    std::size_t restarts = 1;  // new stars at half the step after verifying runs that miss the targets
};

// Does a verifying run agree with its targets? chi2 over n measured targets (the targets' and
// the run's errors in quadrature) within n + 4 sqrt(2 n), exceeded by honest errors 0.1 % of the time.
bool verification_agrees(double chi2, int n);
double verification_chi2_limit(int n);  // n + 4 sqrt(2 n)

struct Sensitivity {
    Eigen::MatrixXd slope, slope_err;  // targets x parameters: d target / d parameter, per unit of it
    std::vector<bool> moves;           // per parameter: some target moves by 2 sigma across the star
    std::vector<double> step;          // the star's half-widths used
};

struct CalibrationFit {
    std::vector<double> theta, err;           // err NaN: not identified
    Eigen::MatrixXd covariance, correlation;  // parameters x parameters (zero rows: not identified)
    std::vector<bool> identified;
    std::vector<std::string> unidentified;               // the directions the targets leave open, in words
    std::vector<double> predicted, predicted_err, pull;  // per target at theta (the response surface)
    Eigen::MatrixXd jacobian;                            // targets x parameters, per unit of each parameter
    double chi2 = NAN;
    int dof = 0;
    std::size_t points = 0;  // evaluations in the fit
    std::vector<double> centre;
    std::vector<bool> quadratic;  // per parameter: the surface has a u_j^2 term (the linear one lacked fit)
    double linear_chi2 = NAN;     // the linear surface's pooled lack of fit on the same points, when tested
    int linear_dof = 0;
};

enum class SearchState { evaluate, converged, budget_spent, screened, unverified, targets_missed, failed };
const char* search_state_name(SearchState s);

class ResponseSurfaceSearch {
public:
    ResponseSurfaceSearch(std::vector<FreeParameter> parameters, std::vector<Measured> targets,
                          SearchSettings settings = {});

    // The parameter vectors to evaluate next (with their stage); empty once the search has
    // ended, and state() says why.
    std::vector<std::vector<double>> propose();
    const std::string& proposed_stage() const { return proposed_stage_; }
    // The model's measurements at the vectors of the last proposal, in the same order.
    void observe(const std::vector<Evaluation>& evaluations);

    SearchState state() const { return state_; }
    const std::string& reason() const { return reason_; }
    const std::vector<Evaluation>& history() const { return history_; }
    bool screened() const { return screened_; }
    const Sensitivity& sensitivity() const { return sensitivity_; }
    bool has_fit() const { return has_fit_; }
    const CalibrationFit& fit() const { return fit_; }  // the latest; at the end, the calibration
    // chi2 of one evaluation's own measurements against the targets (the objective's trace).
    double objective(const Evaluation& e) const;
    double spent_core_s() const;
    const std::vector<FreeParameter>& parameters() const { return parameters_; }
    const std::vector<Measured>& targets() const { return targets_; }
    std::size_t restarts() const { return restarts_; }

private:
    std::vector<std::vector<double>> star(const std::vector<double>& centre, bool with_centre) const;
    void compute_sensitivity();
    void observe_verification();
    // Fits the surface on local_, steps, fills `out`; predictions at report_at (else at the estimate).
    bool fit_local(CalibrationFit& out, std::vector<double>& estimate, const std::vector<double>* report_at);
    void finish(SearchState state, const std::string& why);
    // The verifying run against the surface's prediction there (fit_ made the estimate).
    struct SurfaceCheck {
        double chi2 = 0;
        int n = 0;
        std::vector<std::pair<std::size_t, double>> worst;  // the two targets the run misses most, and by how
                                                            // many sigma
    };
    SurfaceCheck check_against_surface(const Evaluation& v) const;

    std::vector<FreeParameter> parameters_;
    std::vector<Measured> targets_;
    SearchSettings settings_;
    std::vector<double> h_, range_;
    std::vector<Evaluation> history_;
    std::vector<std::size_t> local_;  // indices of the evaluations in the current fit
    std::vector<double> centre_, previous_estimate_, next_;
    enum class Phase { screen, step, verify, done } phase_ = Phase::screen;
    bool step_outside_ = false, screened_ = false, has_fit_ = false;
    std::size_t restarts_ = 0;  // new stars after a verifying run missed
    std::vector<std::vector<double>> pending_;
    std::string proposed_stage_, reason_;
    SearchState state_ = SearchState::evaluate;
    Sensitivity sensitivity_;
    CalibrationFit fit_;
};

}  // namespace repose
