// "a, b, c": the names of a list or set, for a cell or a message (the figures' checks and the
// report's tables).
#pragma once
#include <string>

namespace repose {

template <class Names>
std::string comma_list(const Names& names) {
    std::string text;
    for (const auto& n : names) text += (text.empty() ? "" : ", ") + std::string(n);
    return text;
}

}  // namespace repose
