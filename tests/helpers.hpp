#pragma once
#include <nlohmann/json.hpp>

#include "engine/engine.hpp"
#include "scene/scene_json.hpp"

namespace repose::test {

// A scene with explicit grains, no gravity, a resting drum; `extra` is merged on top.
inline Scene explicit_scene(const nlohmann::json& particles, const nlohmann::json& extra = nlohmann::json::object()) {
    nlohmann::json j = {
        {"drum", {{"radius_m", 0.05}, {"length_m", 0.1}, {"omega_rpm", 0}}},
        {"gravity_m_s2", {0, 0, 0}},
        {"particles", particles},
    };
    j.merge_patch(extra);
    return parse_scene(j);
}

inline nlohmann::json grain(Vec3 x, Vec3 v, double d) {
    return {{"position_m", {x.x, x.y, x.z}}, {"velocity_m_s", {v.x, v.y, v.z}}, {"diameter_m", d}};
}

// Index of the grain with this id (the engine reorders grains).
inline std::size_t index_of(const Engine& e, std::uint32_t id) {
    for (std::size_t i = 0; i < e.size(); ++i)
        if (e.grains().id[i] == id) return i;
    return e.size();
}

}  // namespace repose::test
