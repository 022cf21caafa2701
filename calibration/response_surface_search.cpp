#include "response_surface_search.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace repose {

namespace {

constexpr double kStepLimitStars = 4;           // a step goes at most this many star widths
constexpr double kQuadraticStepLimitStars = 2;  // ... on a curved surface
constexpr double kOutsideStars = 0.5;           // a step farther than this many star widths starts a new star
constexpr double kMinChi2Scale = 1;             // regressions are never trusted beyond their errors

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

}  // namespace

double verification_chi2_limit(int n) { return n + 4 * std::sqrt(2.0 * n); }

bool verification_agrees(double chi2, int n) { return n > 0 && chi2 <= verification_chi2_limit(n); }

const char* search_state_name(SearchState s) {
    switch (s) {
        case SearchState::evaluate: return "running";
        case SearchState::converged: return "converged";
        case SearchState::budget_spent: return "budget spent";
        case SearchState::screened: return "screened";
        case SearchState::unverified: return "not verified";
        case SearchState::targets_missed: return "converged, targets missed";
        default: return "failed";
    }
}

ResponseSurfaceSearch::ResponseSurfaceSearch(std::vector<FreeParameter> parameters, std::vector<Measured> targets,
                                             SearchSettings settings)
    : parameters_(std::move(parameters)), targets_(std::move(targets)), settings_(settings) {
    if (parameters_.empty()) throw std::invalid_argument("no free parameters");
    for (const auto& p : parameters_) {
        if (!(p.min < p.max) || !(p.start >= p.min && p.start <= p.max))
            throw std::invalid_argument(p.key + ": expected min < max and start within them");
        const double range = p.max - p.min;
        range_.push_back(range);
        // At most a third of the box, so that two star points always fit beside the centre.
        h_.push_back(std::min(p.step > 0 ? p.step : range / 6, range / 3));
        centre_.push_back(p.start);
    }
    previous_estimate_ = centre_;
}

double ResponseSurfaceSearch::spent_core_s() const {
    double s = 0;
    for (const auto& e : history_) s += e.cost_core_s;
    return s;
}

double ResponseSurfaceSearch::objective(const Evaluation& e) const {
    double chi2 = 0;
    int n = 0;
    for (std::size_t i = 0; i < targets_.size() && i < e.values.size(); ++i) {
        if (!e.values[i].ok()) continue;
        const double d = e.values[i].value - targets_[i].value;
        chi2 += d * d / (targets_[i].error * targets_[i].error + e.values[i].error * e.values[i].error);
        ++n;
    }
    return n ? chi2 : NAN;
}

std::vector<std::vector<double>> ResponseSurfaceSearch::star(const std::vector<double>& c, bool with_centre) const {
    std::vector<std::vector<double>> out;
    if (with_centre) out.push_back(c);
    for (std::size_t j = 0; j < c.size(); ++j) {
        const double h = h_[j], lo = parameters_[j].min, hi = parameters_[j].max;
        // Symmetric where the box allows, else both on the open side.
        std::pair<double, double> pair{c[j] - h, c[j] + h};
        if (pair.second > hi) pair = {c[j] - 2 * h, c[j] - h};
        if (pair.first < lo) pair = {c[j] + h, c[j] + 2 * h};
        if (pair.first < lo || pair.second > hi) pair = {lo, hi};
        for (double v : {pair.first, pair.second}) {
            auto t = c;
            t[j] = v;
            out.push_back(t);
        }
    }
    return out;
}

