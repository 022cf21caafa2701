// Checked reading of JSON configs: every error names the key path, the value and what
// was expected; unknown keys are errors with a "did you mean" when one is close.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>

#include "engine/config_error.hpp"
#include "engine/vec3.hpp"

namespace repose {

// Parses text as JSON, reporting syntax errors with line and column.
nlohmann::json parse_json_text(const std::string& text, const std::string& source_name);
nlohmann::json read_json_file(const std::string& path);

// Levenshtein distance, for "did you mean".
int edit_distance(const std::string& a, const std::string& b);

class JsonReader {
public:
    JsonReader(const nlohmann::json& object, std::string path);

    bool has(const std::string& key) const;
    double number(const std::string& key, double fallback) const;
    double positive(const std::string& key, double fallback) const;
    double non_negative(const std::string& key, double fallback) const;
    double in_range(const std::string& key, double fallback, double lo, double hi, const char* what) const;
    std::uint64_t unsigned_integer(const std::string& key, std::uint64_t fallback) const;
    bool boolean(const std::string& key, bool fallback) const;
    std::string string(const std::string& key, const std::string& fallback) const;
    std::string choice(const std::string& key, const std::string& fallback,
                       const std::vector<std::string>& allowed) const;
    Vec3 vec3(const std::string& key, Vec3 fallback) const;
    JsonReader object(const std::string& key) const;  // {} when absent
    const nlohmann::json& raw(const std::string& key) const;
    std::string path_of(const std::string& key) const;

    // Throws for the first key that no accessor asked for.
    void reject_unknown_keys() const;

    [[noreturn]] void fail(const std::string& key, const std::string& expected) const;

private:
    const nlohmann::json& get(const std::string& key) const;
    const nlohmann::json* object_;
    std::string path_;
    mutable std::set<std::string> seen_;
};

std::string describe_value(const nlohmann::json& value);

}  // namespace repose
