// A Theta(z) profile as the angle meter writes it (theta_profile.csv: z_m, theta_deg, err_deg),
// read back for `repose fit`.
#include "profile_csv.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace repose {

std::vector<ProfilePoint> read_profile_csv(const std::string& path, double length_m) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open");
    std::string line;
    std::vector<std::string> header;
    std::vector<ProfilePoint> points;
    int iz = -1, it = -1, ie = -1, line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> cells;
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, ',')) cells.push_back(c);
        if (header.empty()) {
            header = cells;
            for (std::size_t k = 0; k < cells.size(); ++k) {
                if (cells[k] == "z_m") iz = int(k);
                if (cells[k] == "theta_deg") it = int(k);
                if (cells[k] == "err_deg") ie = int(k);
            }
            if (iz < 0 || it < 0 || ie < 0)
                throw std::runtime_error(path + ":" + std::to_string(line_no) +
                                         ": expected a header with columns z_m, theta_deg, err_deg");
            continue;
        }
        auto value = [&](int k, const char* name) -> double {
            if (k >= int(cells.size()) || cells[k].empty()) return NAN;
            try {
                return std::stod(cells[k]);
            } catch (...) {
                throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + name + " = \"" + cells[k] +
                                         "\": expected a number");
            }
        };
        double z = value(iz, "z_m"), t = value(it, "theta_deg"), e = value(ie, "err_deg");
        if (!std::isfinite(z) || !std::isfinite(t)) continue;  // slices without a surface
        if (!(e > 0))
            throw std::runtime_error(path + ":" + std::to_string(line_no) + ": err_deg must be > 0 (got " +
                                     (std::isfinite(e) ? std::to_string(e) : std::string("nothing")) + ")");
        if (z < 0 || z > length_m)
            throw std::runtime_error(path + ":" + std::to_string(line_no) + ": z_m = " + std::to_string(z) +
                                     " lies outside [0, --length-m]");
        points.push_back({z, t, e});
    }
    return points;
}

}  // namespace repose