void ResponseSurfaceSearch::compute_sensitivity() {
    const std::size_t m = targets_.size(), p = parameters_.size();
    sensitivity_.slope = Eigen::MatrixXd::Constant(Eigen::Index(m), Eigen::Index(p), NAN);
    sensitivity_.slope_err = sensitivity_.slope;
    sensitivity_.moves.assign(p, false);
    sensitivity_.step = h_;
    for (std::size_t j = 0; j < p; ++j) {
        const Evaluation& a = history_[local_[1 + 2 * j]];
        const Evaluation& b = history_[local_[2 + 2 * j]];
        const double dtheta = b.theta[j] - a.theta[j];
        for (std::size_t i = 0; i < m; ++i) {
            if (!a.values[i].ok() || !b.values[i].ok()) continue;
            const double s = (b.values[i].value - a.values[i].value) / dtheta;
            const double e = std::hypot(a.values[i].error, b.values[i].error) / std::abs(dtheta);
            sensitivity_.slope(Eigen::Index(i), Eigen::Index(j)) = s;
            sensitivity_.slope_err(Eigen::Index(i), Eigen::Index(j)) = e;
            if (std::abs(s) > 2 * e) sensitivity_.moves[j] = true;
        }
    }
}

namespace {

// The response surface's basis in the scaled offset u: 1, u_j, and u_j^2 where the parameter
// has a quadratic term.
struct SurfaceBasis {
    std::vector<Eigen::Index> quad_col;  // per parameter: the column of u_j^2, or -1
    Eigen::Index cols = 0;

    explicit SurfaceBasis(std::size_t p) : quad_col(p, -1), cols(Eigen::Index(p) + 1) {}
    bool quadratic() const {
        return std::any_of(quad_col.begin(), quad_col.end(), [](Eigen::Index c) { return c >= 0; });
    }
    Eigen::VectorXd x(const Eigen::VectorXd& u) const {
        Eigen::VectorXd v = Eigen::VectorXd::Zero(cols);
        v(0) = 1;
        v.segment(1, u.size()) = u;
        for (std::size_t j = 0; j < quad_col.size(); ++j)
            if (quad_col[j] >= 0) v(quad_col[j]) = u(Eigen::Index(j)) * u(Eigen::Index(j));
        return v;
    }
    // d x / d u, cols x P.
    Eigen::MatrixXd dx(const Eigen::VectorXd& u) const {
        const Eigen::Index P = u.size();
        Eigen::MatrixXd d = Eigen::MatrixXd::Zero(cols, P);
        d.block(1, 0, P, P).setIdentity();
        for (std::size_t j = 0; j < quad_col.size(); ++j)
            if (quad_col[j] >= 0) d(quad_col[j], Eigen::Index(j)) = 2 * u(Eigen::Index(j));
        return d;
    }
};

struct TargetSurface {
    Eigen::VectorXd beta;
    Eigen::MatrixXd cov;
    bool usable = false;
};

}  // namespace

