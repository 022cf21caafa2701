// Weighted nonlinear least squares (Eigen's Levenberg-Marquardt), with parameter standard
// errors from the covariance (J^T W J)^-1 at the optimum. Errors are the data's own
// (sigma as given), so the reduced chi-square says whether those errors were honest.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace repose {

using Model = std::function<double(double x, const std::vector<double>& p)>;

struct FitResult {
    std::vector<double> value, error;  // per parameter
    std::vector<std::vector<double>> covariance;
    double chi2 = 0, reduced_chi2 = 0;
    int dof = 0;
    bool converged = false;
    bool weighted = false;  // by the data's errors (else unweighted, errors scaled by the scatter)
};

// sigma empty: unweighted (all 1), and errors are scaled by sqrt(reduced chi-square).
FitResult fit_least_squares(const Model& model, std::vector<double> start, const std::vector<double>& x,
                            const std::vector<double>& y, const std::vector<double>& sigma);

}  // namespace repose
