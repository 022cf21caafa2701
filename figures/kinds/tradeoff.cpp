// The speed-accuracy figure: each point's error in one quantity against one accurate
// reference run, of the same set or kept in the repository (reference_result), plotted
// against its cost, with the Pareto front (the points that no other point beats on both).
// With average_each_sweep, each sweep (its runs differing only in the seed) is one entry,
// compared with the reference sweep's mean. Entries measured outside the set (kept_results:
// windows of a kept run's snapshots) join as single points. Cost is in particle-steps
// (grains x steps of the rotating phases), which the machine does not change; wall seconds
// are in the report's cost table.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "scene/json_reader.hpp"
#include "scene/scene_json.hpp"
#include "figures/figure_data.hpp"
#include "results/json_numbers.hpp"
#include "results/run_result.hpp"
#include "figures/figure_plan.hpp"

namespace repose {

namespace {

struct Measured {
    double value = NAN, err = NAN;
};

// A run's result.json or a window's angles.json (the same keys, through read_run_result).
Measured quantity_of(const RunResult& r, const std::string& q) {
    const ResultEstimate e = r.quantity(q);
    return {e.value, e.err};
}

const char* quantity_title(const std::string& q) {
    if (q == "theta_middle") return "|Theta_middle - reference| (deg)";
    if (q == "theta_endcap") return "|Theta_endcap - reference| (deg)";
    if (q == "delta_theta") return "|dTheta - reference| (deg)";
    return "|zeta - reference| (cm)";
}

// The particle-steps a run cost: its grains times the steps it took (a shared settled bed's
// steps are the bed's, not the point's).
double cost_of(const RunResult& r) { return r.particles_number() * r.steps_number(); }

constexpr std::array<double, 3> kColours[] = {{0.12, 0.35, 0.75}, {0.80, 0.20, 0.12}, {0.15, 0.60, 0.25},
                                              {0.55, 0.25, 0.65}, {0.90, 0.55, 0.05}, {0.30, 0.30, 0.30},
                                              {0.10, 0.60, 0.65}, {0.65, 0.45, 0.20}};
// One entry of the figure: a point, or (average_each_sweep) the points of one sweep, which
// differ only in their seed. Its value is the runs' mean weighted by 1/err^2, and its error
// 1/sqrt(sum 1/err^2) scaled up by sqrt(chi2 / (n - 1)) when the runs scatter more than their
// errors say (the Birge ratio): three seeds that happen to agree do not claim more than their
// blocks allow, and one run whose profile fit hardly held a number (dTheta +- 29 deg when zeta
// ran away) counts for as little as it knows instead of swamping the other two. Runs without
// an error make it the plain mean and the larger of the scatter's standard error and the
// combined errors.
struct Group {
    std::string name;  // sweep name (averaged) or point label
    std::string knob;  // the series it is drawn in
    std::vector<std::size_t> points;
    nlohmann::json kept;    // an entry measured outside the set (kept_results); null otherwise
    RunResult kept_result;  // the same, read
    std::string kept_path;
    Measured value;
    double cost = NAN;
    std::size_t measured = 0;
};

Measured combine_runs(const std::vector<Measured>& runs) {
    const std::size_t n = runs.size();
    if (n == 0) return {};
    if (n == 1) return runs[0];
    bool weighted = true;
    for (const Measured& m : runs) weighted = weighted && std::isfinite(m.err) && m.err > 0;
    double sum_w = 0, sum_wv = 0, err_sq = 0;
    std::size_t with_err = 0;
    for (const Measured& m : runs) {
        const double w = weighted ? 1 / (m.err * m.err) : 1;
        sum_w += w;
        sum_wv += w * m.value;
        if (std::isfinite(m.err)) {
            err_sq += m.err * m.err;
            ++with_err;
        }
    }
    const double mean = sum_wv / sum_w;
    double chi2 = 0;  // weighted scatter about the mean; with unit weights, (n - 1) sd^2
    for (const Measured& m : runs) {
        const double w = weighted ? 1 / (m.err * m.err) : 1;
        chi2 += w * (m.value - mean) * (m.value - mean);
    }
    if (weighted) return {mean, std::sqrt(1 / sum_w) * std::max(1.0, std::sqrt(chi2 / double(n - 1)))};
    const double scatter = std::sqrt(chi2 / double(n - 1) / double(n));
    return {mean, with_err ? std::max(std::sqrt(err_sq) / double(with_err), scatter) : scatter};
}

void summarise(Group& g, const std::string& quantity, const std::vector<const RunResult*>& results) {
    double cost = 0;
    std::vector<Measured> runs;
    for (const RunResult* result : results) {
        cost += cost_of(*result);
        const Measured m = quantity_of(*result, quantity);
        if (std::isfinite(m.value)) runs.push_back(m);
    }
    g.cost = cost / double(results.size());
    g.measured = runs.size();
    if (!runs.empty()) g.value = combine_runs(runs);
}

void summarise(Group& g, const std::string& quantity, const std::vector<PointOutcome>& outcomes) {
    std::vector<const RunResult*> results;
    for (std::size_t i : g.points) results.push_back(&outcomes[i].result);
    summarise(g, quantity, results);
}

// A kept reference run's result.json; null, with why, when it is not there or not a result.
nlohmann::json load_reference(const std::string& path, std::string& why, bool need_scene = true) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        why = "not there yet";
        return nullptr;
    }
    nlohmann::json r;
    try {
        r = read_json_file(path);
    } catch (const ConfigError& e) {
        why = e.what();
        return nullptr;
    }
    why = kept_result_problem(r, need_scene);
    if (!why.empty()) return nullptr;
    return r;
}

