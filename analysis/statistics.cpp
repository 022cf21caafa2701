#include "statistics.hpp"

#include <algorithm>
#include <cmath>

namespace repose {

BlockAverage block_average(const std::vector<double>& samples) {
    BlockAverage out;
    out.samples = int(samples.size());
    if (samples.empty()) return out;
    double sum = 0;
    for (double s : samples) sum += s;
    out.mean = sum / double(samples.size());
    // Naive standard errors of the block means at each blocking level, with their own
    // uncertainty se / sqrt(2 (n_blocks - 1)).
    std::vector<double> se, se_err;
    std::vector<int> block_len;
    std::vector<double> level = samples;
    int block = 1;
    while (level.size() >= 4) {
        const double n = double(level.size());
        double m = 0, v = 0;
        for (double x : level) m += x;
        m /= n;
        for (double x : level) v += (x - m) * (x - m);
        se.push_back(std::sqrt(v / (n - 1) / n));
        se_err.push_back(se.back() / std::sqrt(2.0 * (n - 1)));
        block_len.push_back(block);
        std::vector<double> next(level.size() / 2);
        for (std::size_t i = 0; i < next.size(); ++i) next[i] = 0.5 * (level[2 * i] + level[2 * i + 1]);
        level.swap(next);
        block *= 2;
    }
    // The plateau: the first level after which the error no longer rises significantly.
    for (std::size_t l = 0; l < se.size(); ++l) {
        out.error = se[l];
        out.block_length = block_len[l];
        if (l + 1 == se.size() || se[l + 1] - se[l] < 2.0 * se_err[l + 1]) break;
    }
    if (samples.size() >= 2 && samples.size() < 4) {
        const double n = double(samples.size());
        double v = 0;
        for (double x : samples) v += (x - out.mean) * (x - out.mean);
        out.error = std::sqrt(v / (n - 1) / n);
    }
    return out;
}

void smooth_neighbours(const std::vector<double>& value, const std::vector<double>& error,
                       std::vector<double>& smoothed, std::vector<double>& smoothed_error) {
    const std::size_t n = value.size();
    smoothed.assign(n, 0.0);
    smoothed_error.assign(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
        double w_sum = 0, v_sum = 0;
        for (std::size_t j = (k > 0 ? k - 1 : 0); j <= std::min(n - 1, k + 1); ++j) {
            if (!std::isfinite(value[j])) continue;
            double w = error[j] > 0 ? 1.0 / (error[j] * error[j]) : 1.0;
            w_sum += w;
            v_sum += w * value[j];
        }
        smoothed[k] = w_sum > 0 ? v_sum / w_sum : value[k];
        smoothed_error[k] = (error[k] > 0 && w_sum > 0) ? 1.0 / std::sqrt(w_sum) : 0.0;
    }
}

namespace {

// The regularized upper incomplete gamma function Q(a, x): its series below a + 1, its
// continued fraction (modified Lentz) above, as Numerical Recipes (2007, section 6.2) gives them.
double gamma_q(double a, double x) {
    if (x <= 0) return 1.0;
    const double log_prefactor = a * std::log(x) - x - std::lgamma(a);
    if (x < a + 1) {
        double term = 1.0 / a, sum = term;
        for (int n = 1; n < 1000 && std::abs(term) > 1e-16 * std::abs(sum); ++n) sum += term *= x / (a + n);
        return 1.0 - sum * std::exp(log_prefactor);
    }
    const double tiny = 1e-300;
    double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
    for (int i = 1; i < 1000; ++i) {
        const double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1 / d;
        const double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1) < 1e-16) break;
    }
    return std::exp(log_prefactor) * h;
}

}  // namespace

double chi2_survival(double chi2, int dof) {
    if (dof < 1 || !std::isfinite(chi2)) return NAN;
    return gamma_q(0.5 * dof, 0.5 * std::max(chi2, 0.0));
}

}  // namespace repose
