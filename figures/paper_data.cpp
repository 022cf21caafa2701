#include "paper_data.hpp"

#include <map>
#include <sstream>
#include <stdexcept>

namespace repose {

const std::map<std::string, std::string>& paper_csv_files();  // paper_data_embedded.cpp

namespace {

const std::string& csv_text(const std::string& file) {
    const auto& files = paper_csv_files();
    auto it = files.find(file);
    if (it == files.end()) throw std::runtime_error("no paper data file \"" + file + "\"");
    return it->second;
}

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream in(line);
    std::string cell;
    while (std::getline(in, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
}

double number_or_zero(const std::string& s) { return s.empty() ? 0.0 : std::stod(s); }

}  // namespace

std::vector<PaperSeries> paper_series(const std::string& file) {
    std::stringstream in(csv_text(file));
    std::string line;
    std::vector<PaperSeries> out;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line.rfind("series,", 0) == 0) continue;
        const auto c = split(line);
        if (c.size() < 3) continue;
        if (out.empty() || out.back().name != c[0]) out.push_back({c[0], {}, {}, {}});
        out.back().x.push_back(std::stod(c[1]));
        out.back().y.push_back(std::stod(c[2]));
        const double lo = c.size() > 3 ? number_or_zero(c[3]) : 0.0, hi = c.size() > 4 ? number_or_zero(c[4]) : 0.0;
        out.back().err.push_back(0.5 * (lo + hi));
    }
    return out;
}

std::vector<GravityRow> paper_gravity_table() {
    std::stringstream in(csv_text("table_gravity"));
    std::string line;
    std::vector<GravityRow> rows;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line.rfind("g,", 0) == 0) continue;
        const auto c = split(line);
        if (c.size() >= 3) rows.push_back({std::stod(c[0]), std::stod(c[1]), std::stod(c[2])});
    }
    return rows;
}

std::string paper_provenance(const std::string& file) {
    const std::string& text = csv_text(file);
    const auto end = text.find('\n');
    std::string first = text.substr(0, end);
    return first.rfind("# ", 0) == 0 ? first.substr(2) : first;
}

}  // namespace repose