// A kept entry's label: the window of snapshots it averaged (repose measure), else its file.
std::string kept_label(const nlohmann::json& document, const std::string& path) {
    const RunResult::Window w = read_run_result(document).window;
    if (!w.present) return path;
    char buf[160];
    if (std::isfinite(w.length_rev))
        std::snprintf(buf, sizeof buf, "%g rev averaged after %g more of transient", w.length_rev, w.skip_rev);
    else
        std::snprintf(buf, sizeof buf, "to the end after %g more rev of transient", w.skip_rev);
    std::string label = buf;
    if (std::isfinite(w.slice_width_m)) {
        std::snprintf(buf, sizeof buf, ", slices %g mm", 1000 * w.slice_width_m);
        label += buf;
    }
    return label;
}

}  // namespace

namespace {

std::vector<std::string> check_reference_result(const FigureSpec& f, const Plan& plan, const std::string& where,
                                                std::set<std::string>& missing) {
    std::vector<std::string> warnings;
    for (const auto& [knob, files] : f.kept_results)
        for (const auto& path : files) {
            std::string why;
            if (!load_reference(path, why, false).is_null()) continue;
            const std::string key = where + ".kept_results." + knob + ": \"" + path + "\"";
            if (why != "not there yet") throw ConfigError(key + ": " + why);
            if (missing.insert(path).second)
                warnings.push_back(key + ": not there yet: not drawn until it is measured");
        }
    if (f.reference_result.empty()) return warnings;
    const std::string key = where + ".reference_result = \"" + f.reference_result + "\"";
    std::string why;
    const nlohmann::json r = load_reference(f.reference_result, why);
    if (r.is_null()) {
        if (why != "not there yet") throw ConfigError(key + ": " + why);
        if (missing.insert(f.reference_result).second)
            warnings.push_back(
                key +
                ": not there yet: the figure shows no errors until the reference run has finished and its "
                "result.json is there");
        return warnings;
    }
    const nlohmann::json scene = read_run_result(r).scene;
    const nlohmann::json* enabled = find_path(scene, "analysis.enabled");
    if (enabled && enabled->is_boolean() && !enabled->get<bool>())
        throw ConfigError(key + ": its run did not run the angle meter (analysis.enabled = false)");
    const nlohmann::json* boundary = find_path(scene, "drum.axial_boundary");
    if (f.quantity != "theta_middle" && boundary && *boundary == "periodic")
        throw ConfigError(where + ".quantity = \"" + f.quantity +
                          "\": the reference run has a periodic axis, which has no end caps to measure it");
    // Warn for physics no point of the figure shares with the reference.
    const auto points = figure_points(f, plan);
    for (const char* path : kPhysicsKeys) {
        const nlohmann::json* mine = find_path(scene, path);
        if (!mine) continue;
        bool shared = false;
        for (std::size_t i : points) {
            const nlohmann::json* theirs = find_path(plan.points[i].resolved, path);
            if (theirs && json_values_match(*mine, *theirs)) shared = true;
        }
        if (shared || points.empty()) continue;
        const nlohmann::json* first = find_path(plan.points[points.front()].resolved, path);
        warnings.push_back(key + ": its " + std::string(path) + " = " + mine->dump() +
                           " is not that of any of the figure's points (" + (first ? first->dump() : "unset") +
                           " in the first): its errors compare different physics");
    }
    return warnings;
}

// An entry of the figure: its cost, its error against the reference, and its row in d.table.
struct Pt {
    double cost, error;
    std::size_t index;
};

// The figure's entries: its points by the first of its sweeps they belong to (one series per
// knob; one entry per sweep when averaging over seeds), then the entries kept outside the set.
std::vector<Group> entries(const FigureSpec& f, const Plan& plan, const std::vector<PointOutcome>& outcomes,
                           const Group& ref, FigureData& d) {
    std::vector<Group> groups;
    std::map<std::string, std::size_t> group_of_sweep;
    for (std::size_t i : figure_points(f, plan)) {
        if (std::find(ref.points.begin(), ref.points.end(), i) != ref.points.end()) continue;
        const PlannedPoint& p = plan.points[i];
        std::string knob = p.sweeps.front();
        for (const auto& s : f.sweeps)
            if (std::find(p.sweeps.begin(), p.sweeps.end(), s) != p.sweeps.end()) {
                knob = s;
                break;
            }
        if (outcomes[i].pending) {
            d.notes.push_back("not finished yet, not drawn: " + p.label + " (" + outcomes[i].message + ")");
            ++d.points_pending;
            continue;
        }
        if (!outcomes[i].ok) {
            d.notes.push_back("point failed, not drawn: " + p.label + ": " + outcomes[i].message);
            ++d.points_failed;
            continue;
        }
        ++d.points;
        if (f.average_each_sweep) {
            auto [it, fresh] = group_of_sweep.emplace(knob, groups.size());
            if (fresh) groups.push_back({knob, knob, {}});
            groups[it->second].points.push_back(i);
        } else {
            groups.push_back({p.label, knob, {i}});
        }
    }
    // Entries measured outside the set: windows of a kept run's snapshots, one each.
    for (const auto& [knob, files] : f.kept_results)
        for (const auto& path : files) {
            std::string why;
            nlohmann::json r = load_reference(path, why, false);
            if (r.is_null()) {
                d.notes.push_back("kept result " + path + " is " + why + ": not drawn");
                continue;
            }
            Group g{knob + ": " + kept_label(r, path), knob, {}};
            g.kept_result = read_run_result(r);
            g.kept = std::move(r);
            g.kept_path = path;
            groups.push_back(std::move(g));
            ++d.points;
        }

    return groups;
}

// The Pareto front: by cost, each entry that is more accurate than every cheaper one (marked
// in d.table, drawn when it has two entries).
void pareto_front(std::vector<Pt>& all, FigureData& d) {
    std::sort(all.begin(), all.end(),
              [](const Pt& a, const Pt& b) { return a.cost < b.cost || (a.cost == b.cost && a.error < b.error); });
    FigureSeries front{"Pareto front", "fit", {}, {}, {}, true, {0.2, 0.2, 0.2}};
    double best = INFINITY;
    for (const Pt& p : all) {
        const bool on = p.error < best;
        d.table[p.index]["pareto"] = on;
        if (!on) continue;
        best = p.error;
        front.x.push_back(p.cost / 1e9);
        front.y.push_back(p.error);
    }
    if (front.x.size() >= 2) d.series.push_back(front);
}

// The reference entry: the kept run's (reference_result) or the reference sweep's, its
// value summarised; false, with the note that says why, when there is none to compare with.
bool reference_entry(const FigureSpec& f, const Plan& plan, const std::vector<PointOutcome>& outcomes, Group& ref,
                     nlohmann::json& kept, FigureData& d) {
    if (!f.reference_result.empty()) {
        std::string why;
        kept = load_reference(f.reference_result, why);
        if (kept.is_null()) {
            d.notes.push_back("the reference result " + f.reference_result + " is " + why + ": no errors to show");
            return false;
        }
        ref.name = f.reference_result;
        ref.kept_result = read_run_result(kept);
        summarise(ref, f.quantity, std::vector<const RunResult*>{&ref.kept_result});
        d.notes.push_back("reference: the kept run " + f.reference_result + " (revision " +
                          kept.value("git_revision", "?") + ", scene hash " + kept.value("scene_hash", "?") + ")");
    } else {
        FigureSpec ref_spec = f;
        ref_spec.sweeps = {f.reference};
        ref.points = figure_points(ref_spec, plan);
        for (std::size_t i : ref.points)
            if (!outcomes[i].ok) {
                d.notes.push_back(std::string(outcomes[i].pending ? "a reference run has not finished yet"
                                                                  : "a reference run failed") +
                                  ": no errors to show: " + outcomes[i].message);
                return false;
            }
        if (ref.points.empty()) {
            d.notes.push_back("the reference run is missing: no errors to show");
            return false;
        }
        summarise(ref, f.quantity, outcomes);
    }
    return true;
}

// A row's settings: its cost, and (averaged over seeds) its sweep, runs, preset and model.
void describe(const FigureSpec& f, const Plan& plan, const Group& g, nlohmann::json& row) {
    row["particle_steps"] = g.cost;
    if (!g.kept.is_null()) {
        row["kept_result"] = g.kept_path;
        if (f.average_each_sweep) row["runs"] = 1;
        return;
    }
    const Scene& s = plan.points[g.points.front()].scene;
    if (f.average_each_sweep) {
        row["sweep"] = g.name;
        row["runs"] = g.points.size();
        row["preset"] = s.preset;
        row["axial_boundary"] = axial_boundary_name(s.drum);
    }
}

// The reference's own row in the table.
void reference_row(const FigureSpec& f, const Plan& plan, const Group& ref, const nlohmann::json& kept,
                   const Measured& r, double ref_err, FigureData& d) {
    const std::string ref_label = !kept.is_null() ? ref.name
                                  : f.average_each_sweep
                                      ? ref.name + " (mean of " + std::to_string(ref.points.size()) + ")"
                                      : plan.points[ref.points.front()].label;
    nlohmann::json ref_row = {{"point", ref_label},        {"value", r.value},     {"err", ref_err},
                              {"error_vs_reference", 0.0}, {"relative_cost", 1.0}, {"pareto", nullptr}};
    if (kept.is_null()) {
        describe(f, plan, ref, ref_row);
        if (f.average_each_sweep) ref_row["measured_runs"] = ref.measured;
    } else {
        ref_row["particle_steps"] = ref.cost;
        ref_row["reference_result"] = f.reference_result;
        ref_row["runs"] = 1;
        const nlohmann::json& kept_scene = ref.kept_result.scene;
        const nlohmann::json* preset = find_path(kept_scene, "preset");
        const nlohmann::json* boundary = find_path(kept_scene, "drum.axial_boundary");
        ref_row["preset"] = preset ? *preset : nlohmann::json(nullptr);
        ref_row["axial_boundary"] = boundary ? *boundary : nlohmann::json(nullptr);
    }
    ref_row["reference"] = true;
    d.table.push_back(ref_row);
}

FigureData tradeoff_figure(const FigureSpec& f, const Plan& plan, const std::vector<PointOutcome>& outcomes) {
    FigureData d;
    d.id = f.id;
    d.kind = f.kind->name;
    d.title = f.title.empty() ? "Speed against accuracy: " + f.quantity + " against the reference" : f.title;
    d.x_title = "cost (10^9 particle-steps)";
    d.y_title = quantity_title(f.quantity);
    Group ref{f.reference, "reference", {}};
    nlohmann::json kept;  // the kept reference's result.json (reference_result)
    if (!reference_entry(f, plan, outcomes, ref, kept, d)) return d;
    const Measured r = ref.value;
    if (!std::isfinite(r.value)) {
        d.notes.push_back("the reference run did not measure " + f.quantity + ": no errors to show");
        return d;
    }
    const double ref_err = std::isfinite(r.err) ? r.err : 0.0;

    std::vector<Group> groups = entries(f, plan, outcomes, ref, d);
    std::map<std::string, FigureSeries> by_knob;
    std::vector<std::string> knob_order;
    std::vector<Pt> all;
    for (Group& g : groups) {
        if (!g.kept.is_null())
            summarise(g, f.quantity, std::vector<const RunResult*>{&g.kept_result});
        else
            summarise(g, f.quantity, outcomes);
        nlohmann::json row = {{"point", f.average_each_sweep && g.kept.is_null()
                                            ? g.name + " (mean of " + std::to_string(g.points.size()) + ")"
                                            : g.name}};
        describe(f, plan, g, row);
        // Runs whose fit left this quantity out (zeta unconstrained) do not count: a mean of
        // 1 of 3 seeds says so.
        if (f.average_each_sweep) row["measured_runs"] = g.measured;
        if (g.measured == 0 || !std::isfinite(g.cost)) {
            row["note"] = f.quantity + " not measured";
            d.table.push_back(row);
            d.notes.push_back(g.name + ": " + f.quantity + " not measured, not drawn");
            continue;
        }
        const Measured& m = g.value;
        const double bias = m.value - r.value;
        const double err = std::sqrt((std::isfinite(m.err) ? m.err * m.err : 0.0) + ref_err * ref_err);
        if (!by_knob.count(g.knob)) {
            knob_order.push_back(g.knob);
            by_knob[g.knob] =
                FigureSeries{"knob: " + g.knob, "simulation", {}, {}, {}, false, kColours[(knob_order.size() - 1) % 8]};
        }
        FigureSeries& s = by_knob[g.knob];
        s.x.push_back(g.cost / 1e9);
        s.y.push_back(std::abs(bias));
        s.err.push_back(err);
        row["value"] = m.value;
        row["err"] = json_number(m.err);
        row["bias"] = bias;
        row["error_vs_reference"] = std::abs(bias);
        row["error_err"] = err;
        row["relative_cost"] = g.cost / ref.cost;
        d.table.push_back(row);
        all.push_back({g.cost, std::abs(bias), d.table.size() - 1});
    }
    for (const auto& k : knob_order) d.series.push_back(by_knob[k]);
    d.series.push_back(
        {"reference (its own error bar)", "simulation", {ref.cost / 1e9}, {0.0}, {ref_err}, false, {0, 0, 0}});
    reference_row(f, plan, ref, kept, r, ref_err, d);
    pareto_front(all, d);
    d.empty = all.empty();
    if (d.empty)
        d.notes.insert(d.notes.begin(), "no point measured " + f.quantity + ": nothing to compare with the reference");
    d.notes.push_back(
        "errors are |value - reference|; their bars combine the point's and the reference's block errors, so an "
        "error inside its bar is not distinguishable from zero");
    if (f.average_each_sweep)
        d.notes.push_back(
            "each entry is the mean over its sweep's runs (seeds), weighted by 1/err^2; its error is "
            "1/sqrt(sum 1/err^2), scaled up by sqrt(chi2/(n-1)) where the seeds scatter more than that");
    return d;
}

std::vector<std::string> check(const FigureSpec& f, const Plan& plan, const std::string& where,
                               std::set<std::string>& missing_files) {
    std::vector<std::string> warnings = check_reference_result(f, plan, where, missing_files);
    if (!f.reference_result.empty()) return warnings;
    const auto refs = select_points({f.reference}, nlohmann::json::object(), plan);
    if (refs.size() != 1 && !(f.average_each_sweep && !refs.empty()))
        throw ConfigError(where + ".reference = \"" + f.reference +
                          "\": expected a sweep of exactly one point (the reference run; several seeds need "
                          "\"average_each_sweep\": true), it has " +
                          std::to_string(refs.size()));
    const Scene& s = plan.points[refs[0]].scene;
    if (!s.analysis.enabled)
        throw ConfigError(where + ": its reference point does not run the angle meter (analysis.enabled = false)");
    if ((f.quantity != "theta_middle") && s.drum.periodic_axis)
        throw ConfigError(where + ".quantity = \"" + f.quantity +
                          "\": the reference point has a periodic axis, which has no end caps to measure it");
    return warnings;
}

void parse(const JsonReader& r, const std::string& base_dir, FigureSpec& f) {
    if (r.has("reference") == r.has("reference_result"))
        r.fail(r.has("reference") ? "reference" : "reference_result",
               "exactly one of \"reference\" (the name of the sweep whose point is the accurate reference run) and "
               "\"reference_result\" (the result.json of a reference run kept in the repository, relative to the "
               "figure set)");
    f.reference = r.string("reference", "");
    if (r.has("reference_result")) {
        const std::string written = r.string("reference_result", "");
        if (written.empty()) r.fail("reference_result", "a result.json path");
        f.reference_result = relative_to(base_dir, written);
    }
    if (r.has("kept_results")) {
        const nlohmann::json& kept = r.raw("kept_results");
        const char* expected =
            "an object of knob names and lists of result files, e.g. {\"measure_rev\": [\"windows/1rev.json\"]}";
        if (!kept.is_object() || kept.empty()) r.fail("kept_results", expected);
        for (auto it = kept.begin(); it != kept.end(); ++it) {
            if (!it.value().is_array() || it.value().empty()) r.fail("kept_results", expected);
            std::vector<std::string> files;
            for (const auto& v : it.value()) {
                if (!v.is_string() || v.get<std::string>().empty()) r.fail("kept_results", expected);
                files.push_back(relative_to(base_dir, v.get<std::string>()));
            }
            f.kept_results.emplace_back(it.key(), files);
        }
    }
    f.quantity = r.choice("quantity", "theta_middle", {"theta_middle", "theta_endcap", "delta_theta", "zeta"});
    f.average_each_sweep = r.boolean("average_each_sweep", false);
}

void draw(const FigureInput& in, FigureData& d) { d = tradeoff_figure(in.figure, in.plan, in.outcomes); }

}  // namespace

const FigureKind& tradeoff_kind() {
    static const FigureKind kind = [] {
        FigureKind k;
        k.name = "tradeoff";
        k.title = "Speed against accuracy";
        k.tabulates = true;
        k.keys = {"reference", "reference_result", "kept_results", "quantity", "average_each_sweep"};
        k.parse = parse;
        k.check = check;
        k.draw = draw;
        return k;
    }();
    return kind;
}

}  // namespace repose