bool ResponseSurfaceSearch::fit_local(CalibrationFit& out, std::vector<double>& estimate,
                                      const std::vector<double>* report_at) {
    const std::size_t m = targets_.size(), p = parameters_.size();
    const Eigen::Index P = Eigen::Index(p);
    auto u_of = [&](const Evaluation& e) {
        Eigen::VectorXd u(P);
        for (std::size_t j = 0; j < p; ++j) u(Eigen::Index(j)) = (e.theta[j] - centre_[j]) / range_[j];
        return u;
    };
    // Weighted least squares per target on the evaluations of the current fit.
    auto fit_all = [&](const SurfaceBasis& basis, std::vector<TargetSurface>& surfaces, double& pooled_chi2,
                       double& pooled_dof) {
        surfaces.assign(m, {});
        pooled_chi2 = pooled_dof = 0;
        for (std::size_t i = 0; i < m; ++i) {
            std::vector<std::size_t> rows;
            for (std::size_t k : local_)
                if (history_[k].values[i].ok()) rows.push_back(k);
            if (Eigen::Index(rows.size()) < basis.cols) continue;
            Eigen::MatrixXd X(Eigen::Index(rows.size()), basis.cols);
            Eigen::VectorXd y(X.rows()), w(X.rows());
            for (std::size_t r = 0; r < rows.size(); ++r) {
                const Evaluation& e = history_[rows[r]];
                X.row(Eigen::Index(r)) = basis.x(u_of(e)).transpose();
                y(Eigen::Index(r)) = e.values[i].value;
                w(Eigen::Index(r)) = 1 / (e.values[i].error * e.values[i].error);
            }
            const Eigen::MatrixXd A = X.transpose() * w.asDiagonal() * X;
            Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
            if (lu.rank() < basis.cols) continue;  // the design does not span the surface for this target
            const Eigen::MatrixXd Ainv = lu.inverse();
            TargetSurface& s = surfaces[i];
            s.beta = Ainv * X.transpose() * w.asDiagonal() * y;
            const Eigen::VectorXd resid = y - X * s.beta;
            pooled_chi2 += resid.dot(w.asDiagonal() * resid);
            pooled_dof += double(rows.size()) - double(basis.cols);
            s.cov = Ainv;
            s.usable = true;
        }
    };

    SurfaceBasis basis(p);
    std::vector<TargetSurface> surf;
    double pooled_chi2 = 0, pooled_dof = 0;
    fit_all(basis, surf, pooled_chi2, pooled_dof);
    out.quadratic.assign(p, false);
    out.linear_chi2 = pooled_dof > 0 ? pooled_chi2 : NAN;
    out.linear_dof = int(pooled_dof);
    // Curvature: the linear surface misses its own points by more than their errors allow.
    if (pooled_dof > 0 && pooled_chi2 > pooled_dof + 3 * std::sqrt(2 * pooled_dof)) {
        SurfaceBasis second(p);
        for (std::size_t j = 0; j < p; ++j) {
            std::vector<double> levels;
            for (std::size_t k : local_) {
                const double u = (history_[k].theta[j] - centre_[j]) / range_[j];
                if (std::none_of(levels.begin(), levels.end(), [&](double l) { return std::abs(l - u) < 1e-9; }))
                    levels.push_back(u);
            }
            if (levels.size() >= 3) second.quad_col[j] = second.cols++;
        }
        if (second.quadratic()) {
            std::vector<TargetSurface> s2;
            double c2 = 0, d2 = 0;
            fit_all(second, s2, c2, d2);
            auto usable_count = [](const std::vector<TargetSurface>& v) {
                return std::count_if(v.begin(), v.end(), [](const TargetSurface& s) { return s.usable; });
            };
            // Only where every target the line could fit keeps a surface.
            if (usable_count(s2) == usable_count(surf)) {
                basis = second, surf = std::move(s2), pooled_chi2 = c2, pooled_dof = d2;
                for (std::size_t j = 0; j < p; ++j) out.quadratic[j] = basis.quad_col[j] >= 0;
            }
        }
    }
    // Lack of fit (curvature, errors that understate the scatter) pooled over the targets,
    // which share the design: one factor, steadier than each target's few degrees of freedom.
    const double scale = pooled_dof > 0 ? std::max(kMinChi2Scale, pooled_chi2 / pooled_dof) : 1.0;
    std::size_t n_usable = 0;
    for (auto& s : surf)
        if (s.usable) s.cov *= scale, ++n_usable;
    if (n_usable == 0) return false;
    const bool second_order = basis.quadratic();

    // The surface's slope in u at u, and that slope's covariance (on the linear surface the
    // fitted coefficients and their covariance, exactly: dx/du is 0 and 1 there).
    auto slope = [&](const TargetSurface& s, const Eigen::VectorXd& u) -> Eigen::VectorXd {
        return basis.dx(u).transpose() * s.beta;
    };
    auto slope_cov = [&](const TargetSurface& s, const Eigen::VectorXd& u) -> Eigen::MatrixXd {
        const Eigen::MatrixXd d = basis.dx(u);
        return d.transpose() * s.cov * d;
    };
    auto variance = [&](std::size_t i, const Eigen::VectorXd& u) {
        const Eigen::VectorXd x = basis.x(u);
        return targets_[i].error * targets_[i].error + x.dot(surf[i].cov * x);
    };
    // The Fisher matrix at u and which of its eigenvectors the targets identify: they pin the
    // direction within a fraction of the box, and they respond along it beyond the noise of
    // the fitted slopes (a slope fitted to noise alone would otherwise look like information):
    // sum_i (J_i q)^2 / var(J_i q) against its chi-square mean under no response, m, plus 3
    // standard deviations. g is the Gauss-Newton gradient (residuals of the surface at u on
    // the curved surface; targets minus intercept on the linear one, whose step is solved from 0).
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig;
    std::vector<bool> direction_ok(p, false);
    std::vector<double> direction_response(p, 0.0);  // sum_i (J_i q)^2 / var(J_i q)
    const double response_needed = double(n_usable) + 3 * std::sqrt(2 * double(n_usable));
    auto fisher = [&](const Eigen::VectorXd& u, Eigen::VectorXd& g) {
        Eigen::MatrixXd F = Eigen::MatrixXd::Zero(P, P);
        g = Eigen::VectorXd::Zero(P);
        for (std::size_t i = 0; i < m; ++i) {
            if (!surf[i].usable) continue;
            const double V = variance(i, u);
            const Eigen::VectorXd J = slope(surf[i], u);
            F += J * J.transpose() / V;
            const double r =
                second_order ? targets_[i].value - surf[i].beta.dot(basis.x(u)) : targets_[i].value - surf[i].beta(0);
            g += J * r / V;
        }
        eig.compute(F);
        for (Eigen::Index k = 0; k < P; ++k) {
            const double lambda = eig.eigenvalues()(k);
            const Eigen::VectorXd q = eig.eigenvectors().col(k);
            double response = 0;
            for (std::size_t i = 0; i < m; ++i) {
                if (!surf[i].usable) continue;
                const double along = slope(surf[i], u).dot(q);
                const double var = q.dot(slope_cov(surf[i], u) * q);
                response += var > 0 ? along * along / var : 0;
            }
            direction_response[std::size_t(k)] = response;
            direction_ok[std::size_t(k)] =
                lambda > 0 && 1 / std::sqrt(lambda) < settings_.identifiable_fraction && response > response_needed;
        }
    };
    auto identified_step = [&](const Eigen::VectorXd& g) {
        Eigen::VectorXd step = Eigen::VectorXd::Zero(P);
        for (Eigen::Index k = 0; k < P; ++k)
            if (direction_ok[std::size_t(k)])
                step += eig.eigenvectors().col(k) * (eig.eigenvectors().col(k).dot(g) / eig.eigenvalues()(k));
        return step;
    };
    // A trust region of a few star widths (fewer on a curved surface, which extrapolates
    // worse), then the box.
    auto confine = [&](Eigen::VectorXd next) {
        const double limit = second_order ? kQuadraticStepLimitStars : kStepLimitStars;
        double worst = 0;
        for (std::size_t j = 0; j < p; ++j)
            worst = std::max(worst, std::abs(next(Eigen::Index(j))) * range_[j] / h_[j]);
        if (worst > limit) next *= limit / worst;
        for (std::size_t j = 0; j < p; ++j) {
            const double lo = (parameters_[j].min - centre_[j]) / range_[j],
                         hi = (parameters_[j].max - centre_[j]) / range_[j];
            next(Eigen::Index(j)) = std::clamp(next(Eigen::Index(j)), lo, hi);
        }
        return next;
    };

    Eigen::VectorXd u = Eigen::VectorXd::Zero(P), g;
    if (!second_order) {
        // Gauss-Newton on the linear surface; V depends on u through the surface's own error,
        // so iterate a few times.
        for (int iteration = 0; iteration < 4; ++iteration) {
            fisher(u, g);
            u = confine(identified_step(g));
        }
    } else {
        // Gauss-Newton on the curved surface, each step halved until chi2 falls.
        auto chi2_at = [&](const Eigen::VectorXd& v) {
            double c = 0;
            for (std::size_t i = 0; i < m; ++i) {
                if (!surf[i].usable) continue;
                const double r = targets_[i].value - surf[i].beta.dot(basis.x(v));
                c += r * r / variance(i, v);
            }
            return c;
        };
        double here = chi2_at(u);
        for (int iteration = 0; iteration < 50; ++iteration) {
            fisher(u, g);
            const Eigen::VectorXd step = identified_step(g);
            bool moved = false;
            for (double f = 1; f > 1e-3; f /= 2) {
                const Eigen::VectorXd candidate = confine(u + f * step);
                const double there = chi2_at(candidate);
                if (there < here) {
                    moved = (candidate - u).norm() > 1e-10;
                    u = candidate, here = there;
                    break;
                }
            }
            if (!moved) break;
        }
        fisher(u, g);  // identification and errors where the search ends
    }

    // Covariance in the identified subspace, back in the parameters' units.
    Eigen::MatrixXd Cu = Eigen::MatrixXd::Zero(P, P);
    out.identified.assign(p, true);
    out.unidentified.clear();
    std::vector<double> open_weight(p, 0.0);
    std::size_t n_identified_directions = 0;
    for (Eigen::Index k = 0; k < P; ++k) {
        const Eigen::VectorXd q = eig.eigenvectors().col(k);
        if (direction_ok[std::size_t(k)]) {
            Cu += q * q.transpose() / eig.eigenvalues()(k);
            ++n_identified_directions;
            continue;
        }
        for (std::size_t j = 0; j < p; ++j) open_weight[j] += q(Eigen::Index(j)) * q(Eigen::Index(j));
        // The direction in words: its main components, and how long its 1-sigma is.
        std::vector<std::size_t> order(p);
        for (std::size_t j = 0; j < p; ++j) order[j] = j;
        std::sort(order.begin(), order.end(),
                  [&](auto a, auto b) { return std::abs(q(Eigen::Index(a))) > std::abs(q(Eigen::Index(b))); });
        std::string text;
        for (std::size_t j : order) {
            const double c = q(Eigen::Index(j)) / q(Eigen::Index(order[0]));
            if (std::abs(c) < 0.2) continue;
            text += (text.empty() ? ""
                     : c < 0      ? " - "
                                  : " + ") +
                    (text.empty() || std::abs(std::abs(c) - 1) < 1e-3 ? "" : fmt(std::abs(c)) + " ") +
                    parameters_[j].name();
        }
        // Say which test it failed: a direction the targets would pin, but along which the
        // fitted slopes are within their own noise, wants a wider star or more runs, not
        // other targets.
        const double lambda = eig.eigenvalues()(k);
        std::string why;
        if (!(lambda > 0))
            why = " (no target moves along it)";
        else if (1 / std::sqrt(lambda) >= settings_.identifiable_fraction)
            why = " (its 1-sigma spans " + fmt(1 / std::sqrt(lambda)) + " of the box, in units of each range)";
        else
            why = " (the targets would pin it to " + fmt(1 / std::sqrt(lambda)) +
                  " of the box, in units of each range, but the fitted slopes along it are within their own noise: " +
                  fmt(direction_response[std::size_t(k)]) + " where " + fmt(response_needed) +
                  " is needed; a wider star or repeated runs would tell)";
        out.unidentified.push_back(text + why);
    }
    // A parameter with a fifth of its weight (|q_j| > 0.45) in an open direction is not identified.
    for (std::size_t j = 0; j < p; ++j) out.identified[j] = open_weight[j] < 0.2;
    // The slopes' own errors, acting on what the targets leave unfitted: a target the model
    // misses by r_i moves the estimate by F^-1 dJ_i r_i / V_i when its slope is off by dJ_i, a
    // term the prediction variance in V (which covers dJ_i u) does not hold.
    {
        Eigen::MatrixXd B = Eigen::MatrixXd::Zero(P, P);
        for (std::size_t i = 0; i < m; ++i) {
            if (!surf[i].usable) continue;
            const double V = variance(i, u);
            const double r = targets_[i].value - surf[i].beta.dot(basis.x(u));
            B += slope_cov(surf[i], u) * (r * r / (V * V));
        }
        Cu += Cu * B * Cu;
    }
    const Eigen::MatrixXd D = Eigen::Map<const Eigen::VectorXd>(range_.data(), P).asDiagonal();
    out.covariance = D * Cu * D;
    out.correlation = Eigen::MatrixXd::Zero(P, P);
    out.theta.assign(p, 0);
    out.err.assign(p, NAN);
    estimate.assign(p, 0);
    for (std::size_t j = 0; j < p; ++j) {
        estimate[j] = centre_[j] + u(Eigen::Index(j)) * range_[j];
        out.theta[j] = estimate[j];
        if (out.identified[j]) out.err[j] = std::sqrt(out.covariance(Eigen::Index(j), Eigen::Index(j)));
    }
    for (std::size_t a = 0; a < p; ++a)
        for (std::size_t b = 0; b < p; ++b)
            if (out.identified[a] && out.identified[b])
                out.correlation(Eigen::Index(a), Eigen::Index(b)) =
                    out.covariance(Eigen::Index(a), Eigen::Index(b)) / (out.err[a] * out.err[b]);
    out.jacobian = Eigen::MatrixXd::Constant(Eigen::Index(m), P, NAN);
    out.predicted.assign(m, NAN);
    out.predicted_err.assign(m, NAN);
    out.pull.assign(m, NAN);
    out.chi2 = 0;
    Eigen::VectorXd u_report = u;
    if (report_at)
        for (std::size_t j = 0; j < p; ++j) u_report(Eigen::Index(j)) = ((*report_at)[j] - centre_[j]) / range_[j];
    for (std::size_t i = 0; i < m; ++i) {
        if (!surf[i].usable) continue;
        const Eigen::VectorXd x = basis.x(u_report);
        out.predicted[i] = surf[i].beta.dot(x);
        out.predicted_err[i] = std::sqrt(std::max(0.0, x.dot(surf[i].cov * x)));
        out.pull[i] = (targets_[i].value - out.predicted[i]) / std::hypot(targets_[i].error, out.predicted_err[i]);
        out.chi2 += out.pull[i] * out.pull[i];
        const Eigen::VectorXd J = slope(surf[i], u_report);
        for (std::size_t j = 0; j < p; ++j)
            out.jacobian(Eigen::Index(i), Eigen::Index(j)) = J(Eigen::Index(j)) / range_[j];
    }
    out.dof = int(n_usable) - int(n_identified_directions);
    out.points = local_.size();
    out.centre = centre_;
    return true;
}

