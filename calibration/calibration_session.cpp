#include "calibration_session.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <set>

#include "report/figure_set.hpp"
#include "report/plan_runs.hpp"
#include "report/point_plan.hpp"

namespace repose {

namespace {

std::string sweep_name(std::size_t evaluation, std::size_t group) {
    return "e" + std::to_string(evaluation) + "_c" + std::to_string(group);
}

// A figure set in code: one sweep (one point) per evaluation and condition group.
FigureSet batch_set(const CalibrationSpec& spec, const std::vector<std::vector<double>>& batch,
                    std::size_t first_index) {
    FigureSet set;
    set.name = spec.name;
    set.source = spec.source;
    set.base = spec.base;
    for (std::size_t k = 0; k < batch.size(); ++k)
        for (std::size_t g = 0; g < spec.groups.size(); ++g) {
            SweepSpec s;
            s.name = sweep_name(first_index + k, g);
            const ConditionGroup& group = spec.groups[g];
            for (auto it = group.at.begin(); it != group.at.end(); ++it) s.set[it.key()] = it.value();
            s.set["analysis.needs"] = group.needs;
            for (std::size_t j = 0; j < spec.parameters.size(); ++j) s.set[spec.parameters[j].key] = batch[k][j];
            set.sweeps.push_back(std::move(s));  // no "vary": one point, the sweep's scene
        }
    return set;
}

double bed_core_s(const std::string& dir) {
    try {
        std::ifstream in(dir + "/result.json");
        return result_wall_s(nlohmann::json::parse(in));
    } catch (const std::exception&) {
        return 0;
    }
}

}  // namespace

CalibrationOutcome run_calibration(const CalibrationSpec& spec, ResponseSurfaceSearch& search,
                                   const CalibrationSessionOptions& o, const MpiWorld& world) {
    CalibrationOutcome out;
    std::set<std::string> beds_counted;  // a bed's cost counts once, for the first evaluation that used it
    const bool root = world.rank == 0;
    for (;;) {
        const auto batch = search.propose();
        if (batch.empty()) break;
        const std::size_t first = search.history().size();
        const FigureSet set = batch_set(spec, batch, first);
        const Plan plan = plan_points(set, o.revision);
        const PlanJobs jobs = plan_jobs(plan, o.cache_dir);
        std::map<std::string, std::size_t> point_of_sweep;
        for (std::size_t i = 0; i < plan.points.size(); ++i)
            for (const auto& s : plan.points[i].sweeps) point_of_sweep[s] = i;

        if (o.dry_run && jobs_missing(jobs) > 0) {
            if (root) {
                std::printf(
                    "next: %s of %zu evaluation(s) at %zu condition(s), %zu evaluation(s) done before it (from the "
                    "cache)\n",
                    search.proposed_stage().c_str(), batch.size(), spec.groups.size(), first);
                for (std::size_t k = 0; k < batch.size(); ++k) {
                    std::printf("  evaluation %zu:", first + k);
                    for (std::size_t j = 0; j < spec.parameters.size(); ++j)
                        std::printf(" %s = %.6g", spec.parameters[j].key.c_str(), batch[k][j]);
                    std::printf("\n");
                }
                print_plan(plan, jobs, {});
            }
            out.dry_run_stopped = true;
            out.estimated_core_s_next = plan_cost(jobs, false) / kPlanningParticleStepsPerCoreSecond;
            out.estimated_core_s_per_evaluation =
                plan_cost(jobs, true) / kPlanningParticleStepsPerCoreSecond / double(batch.size());
            out.next_batch_size = batch.size();
            return out;
        }
        // Everything is cached here (a dry run stopped above otherwise), so this runs
        // nothing: it reads the cache through the same path as a real session.
        const PlanOutcomes ran = run_plan(jobs, o.runner, world);
        if (ran.signal || ran.unfinished) {
            out.signal = ran.signal;
            out.unfinished = ran.unfinished;
            return out;
        }

        std::vector<Evaluation> evaluations;
        for (std::size_t k = 0; k < batch.size(); ++k) {
            Evaluation e;
            e.values.assign(spec.targets.size(), Measured{});
            EvaluationRecord rec;
            for (std::size_t g = 0; g < spec.groups.size(); ++g) {
                const std::size_t i = point_of_sweep.at(sweep_name(first + k, g));
                const PlannedPoint& p = plan.points[i];
                const PointOutcome& po = ran.points[i];
                rec.point_keys.push_back(p.key);
                rec.point_dirs.push_back(po.dir);
                rec.status.push_back(po.ok ? (po.cached ? "cached" : "ran") : "failed: " + po.message);
                rec.models.push_back(p.scene.drum.periodic_axis ? "periodic slab"
                                     : p.scene.drum.mirror_axis ? "half drum"
                                                                : "whole drum");
                rec.estimated_particle_steps += p.cost_estimate;
                rec.from_cache += po.cached;
                // A point two evaluations share (the same scene) costs once.
                bool first_use = true;
                for (std::size_t k2 = 0; k2 < k; ++k2)
                    for (std::size_t g2 = 0; g2 < spec.groups.size(); ++g2)
                        first_use = first_use && point_of_sweep.at(sweep_name(first + k2, g2)) != i;
                for (const auto& earlier : out.records)
                    for (const auto& key : earlier.point_keys) first_use = first_use && key != p.key;
                if (po.ok && first_use) rec.core_s += result_wall_s(po.result);
                if (p.bed >= 0 && beds_counted.insert(plan.beds[std::size_t(p.bed)].key).second)
                    rec.core_s += bed_core_s(ran.beds[std::size_t(p.bed)].dir);
                if (!po.ok) continue;
                for (std::size_t t : spec.groups[g].targets) e.values[t] = spec.targets[t].quantity->read(po.result);
            }
            e.cost_core_s = rec.core_s;
            evaluations.push_back(std::move(e));
            out.records.push_back(std::move(rec));
        }
        search.observe(evaluations);
    }
    return out;
}

}  // namespace repose
