#include "json_reader.hpp"

#include <filesystem>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace repose {

namespace {
const nlohmann::json& empty_object() {
    static const nlohmann::json empty = nlohmann::json::object();
    return empty;
}
}  // namespace

namespace {
// A config needs a handful of levels; a deeper document is refused while it is read, before
// any recursive copy, dump or destructor walks it (a 200,000-deep one crashed them).
constexpr int kMaxJsonDepth = 64;
constexpr std::size_t kMaxJsonBytes = std::size_t(64)
                                      << 20;  // a scene with a million listed grains is ~100 MB: use a bed file
struct TooDeep {};
struct Repeated {};
}  // namespace

nlohmann::json parse_json_text(const std::string& text, const std::string& source_name) {
    try {
        // Keys seen in each open object, and the key each is under: a key given twice is an
        // error, not "the last one wins" (nlohmann keeps the last silently; a user who wrote
        // -5 and then 0.01 meant one of them).
        std::vector<std::set<std::string>> keys;
        std::vector<std::string> names;
        std::string repeated;
        try {
            return nlohmann::json::parse(text,
                                         [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
                                             using E = nlohmann::json::parse_event_t;
                                             if (depth > kMaxJsonDepth) throw TooDeep{};
                                             if (event == E::object_start) {
                                                 keys.emplace_back();
                                                 names.emplace_back();
                                             } else if (event == E::object_end && !keys.empty()) {
                                                 keys.pop_back();
                                                 names.pop_back();
                                             } else if (event == E::key && !keys.empty()) {
                                                 const std::string key = parsed.get<std::string>();
                                                 names.back() = key;
                                                 if (!keys.back().insert(key).second) {
                                                     for (const auto& n : names)
                                                         repeated += (repeated.empty() ? "" : ".") + n;
                                                     throw Repeated{};
                                                 }
                                             }
                                             return true;
                                         });
        } catch (const Repeated&) {
            throw ConfigError(source_name + ": " + repeated +
                              " appears twice in one object: expected each key once "
                              "(JSON readers disagree on which one counts)");
        } catch (const TooDeep&) {
            throw ConfigError(source_name + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                              " levels: expected a config (a handful of levels)");
        }
    } catch (const nlohmann::json::parse_error& e) {
        // nlohmann gives a byte offset; users want line and column.
        std::size_t offset = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
        int line = 1, column = 1;
        for (std::size_t i = 0; i < offset; ++i) {
            if (text[i] == '\n') {
                ++line;
                column = 1;
            } else {
                ++column;
            }
        }
        std::string detail = e.what();
        auto pos = detail.find("parse error");
        if (pos != std::string::npos) detail = detail.substr(pos);
        throw ConfigError(source_name + ":" + std::to_string(line) + ":" + std::to_string(column) +
                          ": malformed JSON (" + detail + ")");
    } catch (const nlohmann::json::exception& e) {
        // A number too large for a double, for instance (found by fuzzing).
        std::string detail = e.what();
        auto pos = detail.find("] ");
        if (pos != std::string::npos) detail = detail.substr(pos + 2);
        throw ConfigError(source_name + ": malformed JSON (" + detail + ")");
    }
}

nlohmann::json read_json_file(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a directory, expected a JSON file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError(path + ": cannot open file for reading");
    // Read with a cap: /dev/zero or a runaway file must not fill the memory.
    std::string text;
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
        text.append(chunk, std::size_t(in.gcount()));
        if (text.size() > kMaxJsonBytes)
            throw ConfigError(path + ": larger than " + std::to_string(kMaxJsonBytes >> 20) +
                              " MiB: expected a JSON config (list many grains in a bed file, fill.from_bed)");
    }
    return parse_json_text(text, path);
}

