#pragma once
#include <cstdint>
#include <string>

namespace intentguide::apps {

struct ExperimentOptions {
  std::string name, out, method{"auto"}, model, scene{"training"};
  std::uint64_t seed{1};
  int trials{20};
  double gain{1.0};
  std::string field{"potential"};
  bool force{false};
  bool progress{true};
  bool print{true};
};

/// Completion time with and without guidance for expert and novice operators (thesis
/// Table 5.7): writes OUT/summary.json ({"completion_time_s": {"<operator>": {"guidance",
/// "no_guidance", "guidance_sd", "no_guidance_sd", "trials"}}}), summary.md and an SVG.
int runCompletionTime(const ExperimentOptions& options);

}  // namespace intentguide::apps
