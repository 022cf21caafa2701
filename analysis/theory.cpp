#include "theory.hpp"

#include <cmath>

#include "engine/units.hpp"

namespace repose {

namespace {}

double rpm_to_rad_s(double rpm) { return rad_s_from_rpm(rpm); }

double zik_slope(double mu, double k_term) {
    const double m = mu / 3.0;
    const double B = m * (1 + m * m) + 0.5 * k_term;
    const double D = 3 * (m * m + 1.0 / 9) * (m * m + 1.0 / 9) + m * (1 + m * m) * k_term + 0.25 * k_term * k_term;
    const double u = std::cbrt(B + std::sqrt(D));
    return m + u - (1.0 / 3 - m * m) / u;
}

double zik_theta_deg(double omega, double R, double c, double mu) {
    return std::atan(zik_slope(mu, c * omega * R * R)) * 180.0 / kPi;
}

std::vector<std::pair<double, double>> zik_surface(double omega, double R, double c, double mu, int steps) {
    auto slope = [&](double x, double y) { return zik_slope(mu, c * omega * (R * R - x * x - y * y)); };
    std::vector<std::pair<double, double>> left, right;
    for (int dir : {-1, 1}) {
        auto& out = dir < 0 ? left : right;
        double x = 0, y = 0;
        const double h = dir * R / steps;
        out.emplace_back(x, y);
        for (int i = 0; i < 4 * steps && x * x + y * y < R * R; ++i) {
            double k1 = slope(x, y), k2 = slope(x + h / 2, y + h / 2 * k1), k3 = slope(x + h / 2, y + h / 2 * k2),
                   k4 = slope(x + h, y + h * k3);
            x += h;
            y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
            out.emplace_back(x, y);
        }
    }
    std::vector<std::pair<double, double>> all(left.rbegin(), left.rend());
    all.insert(all.end(), right.begin() + 1, right.end());
    return all;
}

double centrifugal_omega_c(double g, double R, double theta0_deg) {
    return std::sqrt(std::sqrt(2.0) * g / (R * std::sin(theta0_deg * kPi / 180.0)));
}

}  // namespace repose
