#include "least_squares.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

namespace repose {

namespace {
struct Residuals {
    typedef double Scalar;
    enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
    typedef Eigen::VectorXd InputType;
    typedef Eigen::VectorXd ValueType;
    typedef Eigen::MatrixXd JacobianType;
    const Model* model;
    const std::vector<double>*x, *y, *w;
    int n_params;
    int inputs() const { return n_params; }
    int values() const { return int(x->size()); }
    int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
        std::vector<double> params(p.data(), p.data() + p.size());
        for (std::size_t i = 0; i < x->size(); ++i) {
            double f = (*model)((*x)[i], params);
            r[int(i)] = std::isfinite(f) ? ((*y)[i] - f) * (*w)[i] : 1e150;
        }
        return 0;
    }
};
}  // namespace

FitResult fit_least_squares(const Model& model, std::vector<double> start, const std::vector<double>& x,
                            const std::vector<double>& y, const std::vector<double>& sigma) {
    FitResult out;
    const int n = int(x.size()), k = int(start.size());
    std::vector<double> w(x.size(), 1.0);
    const bool weighted = !sigma.empty();
    out.weighted = weighted;
    if (weighted)
        for (std::size_t i = 0; i < x.size(); ++i) w[i] = 1.0 / sigma[i];
    out.dof = n - k;
    if (n < k) return out;

    Residuals f{&model, &x, &y, &w, k};
    Eigen::NumericalDiff<Residuals> numeric(f);
    Eigen::LevenbergMarquardt<Eigen::NumericalDiff<Residuals>> lm(numeric);
    lm.parameters.maxfev = 4000;
    lm.parameters.xtol = 1e-12;
    lm.parameters.ftol = 1e-12;
    Eigen::VectorXd p = Eigen::Map<Eigen::VectorXd>(start.data(), k);
    int status = lm.minimize(p);
    // 1-4: converged; 6-8: tolerances too small to improve further (also converged);
    // 5: too many evaluations; 0 or below: bad input.
    out.converged = status > 0 && status != 5;

    Eigen::VectorXd r(n);
    f(p, r);
    out.chi2 = r.squaredNorm();
    out.reduced_chi2 = out.dof > 0 ? out.chi2 / out.dof : 0.0;
    // Jacobian of the weighted residuals by central differences, for the covariance.
    Eigen::MatrixXd J(n, k);
    for (int j = 0; j < k; ++j) {
        double h = 1e-6 * std::max(std::abs(p[j]), 1e-6);
        Eigen::VectorXd a = p, b = p, ra(n), rb(n);
        a[j] += h;
        b[j] -= h;
        f(a, ra);
        f(b, rb);
        J.col(j) = -(ra - rb) / (2 * h);
    }
    Eigen::MatrixXd cov = (J.transpose() * J).completeOrthogonalDecomposition().pseudoInverse();
    if (!weighted && out.dof > 0) cov *= out.reduced_chi2;
    out.value.assign(p.data(), p.data() + k);
    out.error.resize(k);
    out.covariance.assign(k, std::vector<double>(k));
    for (int i = 0; i < k; ++i) {
        out.error[i] = std::sqrt(std::max(cov(i, i), 0.0));
        for (int j = 0; j < k; ++j) out.covariance[i][j] = cov(i, j);
    }
    if (!std::all_of(out.error.begin(), out.error.end(), [](double e) { return std::isfinite(e); }))
        out.converged = false;
    return out;
}

}  // namespace repose
