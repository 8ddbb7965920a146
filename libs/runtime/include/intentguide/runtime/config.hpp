#pragma once
// The runtime's configuration file (YAML): every parameter with its unit and default in
// config/intentguide.yaml. Unknown keys, wrong types and out-of-range values are errors that
// name the file, line and key.
#include <string>

#include "intentguide/runtime/settings.hpp"

namespace intentguide::runtime {

/// Parses YAML text; `source` names it in errors. Missing keys keep their defaults.
[[nodiscard]] RuntimeConfig parseRuntimeConfig(const std::string& yaml, const std::string& source);
/// Reads a config file (InputError naming the file on any problem).
[[nodiscard]] RuntimeConfig loadRuntimeConfig(const std::string& path);
/// The full configuration as YAML, every key with its unit in a comment.
[[nodiscard]] std::string formatRuntimeConfig(const RuntimeConfig& config);

}  // namespace intentguide::runtime
