// theta_profile.csv read back (the angle meter writes it): the slices with a surface, each
// with its error; slices without one are skipped. Throws std::runtime_error naming the file,
// the line and what was expected (a header with z_m, theta_deg, err_deg; err_deg > 0; z in
// [0, length_m]).
#pragma once
#include <string>
#include <vector>

#include "analysis/profile_fit.hpp"

namespace repose {

std::vector<ProfilePoint> read_profile_csv(const std::string& path, double length_m);

}  // namespace repose
