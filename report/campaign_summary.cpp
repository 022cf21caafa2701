#include "campaign_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"
#include "report/report_document.hpp"
#include "scene/json_reader.hpp"

namespace repose {

namespace {

double num(const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; }

// A key of a set's values.json, or null where it is missing: const operator[] on a missing key
// is undefined behaviour in nlohmann::json, and a report of another build may lack one.
const nlohmann::json& field(const nlohmann::json& j, const char* key) {
    static const nlohmann::json null_value;
    if (!j.is_object()) return null_value;
    const auto it = j.find(key);
    return it == j.end() ? null_value : *it;
}

std::string fmt(double v, const char* f = "%.3g") { return number_text(v, f); }

std::string pm(double v, double e) { return measured_text(v, e); }

struct SetState {
    std::string name, source;  // source: "complete", "so far", "not drawn yet"
    nlohmann::json values;     // null when not drawn yet
    std::size_t points = 0, finished = 0, pending = 0, failed = 0;
    double core_s = 0;
};

SetState read_set(const CampaignSet& s) {
    SetState st;
    st.name = s.name;
    st.source = "not drawn yet";
    for (const auto& [file, source] : {std::pair<std::string, std::string>{s.report_dir + "/values.json", "complete"},
                                       {s.report_dir + "/so_far/values.json", "so far"}}) {
        // report.html is written last: a values.json without it is a report cut short.
        const std::string html = std::filesystem::path(file).parent_path().string() + "/report.html";
        if (!std::filesystem::exists(file) || !std::filesystem::exists(html)) continue;
        try {
            st.values = read_json_file(file);
        } catch (const std::exception&) {
            continue;
        }
        st.source = source;
        break;
    }
    if (st.values.is_null()) return st;
    for (const auto& p : field(st.values, "points")) {
        ++st.points;
        if (p.value("ok", false))
            ++st.finished;
        else if (p.contains("pending"))
            ++st.pending;
        else
            ++st.failed;
    }
    for (const auto& c : field(field(st.values, "cost"), "points"))
        if (field(c, "core_seconds").is_number()) st.core_s += field(c, "core_seconds").get<double>();
    return st;
}

}  // namespace

namespace {

// The sets named, then the other sets reported in out_dir, by their directory's name.
std::vector<CampaignSet> with_other_sets(std::vector<CampaignSet> sets, const std::string& out_dir) {
    // The other sets reported in out_dir, by their directory's name.
    std::vector<CampaignSet> others;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(out_dir, ec)) {
        if (!entry.is_directory(ec)) continue;
        const std::string dir = entry.path().string(), name = entry.path().filename().string();
        bool listed = false;
        for (const auto& s : sets)
            listed = listed || std::filesystem::equivalent(s.report_dir, dir, ec) || s.name == name;
        const bool reported =
            (std::filesystem::exists(dir + "/values.json") && std::filesystem::exists(dir + "/report.html")) ||
            (std::filesystem::exists(dir + "/so_far/values.json") &&
             std::filesystem::exists(dir + "/so_far/report.html"));
        if (!listed && reported) others.push_back({name, dir});
    }
    std::sort(others.begin(), others.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    sets.insert(sets.end(), others.begin(), others.end());
    return sets;
}

// A set's section: its comparisons with the paper, its fits against the paper's, its
// shortcuts and its repeats, as tables, and the same in campaign.json's entry `js`.
void set_section(const SetState& st, DocSection& s, nlohmann::json& js) {
    DocTable cmp{{"figure", "repose", "against the paper's", "points", "chi^2 / n", "largest |sigma|"}, {}};
    DocTable fits{{"figure", "fit", "parameter", "repose", "paper (refit)", "paper (text)", "sigma"}, {}};
    for (const auto& f : field(st.values, "figures")) {
        for (const auto& c : f.value("comparisons", nlohmann::json::array())) {
            double worst = 0;
            for (const auto& row : field(c, "rows"))
                if (field(row, "sigma").is_number())
                    worst = std::max(worst, std::abs(field(row, "sigma").get<double>()));
            const double n = num(field(c, "n")), chi2 = num(field(c, "chi2"));
            cmp.rows.push_back({f.value("id", ""), c.value("series", ""), c.value("paper", ""), fmt(n, "%.0f"),
                                fmt(n > 0 ? chi2 / n : NAN, "%.3g"), fmt(n > 0 ? worst : NAN, "%.2g")});
            js["comparisons"].push_back({{"figure", f.value("id", "")},
                                         {"series", field(c, "series")},
                                         {"paper", field(c, "paper")},
                                         {"n", field(c, "n")},
                                         {"chi2", field(c, "chi2")},
                                         {"largest_abs_sigma", n > 0 ? nlohmann::json(worst) : nlohmann::json()}});
        }
        for (const auto& c : f.value("fit_comparisons", nlohmann::json::array())) {
            js["fit_comparisons"].push_back(c);
            if (field(c, "params").empty())
                fits.rows.push_back({f.value("id", ""), c.value("fit", ""), "-", c.value("note", ""), "", "", ""});
            for (const auto& p : field(c, "params"))
                fits.rows.push_back({f.value("id", ""), c.value("fit", ""), p.value("name", ""),
                                     pm(num(field(p, "repose")), num(field(p, "repose_err"))),
                                     pm(num(field(p, "paper")), num(field(p, "paper_err"))),
                                     fmt(num(field(p, "paper_text"))),
                                     fmt(num(field(p, "sigma")), "%+.2g") +
                                         (field(p, "sigma_scaled").is_number()
                                              ? " (" + fmt(num(field(p, "sigma_scaled")), "%+.2g") + " scaled)"
                                              : "")});
        }
    }
    DocTable shortcuts{{"shortcut", "quantity", "bias", "sigma"}, {}};
    for (const auto& b : st.values.value("shortcuts", nlohmann::json::array())) {
        js["shortcuts"].push_back(b);
        const bool measured = b.value("state", "") == "measured";
        std::string quantity = b.value("quantity", "");
        if (b.contains("pairs"))
            quantity += " (mean of " + std::to_string(b.value("pairs_measured", 0)) + " of " +
                        std::to_string(field(b, "pairs").size()) + " pairs" +
                        (std::isfinite(num(b.value("chi2_per_pair", nlohmann::json())))
                             ? "; chi^2 / (n - 1) " + fmt(num(b.value("chi2_per_pair", nlohmann::json())), "%.2g")
                             : std::string()) +
                        ")";
        const std::string caution = b.value("caution", "");
        shortcuts.rows.push_back({b.value("name", ""), quantity,
                                  measured
                                      ? measured_text(num(field(b, "bias")), num(field(b, "bias_err")), true) + " " +
                                            b.value("unit", "") + (caution.empty() ? "" : " (" + caution + ")")
                                      : b.value("state", ""),
                                  fmt(num(field(b, "sigma")), "%+.2g")});
    }
    DocTable repeats{{"repeat", "quantity", "runs", "weighted mean", "seeds' sd / error bar", "chi^2 / (n - 1)"}, {}};
    for (const auto& r : st.values.value("repeats", nlohmann::json::array())) {
        js["repeats"].push_back(r);
        const bool measured = r.value("state", "") == "measured";
        const double n = num(field(r, "measured"));
        repeats.rows.push_back({r.value("name", ""), r.value("quantity", ""),
                                fmt(n, "%.0f") + " of " + std::to_string(field(r, "runs").size()),
                                measured
                                    ? measured_text(num(field(r, "weighted_mean")), num(field(r, "weighted_err"))) +
                                          " " + r.value("unit", "")
                                    : r.value("state", ""),
                                measured ? fmt(num(field(r, "sample_sd")) / num(field(r, "rms_err"))) : "",
                                measured ? fmt(num(field(r, "chi2_per_dof"))) : ""});
    }
    if (cmp.rows.empty() && fits.rows.empty() && shortcuts.rows.empty() && repeats.rows.empty())
        s.paragraph("Nothing to compare with the paper yet.");
    if (!cmp.rows.empty()) s.paragraph("Point by point against the paper:").table(std::move(cmp));
    if (!fits.rows.empty()) s.paragraph("Fits against the paper's, parameter by parameter:").table(std::move(fits));
    if (!shortcuts.rows.empty()) s.paragraph("Shortcuts, their measured bias:").table(std::move(shortcuts));
    if (!repeats.rows.empty())
        s.paragraph("Repeats, one scene under several seeds, against the runs' own error bars:")
            .table(std::move(repeats));
}

}  // namespace

CampaignCounts write_campaign_summary(std::vector<CampaignSet> sets, const std::string& out_dir) {
    sets = with_other_sets(std::move(sets), out_dir);
    std::vector<SetState> states;
    for (const auto& s : sets) states.push_back(read_set(s));
    std::size_t complete = 0;
    std::map<std::string, double> core_by_key;  // each run once, however many sets share it
    for (const auto& st : states) {
        complete += st.source == "complete";
        if (!st.values.is_null())
            for (const auto& c : field(field(st.values, "cost"), "points"))
                if (field(c, "core_seconds").is_number())
                    core_by_key[c.value("key", "")] = field(c, "core_seconds").get<double>();
    }
    double core_total_s = 0;
    for (const auto& [key, s] : core_by_key) core_total_s += s;

    ReportDocument doc;
    doc.title =
        "repose campaign: " + std::to_string(sets.size()) + " figure sets (" + std::to_string(complete) + " complete)";
    doc.provenance = "drawn from each set's values.json, " + utc_now();
    DocSection& top = doc.section("");
    top.paragraph(
        "Each number here is one of a set's reports (its complete report, else its report of the runs finished so "
        "far, --so-far); a set not drawn yet shows nothing. Core-hours are the finished points' own cost records "
        "(CPU time where they have it); the total counts a point shared by several sets once, and leaves out the "
        "settled beds (`repose figures ... --dry-run` adds them).");
    DocTable overview{{"set", "report", "points finished", "not finished", "failed", "core-hours (its points)"}, {}};
    for (const auto& st : states)
        overview.rows.push_back({st.name, st.source, std::to_string(st.finished) + " of " + std::to_string(st.points),
                                 std::to_string(st.pending), std::to_string(st.failed), fmt(st.core_s / 3600)});
    overview.rows.push_back({"all, each point once", "", "", "", "", fmt(core_total_s / 3600)});
    top.table(std::move(overview));

    nlohmann::json summary = {{"format", "repose campaign summary"},
                              {"sets", nlohmann::json::array()},
                              {"core_seconds_points_once", core_total_s}};
    for (const auto& st : states) {
        nlohmann::json js = {{"name", st.name},
                             {"report", st.source},
                             {"points", st.points},
                             {"finished", st.finished},
                             {"pending", st.pending},
                             {"failed", st.failed},
                             {"core_seconds", st.core_s},
                             {"comparisons", nlohmann::json::array()},
                             {"fit_comparisons", nlohmann::json::array()},
                             {"shortcuts", nlohmann::json::array()},
                             {"repeats", nlohmann::json::array()}};
        if (st.values.is_null()) {
            summary["sets"].push_back(js);
            continue;
        }
        set_section(st, doc.section(st.name + " (" + st.source + ")"), js);
        summary["sets"].push_back(js);
    }
    std::filesystem::create_directories(out_dir);
    write_file_atomic(out_dir + "/campaign.json", summary.dump(2) + "\n");
    write_file_atomic(out_dir + "/campaign.md", to_markdown(doc));
    write_file_atomic(out_dir + "/campaign.html", to_html(doc));
    return {states.size(), complete};
}

}  // namespace repose