ResponseSurfaceSearch::SurfaceCheck ResponseSurfaceSearch::check_against_surface(const Evaluation& v) const {
    SurfaceCheck out;
    std::vector<std::pair<double, std::size_t>> by_pull;
    for (std::size_t i = 0; i < v.values.size() && i < fit_.predicted.size(); ++i) {
        if (!v.values[i].ok() || !std::isfinite(fit_.predicted[i])) continue;
        const double err2 = v.values[i].error * v.values[i].error + fit_.predicted_err[i] * fit_.predicted_err[i];
        const double d = v.values[i].value - fit_.predicted[i];
        out.chi2 += d * d / err2;
        ++out.n;
        by_pull.push_back(
            {(targets_[i].value - v.values[i].value) / std::hypot(targets_[i].error, v.values[i].error), i});
    }
    std::sort(by_pull.begin(), by_pull.end(), [](auto a, auto b) { return std::abs(a.first) > std::abs(b.first); });
    for (std::size_t k = 0; k < by_pull.size() && k < 2; ++k)
        out.worst.push_back({by_pull[k].second, by_pull[k].first});
    if (!out.n) out.chi2 = NAN;
    return out;
}

void ResponseSurfaceSearch::finish(SearchState state, const std::string& why) {
    state_ = state;
    reason_ = why;
    phase_ = Phase::done;
    pending_.clear();
}

