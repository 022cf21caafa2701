#include "materials.hpp"

#include "json_reader.hpp"

namespace repose {

// data/materials/*.json as text, written by CMake (materials_embedded.cpp.in).
extern const std::vector<std::pair<const char*, const char*>>& embedded_material_files();

namespace {

void fill_missing(nlohmann::json& document, const nlohmann::json& values, const std::string& prefix) {
    for (auto it = values.begin(); it != values.end(); ++it) {
        const std::string path = prefix.empty() ? it.key() : prefix + "." + it.key();
        if (it.value().is_object())
            fill_missing(document, it.value(), path);
        else if (!find_path(document, path))
            set_path(document, path, it.value());
    }
}

}  // namespace

const std::vector<Material>& materials() {
    static const std::vector<Material> list = [] {
        std::vector<Material> out;
        for (const auto& [file, text] : embedded_material_files()) {
            const nlohmann::json j = parse_json_text(text, file);
            Material m;
            m.name = j.at("name").get<std::string>();
            m.summary = j.value("summary", "");
            m.source = j.value("source", "");
            m.values = nlohmann::json::object();
            for (const char* section : {"grains", "contact"})
                if (j.contains(section)) m.values[section] = j[section];
            out.push_back(std::move(m));
        }
        return out;
    }();
    return list;
}

const Material& find_material(const std::string& name) {
    std::string names;
    for (const auto& m : materials()) {
        if (m.name == name) return m;
        names += (names.empty() ? "\"" : ", \"") + m.name + "\"";
    }
    throw ConfigError("material = \"" + name + "\": expected one of the built-in materials " + names +
                      " (data/materials/)");
}

std::string apply_material(nlohmann::json& document) {
    if (!document.is_object() || !document.contains("material")) return "";
    if (!document["material"].is_string())
        throw ConfigError("material = " + describe_value(document["material"]) +
                          ": expected a material name (a string)");
    const Material& m = find_material(document["material"].get<std::string>());
    fill_missing(document, m.values, "");
    return m.name;
}

}  // namespace repose
