// Time averages with honest errors, and the paper's neighbour smoothing.
#pragma once
#include <vector>

namespace repose {

struct BlockAverage {
    double mean = 0;
    double error = 0;      // standard error of the mean; 0 with fewer than 2 samples
    int block_length = 1;  // samples per block at the chosen blocking level
    int samples = 0;
};

// Flyvbjerg-Petersen blocking: the series is halved repeatedly (pairs of samples
// averaged) while at least 4 blocks remain; at each level the naive standard error of the
// block means is computed. Correlated samples make it grow with the block length until
// the blocks are independent; the error reported is the first level after which it no
// longer rises by more than twice its own uncertainty (the plateau), and block_length says
// which level that was. With 2 or 3 samples it is the naive error.
BlockAverage block_average(const std::vector<double>& samples);

// The paper's "weighted average over the nearest neighbours": point k averaged with k-1
// and k+1, weights 1/err^2. Errors follow, ignoring the overlap of neighbouring windows.
void smooth_neighbours(const std::vector<double>& value, const std::vector<double>& error,
                       std::vector<double>& smoothed, std::vector<double>& smoothed_error);

// P(X >= chi2) for X chi-square distributed with `dof` degrees of freedom: the chance that a
// model that describes the points gives a chi-square this large. NaN for dof < 1.
double chi2_survival(double chi2, int dof);

}  // namespace repose