std::vector<std::vector<double>> ResponseSurfaceSearch::propose() {
    if (phase_ == Phase::done) return {};
    if (pending_.empty()) {
        if (phase_ == Phase::screen) {
            pending_ = star(centre_, !screened_);
            proposed_stage_ = "screen";
        } else {
            pending_ = {next_};
            proposed_stage_ = phase_ == Phase::verify ? "verify" : "step";
        }
    }
    if (history_.size() + pending_.size() > settings_.max_evaluations) {
        finish(SearchState::budget_spent, "the budget of " + std::to_string(settings_.max_evaluations) +
                                              " evaluations is spent (" + std::to_string(history_.size()) +
                                              " run; the next " + proposed_stage_ + " needs " +
                                              std::to_string(pending_.size()) + " more)");
        return {};
    }
    if (spent_core_s() >= settings_.max_core_s) {
        finish(SearchState::budget_spent, "the budget of " + fmt(settings_.max_core_s / 3600) +
                                              " core-hours is spent (" + fmt(spent_core_s() / 3600) + " used)");
        return {};
    }
    return pending_;
}

namespace {

// The squared distance of `estimate` from `previous` in the fit's 1-sigma ellipsoid, over the
// identified parameters (a step inside it, below 1, moved less than the estimate's error).
double ellipsoid_distance2(const CalibrationFit& fit, const std::vector<double>& estimate,
                           const std::vector<double>& previous_estimate_) {
    const std::size_t p = estimate.size();
    Eigen::VectorXd d = Eigen::VectorXd::Zero(Eigen::Index(p));
    for (std::size_t j = 0; j < p; ++j)
        d(Eigen::Index(j)) = fit.identified[j] ? estimate[j] - previous_estimate_[j] : 0.0;
    Eigen::MatrixXd C = fit.covariance;
    for (std::size_t j = 0; j < p; ++j)
        if (!fit.identified[j])
            C.row(Eigen::Index(j)).setZero(), C.col(Eigen::Index(j)).setZero(), C(Eigen::Index(j), Eigen::Index(j)) = 1;
    return d.dot(C.completeOrthogonalDecomposition().pseudoInverse() * d);
}

}  // namespace

