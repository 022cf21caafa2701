#pragma once
#include <fstream>
#include <sstream>
#include <string>

#include "analysis/curve_fits.hpp"

#ifndef REPOSE_SOURCE_DIR
#define REPOSE_SOURCE_DIR "."
#endif

namespace repose::test {

// One series of a digitized figure (data/paper/*.csv); err = mean of the two bar halves.
inline Series paper_series(const std::string& file, const std::string& series) {
    std::ifstream in(std::string(REPOSE_SOURCE_DIR) + "/data/paper/" + file);
    Series s;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line.rfind("series,", 0) == 0) continue;
        std::stringstream ss(line);
        std::string name, x, y, lo, hi;
        std::getline(ss, name, ',');
        std::getline(ss, x, ',');
        std::getline(ss, y, ',');
        std::getline(ss, lo, ',');
        std::getline(ss, hi, ',');
        if (name != series) continue;
        s.x.push_back(std::stod(x));
        s.y.push_back(std::stod(y));
        if (!lo.empty() && !hi.empty()) s.err.push_back(0.5 * (std::stod(lo) + std::stod(hi)));
    }
    if (s.err.size() != s.x.size()) s.err.clear();
    return s;
}

}  // namespace repose::test
