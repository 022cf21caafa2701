// The time now as ISO 8601 UTC ("2026-12-25T08:00:00Z"), for records a reader compares across
// machines (a lock's holder, a manifest's run).
#pragma once
#include <ctime>
#include <string>

namespace repose {

inline std::string utc_now_text() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

}  // namespace repose
