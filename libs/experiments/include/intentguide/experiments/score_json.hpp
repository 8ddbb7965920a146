#pragma once
// One method's score as JSON, the same keys in every report (evaluate --json, the demo, the
// experiments, the sweep): method, trials, tpr_pooled, tpr_mean, earliness_s,
// switches_per_trial, switches_per_steady_trial (trials without a change of mind),
// goal_changes, goal_changes_followed, follow_latency_median_s.
#include <nlohmann/json.hpp>

#include "intentguide/intent/evaluation.hpp"

namespace intentguide::experiments {

/// Switches per trial over the trials without a change of mind (0 when there are none).
[[nodiscard]] inline double steadySwitches(const intent::MethodScore& s) {
  int steady = 0, switches = 0;
  for (const auto& t : s.per_trial)
    if (t.goal_changes == 0) ++steady, switches += t.switches;
  return steady ? static_cast<double>(switches) / steady : 0.0;
}

[[nodiscard]] inline nlohmann::ordered_json scoreJson(const intent::MethodScore& s) {
  return {{"method", s.method},
          {"trials", s.trials},
          {"tpr_pooled", s.tpr_pooled},
          {"tpr_mean", s.tpr_mean},
          {"earliness_s", s.earliness_s},
          {"switches_per_trial", s.switches_per_trial},
          {"switches_per_steady_trial", steadySwitches(s)},
          {"goal_changes", s.goal_changes},
          {"goal_changes_followed", s.goal_changes_followed},
          {"follow_latency_median_s", s.switch_latency_median_s}};
}

}  // namespace intentguide::experiments
