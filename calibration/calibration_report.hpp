// The outputs of a calibration, in its --out directory: calibration.json (every number),
// calibrated_scene.json (the base scene at the calibrated values; runs as it is),
// calibrated_material.json (the grains and contact values as a material: copy it to
// data/materials/ and a scene can ask for it by name),
// report.md and report.html (one document model) and figures/ (sensitivity, objective
// against evaluation, targets against the model, the confidence region of the most
// correlated pair), each written atomically.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "calibration/calibration_outcome.hpp"
#include "calibration/calibration_spec.hpp"
#include "calibration/response_surface_search.hpp"

namespace repose {

struct CalibrationReportInput {
    const CalibrationSpec* spec = nullptr;
    const ResponseSurfaceSearch* search = nullptr;
    const CalibrationOutcome* outcome = nullptr;
    std::string results_revision, cache_dir;
    double session_wall_s = 0;
    int chart_width_px = 960, chart_height_px = 640;
};

nlohmann::json calibration_values(const CalibrationReportInput& in);
// "" when the verifying run's own chi^2 over n targets is within what n targets with the
// stated errors give (below n + 4 sqrt(2 n), about the 99.9 % point); otherwise why the
// calibration is not to be trusted although the search converged: the response surface (linear
// in each parameter over the star) did not describe the response there, or no parameter
// values fit the targets within their errors. calibration.json carries it as
// "verification_warning".
std::string verification_warning(double chi2_measured, int targets, double chi2_surface, int dof);
// The base scene at the calibrated values (the last fit's where it did not converge).
nlohmann::json calibrated_scene(const CalibrationReportInput& in);
// Writes every output; returns calibration.json's values.
nlohmann::json write_calibration_report(const CalibrationReportInput& in, const std::string& dir);

}  // namespace repose
