// How OpenMP's threads wait at the step's barriers, as outputs record it: OMP_WAIT_POLICY and,
// where set, GOMP_SPINCOUNT (app/main.cpp sets both for --threads above 1; the user's own
// values are kept). A cost figure is only comparable to another with the same waiting.
#pragma once
#include <cstdlib>
#include <string>

namespace repose {

inline std::string thread_wait_text() {
    const char* policy = std::getenv("OMP_WAIT_POLICY");
    const char* spins = std::getenv("GOMP_SPINCOUNT");
    std::string text = policy ? policy : "libgomp default";
    if (spins) text += std::string(", GOMP_SPINCOUNT=") + spins;
    return text;
}

}  // namespace repose
