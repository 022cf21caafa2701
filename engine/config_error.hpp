// The error of a scene (or any config) that cannot be run as given: what() is the whole
// user-facing message, naming the key, the value and what was expected.
#pragma once
#include <stdexcept>

namespace repose {

struct ConfigError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace repose
