// A campaign's summary, when several figure sets run in one call: OUT/campaign.md,
// OUT/campaign.html and OUT/campaign.json, drawn from each set's values.json (its complete
// report, else its report --so-far, else nothing yet): how far each set is, the core-hours its
// finished runs took by their own records, every comparison with the paper (chi^2 over its
// points, the largest |sigma|), each fit against the paper's parameter by parameter, and each
// shortcut's measured bias. It holds no number of its own: each is a set report's.
#pragma once
#include <string>
#include <vector>

namespace repose {

struct CampaignSet {
    std::string name;        // the set's name (its file's stem)
    std::string report_dir;  // OUT/<name>
};

// Writes the summary into out_dir; returns how many of the sets have a complete report.
std::size_t write_campaign_summary(const std::vector<CampaignSet>& sets, const std::string& out_dir);

}  // namespace repose
