// Reading numbers out of a run's result.json: NaN where the path is missing or not a number
// (a failed fit, a quantity a periodic slab does not measure).
#pragma once
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>

namespace repose {

inline double number_at(const nlohmann::json& j, std::initializer_list<const char*> path) {
    const nlohmann::json* n = &j;
    for (const char* k : path) {
        if (!n->is_object() || !n->contains(k)) return NAN;
        n = &(*n)[k];
    }
    return n->is_number() ? n->get<double>() : NAN;
}

// A finite number as JSON, else null.
inline nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace repose