int edit_distance(const std::string& a, const std::string& b) {
    std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = int(j);
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = int(i);
        for (std::size_t j = 1; j <= b.size(); ++j) {
            int sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string describe_value(const nlohmann::json& value) {
    std::string text = value.dump();
    if (text.size() > 60) text = text.substr(0, 57) + "...";
    return text;
}

JsonReader::JsonReader(const nlohmann::json& object, std::string path) : object_(&object), path_(std::move(path)) {
    if (!object.is_object()) {
        throw ConfigError((path_.empty() ? std::string("the top level") : path_) + " = " + describe_value(object) +
                          ": expected a JSON object {...}");
    }
}

std::string JsonReader::path_of(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void JsonReader::fail(const std::string& key, const std::string& expected) const {
    std::string message = path_of(key);
    if (object_->contains(key)) message += " = " + describe_value((*object_)[key]);
    throw ConfigError(message + ": expected " + expected);
}

bool JsonReader::has(const std::string& key) const {
    seen_.insert(key);
    return object_->contains(key);
}

const nlohmann::json& JsonReader::get(const std::string& key) const {
    seen_.insert(key);
    return (*object_)[key];
}

const nlohmann::json& JsonReader::raw(const std::string& key) const {
    if (!has(key)) return empty_object();
    return get(key);
}

double JsonReader::number(const std::string& key, double fallback) const {
    if (!has(key)) return fallback;
    const auto& v = get(key);
    if (!v.is_number()) fail(key, "a number");
    double x = v.get<double>();
    if (!std::isfinite(x)) fail(key, "a finite number");
    return x;
}

double JsonReader::positive(const std::string& key, double fallback) const {
    double x = number(key, fallback);
    if (!(x > 0)) fail(key, "a number > 0");
    return x;
}

double JsonReader::non_negative(const std::string& key, double fallback) const {
    double x = number(key, fallback);
    if (!(x >= 0)) fail(key, "a number >= 0");
    return x;
}

double JsonReader::in_range(const std::string& key, double fallback, double lo, double hi, const char* what) const {
    double x = number(key, fallback);
    if (!(x >= lo && x <= hi)) fail(key, what);
    return x;
}

std::uint64_t JsonReader::unsigned_integer(const std::string& key, std::uint64_t fallback) const {
    if (!has(key)) return fallback;
    const auto& v = get(key);
    // Parsed text stores 0 and up as unsigned, but a document built in code (an echo, an
    // override) may hold a signed integer: accept both when not negative. (Found by fuzzing.)
    if (v.is_number_unsigned()) return v.get<std::uint64_t>();
    if (v.is_number_integer() && v.get<std::int64_t>() >= 0) return std::uint64_t(v.get<std::int64_t>());
    fail(key, "a non-negative integer");
}

bool JsonReader::boolean(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    const auto& v = get(key);
    if (!v.is_boolean()) fail(key, "true or false");
    return v.get<bool>();
}

std::string JsonReader::string(const std::string& key, const std::string& fallback) const {
    if (!has(key)) return fallback;
    const auto& v = get(key);
    if (!v.is_string()) fail(key, "a string");
    return v.get<std::string>();
}

std::string JsonReader::choice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& allowed) const {
    std::string s = string(key, fallback);
    if (std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
        fail(key, "one of " + list);
    }
    return s;
}

Vec3 JsonReader::vec3(const std::string& key, Vec3 fallback) const {
    if (!has(key)) return fallback;
    const auto& v = get(key);
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
        fail(key, "an array of 3 numbers [x, y, z]");
    Vec3 r{v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
    if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z)) fail(key, "finite numbers");
    return r;
}

JsonReader JsonReader::object(const std::string& key) const {
    if (!has(key)) return JsonReader(empty_object(), path_of(key));
    const auto& v = get(key);
    if (!v.is_object()) fail(key, "a JSON object {...}");
    return JsonReader(v, path_of(key));
}

void JsonReader::reject_unknown_keys() const {
    for (auto it = object_->begin(); it != object_->end(); ++it) {
        if (seen_.count(it.key())) continue;
        std::string best;
        int best_distance = 1 << 30;
        for (const auto& known : seen_) {
            int d = edit_distance(it.key(), known);
            if (d < best_distance) {
                best_distance = d;
                best = known;
            }
        }
        std::string message = path_of(it.key()) + ": unknown key";
        if (!best.empty() && best_distance <= std::max<int>(2, int(best.size()) / 3))
            message += " (did you mean \"" + best + "\"?)";
        else if (!seen_.empty()) {
            std::string list;
            for (const auto& k : seen_) list += (list.empty() ? "" : ", ") + k;
            message += "; known keys here: " + list;
        }
        throw ConfigError(message);
    }
}

void set_path(nlohmann::json& document, const std::string& path, const nlohmann::json& value) {
    nlohmann::json* node = &document;
    std::size_t start = 0;
    for (;;) {
        auto dot = path.find('.', start);
        std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (key.empty()) throw ConfigError(path + ": empty key in the path");
        if (!node->is_object()) throw ConfigError(path + ": " + path.substr(0, start - 1) + " is not an object");
        if (dot == std::string::npos) {
            (*node)[key] = value;
            return;
        }
        node = &(*node)[key];
        if (node->is_null()) *node = nlohmann::json::object();
        start = dot + 1;
    }
}

const nlohmann::json* find_path(const nlohmann::json& document, const std::string& path) {
    const nlohmann::json* node = &document;
    std::size_t start = 0;
    for (;;) {
        const auto dot = path.find('.', start);
        const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (!node->is_object() || !node->contains(key)) return nullptr;
        node = &(*node)[key];
        if (dot == std::string::npos) return node;
        start = dot + 1;
    }
}

bool json_values_match(const nlohmann::json& a, const nlohmann::json& b) {
    if (a.is_number() && b.is_number()) {
        const double x = a.get<double>(), y = b.get<double>();
        return std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y));
    }
    return a == b;
}

}  // namespace repose