// After the verifying run: converged, the targets missed where the surface predicted the run,
// unverified, or a new star, closer, around the best point so far.
void ResponseSurfaceSearch::observe_verification() {
    // The calibration is the estimate that was run; its uncertainty is the fit that made
    // it (refitting with the verifying run would shrink the error of an estimate that
    // run took no part in).
    const Evaluation& v = history_.back();
    int n = 0;
    for (const auto& value : v.values) n += value.ok();
    const double chi2 = objective(v);
    if (verification_agrees(chi2, n))
        return finish(SearchState::converged,
                      "the estimate moved less than its 1-sigma ellipsoid; verified by a run at it (chi^2 " +
                          fmt(chi2) + " over " + std::to_string(n) + " targets)");
    const std::string missed = "the verifying run at the estimate missed the targets (chi^2 " + fmt(chi2) + " over " +
                               std::to_string(n) + " targets, more than " + fmt(verification_chi2_limit(n)) +
                               " allows)";
    const SurfaceCheck surface = check_against_surface(v);
    if (verification_agrees(surface.chi2, surface.n)) {
        // The surface predicted the run: the miss is the model's, not the search's.
        std::string worst;
        for (const auto& [i, pull] : surface.worst) {
            char b[96];
            std::snprintf(b, sizeof b, "%starget %zu %+.2g sigma", worst.empty() ? "" : ", ", i + 1, pull);
            worst += b;
        }
        return finish(SearchState::targets_missed,
                      missed + ", where the response surface predicted the run (chi^2 " + fmt(surface.chi2) + " over " +
                          std::to_string(surface.n) +
                          "): no values of these parameters fit the targets within their errors; the best fit "
                          "misses most at " +
                          worst);
    }
    if (restarts_ >= settings_.restarts)
        return finish(
            SearchState::unverified,
            missed +
                (restarts_ ? " after " + std::to_string(restarts_) + " new star(s) at a smaller step" : std::string()) +
                ": the run departs from the response surface's prediction there (chi^2 " + fmt(surface.chi2) +
                " over " + std::to_string(surface.n) + ")");
    // The surface was wrong there: measure it again, closer, around the best point so far.
    ++restarts_;
    std::size_t best = 0;
    for (std::size_t k = 1; k < history_.size(); ++k)
        if (objective(history_[k]) < objective(history_[best])) best = k;
    for (auto& h : h_) h /= 2;
    centre_ = history_[best].theta;
    local_ = {best};
    previous_estimate_ = centre_;
    phase_ = Phase::screen;
    return;
}

