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

// Sets document["a"]["b"]["c"] = value for path "a.b.c", making objects on the way; throws
// ConfigError when a step is not an object.
void set_path(nlohmann::json& document, const std::string& path, const nlohmann::json& value);
// The value at path "a.b.c", or nullptr when a step is missing or not an object.
const nlohmann::json* find_path(const nlohmann::json& document, const std::string& path);
// Equal JSON values, numbers within a relative 1e-9 (20 and 20.0, or a value read back from text).
bool json_values_match(const nlohmann::json& a, const nlohmann::json& b);

}  // namespace repose
