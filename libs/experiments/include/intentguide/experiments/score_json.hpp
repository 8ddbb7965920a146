#pragma once
// One method's score as JSON, the same keys in every report (evaluate --json, the demo, the
// experiments, the sweep): method, trials, tpr_pooled, tpr_mean, earliness_s,
// switches_per_trial, switches_per_steady_trial (trials without a change of mind),
// goal_changes, goal_changes_followed, follow_latency_median_s, tpr_by_tenth_of_time (the TPR
// in each tenth of the trials' time from the first scored row).
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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
          {"follow_latency_median_s", s.switch_latency_median_s},
          {"tpr_by_tenth_of_time", s.tpr_by_span}};
}

/// One CSV row per method and trial (`evaluate --per-trial`): method, trial (its file), rows
/// scored, TPR, earliness_s, settled (right at the end), switches, goal_changes,
/// changes_followed, duration_s. Fields with a comma, a quote or a line break are quoted.
[[nodiscard]] inline std::string perTrialCsv(const std::vector<intent::MethodScore>& scores) {
  const auto field = [](const std::string& v) {
    if (v.find_first_of(",\"\r\n") == std::string::npos) return v;
    std::string q = "\"";
    for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::string out = "method,trial,scored_rows,tpr,earliness_s,settled,switches,goal_changes,changes_followed,duration_s\n";
  for (const auto& s : scores)
    for (const auto& t : s.per_trial)
      out += fmt::format("{},{},{},{:.6f},{:.4f},{},{},{},{},{:.4f}\n", field(s.method), field(t.source), t.scored_rows, t.tpr,
                         t.earliness, t.settled ? 1 : 0, t.switches, t.goal_changes, t.switch_latencies.size(), t.duration);
  return out;
}

}  // namespace intentguide::experiments
