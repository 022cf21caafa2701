// The units the code converts between, in one place: SI inside (rad/s, m, s), rpm and degrees
// where a scene or a report speaks them.
#pragma once

namespace repose {

inline constexpr double kPi = 3.14159265358979323846;
// 180 / pi: an angle in radians times this is in degrees.
inline constexpr double kDegreesPerRadian = 180.0 / kPi;

// (rpm x 2) x pi / 60, in that order: every caller's bits are the ones it had when it wrote it out.
inline constexpr double rad_s_from_rpm(double rpm) { return rpm * 2.0 * kPi / 60.0; }
inline constexpr double rpm_from_rad_s(double omega_rad_s) { return omega_rad_s * 60.0 / (2.0 * kPi); }

}  // namespace repose
