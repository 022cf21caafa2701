#include "math_text.hpp"

#include <cctype>
#include <utility>
#include <vector>

namespace repose {

namespace {

// Longest first: dTheta before Theta.
const std::vector<std::pair<std::string, std::string>> kGreek = {
    {"dTheta", "ΔΘ"}, {"Theta", "Θ"}, {"Omega", "Ω"}, {"Delta", "Δ"}, {"alpha", "α"}, {"gamma", "γ"},
    {"sigma", "σ"},   {"zeta", "ζ"},  {"beta", "β"},  {"chi", "χ"},   {"rho", "ρ"},   {"mu", "μ"}};

bool letter(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }

// The Greek word starting at i, or none; a word ends where no lower-case letter follows.
const std::pair<std::string, std::string>* greek_at(const std::string& s, std::size_t i) {
    if (i > 0 && letter(s[i - 1])) return nullptr;
    for (const auto& g : kGreek) {
        if (s.compare(i, g.first.size(), g.first) != 0) continue;
        const std::size_t end = i + g.first.size();
        if (end < s.size() && std::islower(static_cast<unsigned char>(s[end]))) continue;
        return &g;
    }
    return nullptr;
}

// After a symbol: "_inf" -> infinity, "_c"/"_w" joined, "_word" -> " word"; returns the
// characters consumed.
std::size_t subscript(const std::string& s, std::size_t i, std::string& out) {
    if (i >= s.size() || s[i] != '_') return 0;
    std::size_t end = i + 1;
    while (end < s.size() && (std::isalnum(static_cast<unsigned char>(s[end])))) ++end;
    const std::string word = s.substr(i + 1, end - i - 1);
    if (word.empty()) return 0;
    if (word == "inf")
        out += "∞";
    else if (word.size() == 1)
        out += word;
    else
        out += " " + word;
    return end - i;
}

}  // namespace

std::string math_text(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size();) {
        if (const auto* g = greek_at(s, i)) {
            out += g->second;
            i += g->first.size();
            i += subscript(s, i, out);
            continue;
        }
        if (s.compare(i, 2, "+-") == 0) {
            out += "±", i += 2;
        } else if (s.compare(i, 2, "^2") == 0) {
            out += "²", i += 2;
        } else if (s.compare(i, 5, "(deg)") == 0) {
            out += "(°)", i += 5;
        } else if (s.compare(i, 4, " deg") == 0 && i > 0 && std::isdigit(static_cast<unsigned char>(s[i - 1])) &&
                   (i + 4 == s.size() || !letter(s[i + 4]))) {
            out += "°", i += 4;
        } else {
            out += s[i++];
        }
    }
    return out;
}

}  // namespace repose
