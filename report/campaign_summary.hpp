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

struct CampaignCounts {
    std::size_t sets = 0, complete = 0;
};

// Writes the summary into out_dir, of `sets` and, after them, every other set whose report is
// in out_dir (OUT/<dir>/values.json or its so_far/): so that a second `repose figures` call
// on the same OUT, a side process with a few of the sets, sums up the whole campaign, not its
// own sets alone. Returns how many sets it holds and how many have a complete report.
CampaignCounts write_campaign_summary(std::vector<CampaignSet> sets, const std::string& out_dir);

}  // namespace repose
