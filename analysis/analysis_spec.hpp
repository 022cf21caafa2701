// How the angle meter reads a bed (analysis/angle_meter.hpp), as a scene's "analysis"
// section gives it: plain data. Zero widths mean "derive from the mean diameter d", by the
// two functions below, which every reader of a snapshot without a scene uses too.
#pragma once
#include <algorithm>
#include <string>
#include <vector>

namespace repose {

// A window of the measurement measured on its own (analysis.windows), for the study of
// what a shorter averaging window, a longer transient or another slice width would give.
struct AnalysisWindow {
    std::string name;            // its results: DIR/windows/<name>.json
    double skip_rev = 0.0;       // revolutions of the measurement skipped first
    double window_rev = 0.0;     // revolutions it spans; 0: to the end of the measurement
    double slice_width_m = 0.0;  // 0: the scene's slice width
};

struct AnalysisSpec {
    double slice_width_m = 0.0;   // 0: derived, 2 mean diameters
    double column_width_m = 0.0;  // 0: derived, 1 mean diameter
    double chord_fraction = 0.6;  // central part of the surface chord used by the line fit
    double s_shape_threshold_deg = 5.0;
    bool enabled = true;
    // What the scene needs measured; drum.axial_boundary "auto" models only that.
    bool needs_theta_middle = true;
    bool needs_theta_endcap = true;
    bool needs_profile = true;    // Theta(z) and its fit (zeta)
    bool needs_both_caps = true;  // each end cap on its own (else a symmetric profile will do)
    std::vector<AnalysisWindow> windows;
    // The errors an accuracy-driven run (phases.length "accuracy") stops on; 0: none.
    double target_error_deg = 0.0;         // each needed angle's block standard error (degrees)
    double target_error_endcap_deg = 0.0;  // the end caps' own, where it differs (0: target_error_deg)
    double target_error_zeta_rel = 0.0;    // zeta's fit error over zeta
};

// The fewest axial slices that keep the middle apart from the end-cap slices (the angle meter
// never counts a cap's slice in the middle): 3 in a capped drum, 2 in half a drum (one cap),
// 1 in a periodic slab (no caps).
inline int least_slices(bool mirror, bool periodic) { return periodic ? 1 : mirror ? 2 : 3; }

// The defaults of the widths: axial slices 2 d wide (narrower in a drum too short for its
// least slices of 2 d), surface columns 1 d.
inline double default_slice_width_m(double mean_diameter_m, double modelled_length_m, int least) {
    return std::min(2.0 * mean_diameter_m, modelled_length_m / least);
}
inline double default_column_width_m(double mean_diameter_m) { return mean_diameter_m; }

}  // namespace repose
