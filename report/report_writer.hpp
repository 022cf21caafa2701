// The report of a figure set: DIR/values.json (every number in the report; what depends on
// the machine's speed or on the cache sits under "cost"), DIR/report.md and DIR/report.html
// (self-contained apart from the figures beside it in DIR/figures/; opens with no server).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "report/report_input.hpp"

namespace repose {

nlohmann::json report_values(const ReportInput& in);
// Writes values.json, report.md and report.html into dir (each atomically).
void write_report(const ReportInput& in, const std::string& dir);

}  // namespace repose
