// The paper's digitized data (data/paper/, built into the program so that a report needs
// no data files at run time): one series per plotted symbol or curve.
#pragma once
#include <string>
#include <vector>

namespace repose {

struct PaperSeries {
    std::string name;               // as in the CSV's series column, e.g. "end_cap"
    std::vector<double> x, y, err;  // err: the mean of the bar's two halves (0: no bar)
};

// file: the CSV's stem, e.g. "fig_fit". Throws std::runtime_error for an unknown file.
std::vector<PaperSeries> paper_series(const std::string& file);
// table_gravity.csv as columns: g, Theta, zeta_over_R.
struct GravityRow {
    double g_m_s2, theta_deg, zeta_over_r;
};
std::vector<GravityRow> paper_gravity_table();
// The one comment line of a file (what it is, its axes, its units).
std::string paper_provenance(const std::string& file);

}  // namespace repose
