#include "point_plan.hpp"

#include "engine/units.hpp"
#include "scene/run_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "engine/contact_constants.hpp"
#include "engine/fill.hpp"
#include "scene/json_reader.hpp"
#include "engine/run_phases.hpp"
#include "scene/scene_json.hpp"

namespace repose {

namespace {

std::string value_text(const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// The key of a run: its resolved scene without the name (a label, not physics), plus the
// code revision.
std::string run_key(nlohmann::json resolved, const std::string& revision) {
    resolved.erase("name");
    return hash_hex(resolved.dump() + "\nrevision " + revision);
}

Scene parse_point(const nlohmann::json& doc, const std::string& where) {
    try {
        return parse_scene(doc);
    } catch (const ConfigError& e) {
        throw ConfigError(where + ": " + e.what());
    }
}

// Fails here, not hours later in a run: the contact constants (dt against the stability
// bound, restitution in reach) and whether the grains fit the drum. Returns dt and the
// grain count (estimated from the fill where the drum is not filled here).
struct Runnable {
    double dt_s, particles;
};
Runnable check_runnable(const Scene& scene, const std::string& where, bool check_fill) {
    try {
        const double dt = derive_contact_constants(scene, scene.grains.min_diameter_m(), scene.grains.diameter_m,
                                                   scene.grains.max_diameter_m())
                              .dt_s;
        // Figure sets and calibrations plan within the limits a single run has by default.
        const RunEstimate estimate = estimate_run(scene);
        check_run_limits(scene, estimate, false);
        if (scene.explicit_particles()) return {dt, double(scene.particles.size())};
        if (check_fill && scene.fill.from_bed.empty()) return {dt, double(lattice_fill(scene).size())};
        return {dt, scene.fill.fraction * scene.fill.packing_fraction * kPi * scene.drum.radius_m *
                        scene.drum.radius_m * scene.drum.length_m / (kPi / 6 * std::pow(scene.grains.diameter_m, 3))};
    } catch (const ConfigError& e) {
        throw ConfigError(where + ": " + e.what());
    }
}

// The settle-only scene whose bed the point starts from: what the settling depends on
// (drum, grains, contact, gravity, time step, fill, seed, the settle phase) and nothing else.
nlohmann::json bed_document(const nlohmann::json& resolved) {
    nlohmann::json bed = resolved;
    bed["name"] = "settled-bed";
    bed["drum"]["omega_rpm"] = 0.0;
    bed["phases"]["transient_rev"] = 0.0;
    bed["phases"]["measure_rev"] = 0.0;
    // A bed is settled alike for a run of any length: its hash is a fixed-length bed's.
    for (const char* key : {"length", "transient_max_rev", "measure_max_rev"}) bed["phases"].erase(key);
    bed["analysis"] = {{"enabled", false}};
    bed["output"] = {{"snapshots", false}, {"settled_bed", true}};
    return bed;
}

}  // namespace

nlohmann::json scene_value(const PlannedPoint& point, const std::string& path) {
    const Scene& s = point.scene;
    if (path == "d/R") return s.grains.diameter_m / s.drum.radius_m;
    if (path == "|g|") return norm(s.gravity_m_s2);
    if (path == "gravity_m_s2") return norm(s.gravity_m_s2);
    const nlohmann::json* value = find_path(point.resolved, path);
    return value ? *value : nlohmann::json(nullptr);
}

std::vector<std::size_t> select_points(const std::vector<std::string>& sweeps, const nlohmann::json& at,
                                       const Plan& plan) {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < plan.points.size(); ++i) {
        const PlannedPoint& p = plan.points[i];
        bool in = sweeps.empty();
        for (const auto& s : sweeps) in = in || std::count(p.sweeps.begin(), p.sweeps.end(), s) > 0;
        for (auto it = at.begin(); in && it != at.end(); ++it)
            in = json_values_match(scene_value(p, it.key()), it.value());
        if (in) out.push_back(i);
    }
    return out;
}

void reparse_point(PlannedPoint& p, const std::string& where) {
    p.scene = parse_point(p.document, where);
    p.resolved = scene_to_json(p.scene);
}

namespace {

// The points of sweep `si` (its scene: the base, the sweep's set, each combination of its
// values), appended to plan.points.
void plan_sweep(const StudySpec& set, std::size_t si, const nlohmann::json& base, Plan& plan) {
    const SweepSpec& sweep = set.sweeps[si];
    const std::string where = "sweeps[" + std::to_string(si) + "] (\"" + sweep.name + "\")";
    nlohmann::json sweep_base = base;
    for (auto it = sweep.set.begin(); it != sweep.set.end(); ++it) {
        try {
            set_path(sweep_base, it.key(), it.value());
        } catch (const ConfigError& e) {
            throw ConfigError(where + ".set: " + e.what());
        }
    }
    std::size_t count = 1;
    for (const auto& kv : sweep.vary) {
        count = sweep.zip ? kv.second.size() : count * kv.second.size();
        if (count > kMaxPoints) break;
    }
    if (count + plan.points.size() > kMaxPoints)
        throw ConfigError(where + ": the sweeps make more than " + std::to_string(kMaxPoints) +
                          " points: expected fewer values (or \"combine\": \"zip\" instead of the product)");
    // Index vectors over the value lists: zipped, or the cartesian product.
    std::vector<std::vector<std::size_t>> combos;
    if (sweep.zip) {
        for (std::size_t k = 0; k < sweep.vary.front().second.size(); ++k)
            combos.push_back(std::vector<std::size_t>(sweep.vary.size(), k));
    } else {
        const std::size_t n = sweep.vary.size();
        std::vector<std::size_t> idx(n, 0);
        for (;;) {
            combos.push_back(idx);
            std::size_t d = n;  // odometer: the last list turns fastest
            while (d > 0 && ++idx[d - 1] == sweep.vary[d - 1].second.size()) idx[--d] = 0;
            if (d == 0) break;
        }
    }
    for (const auto& combo : combos) {
        PlannedPoint p;
        p.document = sweep_base;
        p.parameters = nlohmann::json::object();
        std::string label = sweep.name + ":";
        for (std::size_t k = 0; k < combo.size(); ++k) {
            const auto& [key, values] = sweep.vary[k];
            const nlohmann::json& v = values[combo[k]];
            try {
                set_path(p.document, key, v);
            } catch (const ConfigError& e) {
                throw ConfigError(where + ".vary: " + e.what());
            }
            p.parameters[key] = v;
            label += " " + key + " = " + value_text(v);
        }
        p.label = label;
        p.sweeps = {sweep.name};
        p.document["name"] = set.name + "/" + sweep.name;
        p.origin = where + ".vary at " + p.parameters.dump();
        p.scene = parse_point(p.document, p.origin);
        p.resolved = scene_to_json(p.scene);
        plan.points.push_back(std::move(p));
    }
}

// Keys, shared beds, and one point per key (two sweeps may ask for the same scene).
void key_points(Plan& plan, const std::string& revision, bool check_fill) {
    std::map<std::string, std::size_t> by_key, bed_by_key;
    std::vector<PlannedPoint> unique;
    for (PlannedPoint& p : plan.points) {
        const Runnable run = check_runnable(p.scene, p.origin, check_fill);
        const double dt = run.dt_s;
        p.particles_estimate = run.particles;
        const double rev = revolution_s(p.scene.drum.omega_rpm);
        // An accuracy-driven point: the revolutions its targets are expected to need.
        const RunEstimate expected = estimate_run(p.scene);
        p.simulated_s = (expected.transient_rev + expected.measure_rev) * rev;
        p.cost_estimate = p.particles_estimate * p.simulated_s / dt;
        nlohmann::json keyed = p.resolved;
        const bool shares_bed = p.scene.fill.from_bed.empty() && !p.scene.explicit_particles() &&
                                p.scene.phases.settle_max_s > 0 && norm(p.scene.gravity_m_s2) > 0;
        if (shares_bed) {
            PlannedBed bed;
            bed.document = bed_document(p.resolved);
            const Scene bed_scene = parse_point(bed.document, p.origin + " (its settled bed)");
            bed.key = run_key(scene_to_json(bed_scene), revision);
            bed.cost_estimate = p.particles_estimate * p.scene.phases.settle_max_s / dt;
            auto [it, fresh] = bed_by_key.emplace(bed.key, plan.beds.size());
            if (fresh) plan.beds.push_back(bed);
            p.bed = int(it->second);
            // The point's own key names its bed by key, not by where the bed lies on disk.
            keyed["fill"]["from_bed"] = "bed:" + bed.key;
            keyed["phases"]["settle_max_s"] = 0.0;
        } else if (p.scene.fill.from_bed.empty()) {
            p.cost_estimate += p.particles_estimate * p.scene.phases.settle_max_s / dt;
        }
        p.key = run_key(keyed, revision);
        auto [it, fresh] = by_key.emplace(p.key, unique.size());
        if (fresh) {
            unique.push_back(std::move(p));
        } else {
            auto& s = unique[it->second].sweeps;
            for (const auto& name : p.sweeps)
                if (std::find(s.begin(), s.end(), name) == s.end()) s.push_back(name);
        }
    }
    plan.points = std::move(unique);
}

}  // namespace

Plan plan_study(const StudySpec& set, const std::string& revision, bool check_fill,
                const std::function<void(Plan&)>& amend) {
    // What a figure set's point keeps unless the set asks for more: no snapshot files, no
    // renders, no settled bed of its own (the shared bed is a run of its own).
    nlohmann::json base = set.base;
    set_path(base, "output.snapshots", false);
    set_path(base, "output.settled_bed", false);
    set_path(base, "output.renders", nlohmann::json::array());
    for (auto it = set.set.begin(); it != set.set.end(); ++it) set_path(base, it.key(), it.value());
    parse_point(base, "the base scene with the set's \"set\"");  // sound before its sweeps are

    Plan plan;
    for (std::size_t si = 0; si < set.sweeps.size(); ++si) plan_sweep(set, si, base, plan);
    if (amend) amend(plan);
    key_points(plan, revision, check_fill);
    return plan;
}

}  // namespace repose
