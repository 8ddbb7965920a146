#pragma once
// The perception configuration file (YAML, config/perception.yaml): every parameter with its
// unit and default. Unknown keys, wrong types and out-of-range values are errors naming the
// file, line and key.
#include <string>

#include "intentguide/perception/tabletop.hpp"
#include "intentguide/perception/tracker.hpp"

namespace intentguide::perception {

struct PerceptionConfig {
  TabletopConfig tabletop{};
  TrackerConfig tracker{};
};

/// Parses YAML text; `source` names it in errors. Missing keys keep their defaults.
[[nodiscard]] PerceptionConfig parsePerceptionConfig(const std::string& yaml, const std::string& source);
[[nodiscard]] PerceptionConfig loadPerceptionConfig(const std::string& path);
/// The full configuration as YAML, each key with its unit; parses back to the same values.
[[nodiscard]] std::string formatPerceptionConfig(const PerceptionConfig& config);

}  // namespace intentguide::perception