void ResponseSurfaceSearch::observe(const std::vector<Evaluation>& evaluations) {
    if (phase_ == Phase::done) throw std::logic_error("observe() after the search ended");
    if (evaluations.size() != pending_.size())
        throw std::logic_error("observe(): not the proposed number of evaluations");
    for (std::size_t k = 0; k < evaluations.size(); ++k) {
        Evaluation e = evaluations[k];
        e.theta = pending_[k];  // the proposal is the record, whatever rounding the caller did
        if (e.values.size() != targets_.size()) throw std::logic_error("observe(): one value per target expected");
        e.stage = proposed_stage_;
        local_.push_back(history_.size());
        history_.push_back(std::move(e));
    }
    pending_.clear();
    const Phase was = phase_;

    if (was == Phase::step && step_outside_) {
        // Far from the star the surface was fitted on: a new star around the new point.
        centre_ = history_.back().theta;
        local_ = {history_.size() - 1};
        previous_estimate_ = centre_;
        phase_ = Phase::screen;
        return;
    }
    if (was == Phase::screen && !screened_) {
        bool any = false;
        for (const auto& v : history_[local_[0]].values) any = any || v.ok();
        if (!any) return finish(SearchState::failed, "the model measured none of the targets at the start point");
        compute_sensitivity();
        screened_ = true;
    }
    if (was == Phase::verify) return observe_verification();
    CalibrationFit fit;
    std::vector<double> estimate;
    if (!fit_local(fit, estimate, nullptr))
        return finish(SearchState::failed, "too few evaluations measured the targets to fit a response surface");
    fit_ = fit;
    has_fit_ = true;
    if (settings_.screen_only)
        return finish(SearchState::screened,
                      "a screen only, as asked: the sensitivities, and the first estimate from them (not run)");
    // Converged when the new estimate lies inside the previous one's 1-sigma ellipsoid.
    const double d2 = ellipsoid_distance2(fit, estimate, previous_estimate_);
    next_ = estimate;
    previous_estimate_ = estimate;
    // Every parameter counts, identified or not: a step along an identified direction moves
    // the parameters it mixes, and a prediction beyond the star is an extrapolation either way.
    step_outside_ = false;
    for (std::size_t j = 0; j < parameters_.size(); ++j)
        step_outside_ = step_outside_ || std::abs(estimate[j] - centre_[j]) > kOutsideStars * h_[j];
    // Converged only where the surface was measured: a far estimate is a step to a new star.
    if (d2 < 1 && !step_outside_) {
        phase_ = Phase::verify;
        return;
    }
    phase_ = Phase::step;
}

}  // namespace repose
