#include "cached_result.hpp"

#include <cmath>
#include <filesystem>

#include "scene/json_reader.hpp"
#include "scene/scene_json.hpp"
#include "results/run_result.hpp"

namespace repose {

namespace {

bool skipped(const std::string& path) {
    return path == "/name" || path == "/fill/from_bed" || path == "/phases/settle_max_s";
}

// The first leaf of `want` that `have` does not match, as "path: want vs have", or "".
std::string first_difference(const nlohmann::json& want, const nlohmann::json& have, const std::string& path) {
    if (skipped(path)) return "";
    if (want.is_object()) {
        for (auto it = want.begin(); it != want.end(); ++it) {
            const std::string p = path + "/" + it.key();
            if (skipped(p)) continue;
            if (!have.is_object() || !have.contains(it.key())) {
                // A zero or empty value is one the run may resolve or leave out.
                if ((it->is_number() && it->get<double>() == 0.0) || it->is_null() || (it->is_array() && it->empty()))
                    continue;
                return p + ": " + it->dump() + " vs (absent)";
            }
            const std::string d = first_difference(*it, have[it.key()], p);
            if (!d.empty()) return d;
        }
        return "";
    }
    if (want.is_number()) {
        const double w = want.get<double>();
        if (w == 0.0) return "";  // "derive it": the run writes what it derived
        if (!have.is_number()) return path + ": " + want.dump() + " vs " + have.dump().substr(0, 60);
        const double h = have.get<double>();
        if (std::abs(w - h) <= 1e-12 * std::max(std::abs(w), std::abs(h))) return "";
        return path + ": " + want.dump() + " vs " + have.dump();
    }
    if (want.is_array()) {
        if (!have.is_array() || have.size() != want.size())
            return path + ": " + want.dump().substr(0, 60) + " vs " + have.dump().substr(0, 60);
        for (std::size_t k = 0; k < want.size(); ++k) {
            const std::string d = first_difference(want[k], have[k], path + "/" + std::to_string(k));
            if (!d.empty()) return d;
        }
        return "";
    }
    if (want != have) return path + ": " + want.dump().substr(0, 60) + " vs " + have.dump().substr(0, 60);
    return "";
}

}  // namespace

std::string cached_result_problem(const nlohmann::json& result, const nlohmann::json& job_document) {
    const std::string why = run_result_shape_problem(result);
    if (!why.empty()) return "not a result of repose run (" + why + ")";
    const std::string values = result_values_problem(result);
    if (!values.empty()) return "its numbers cannot be a run's (" + values + ")";
    nlohmann::json expected;
    try {
        expected = scene_to_json(parse_scene(job_document));
    } catch (const std::exception&) {
        return "";  // the plan's scene does not parse here: the run itself will say why
    }
    const std::string d = first_difference(expected, read_run_result(result).scene, "");
    if (!d.empty()) return "it is the result of another scene (" + d + ")";
    return "";
}

std::string cached_result_file_problem(const std::string& path, const nlohmann::json& job_document) {
    nlohmann::json result;
    try {
        result = read_json_file(path);  // size and depth capped
    } catch (const std::exception& e) {
        return std::string("it is not readable JSON (") + e.what() + ")";
    }
    const std::string problem = cached_result_problem(result, job_document);
    if (!problem.empty()) return problem;
    const std::string dir = std::filesystem::path(path).parent_path().string();
    return result_checksum_problem(result, dir.empty() ? "." : dir);
}

}  // namespace repose
