#pragma once
// Batches of simulated trials written as trial files: what `intentguide simulate` does.
#include <cstdint>
#include <string>
#include <vector>

#include "intentguide/sim/trial_runner.hpp"

namespace intentguide::sim {

struct BatchOptions {
  std::string scene{"training"};
  std::string operator_profile{"expert"};
  int trials{26};
  std::uint64_t seed{1};
  int random_objects{4};  ///< objects per scene for scene "random"
  std::string out_dir;    ///< empty: do not write files
  bool force{false};      ///< replace trials already in out_dir
  bool progress{true};    ///< progress bar on a terminal
  int threads{1};         ///< worker threads (results do not depend on it)
  SimConfig config{};
};

/// One line of the batch manifest (DIR/manifest.jsonl).
struct TrialSummary {
  std::string file;  ///< file name inside out_dir
  int index{0};
  std::uint64_t seed{0};
  int initial_goal{-1}, final_goal{-1};
  TrialOutcome outcome{TrialOutcome::Timeout};
  double duration{0.0}, path_length{0.0};
  int goal_changes{0}, corrections{0}, ik_failures{0}, rows{0};
};

/// Seed of trial `index` in a batch seeded `batch_seed`.
[[nodiscard]] std::uint64_t trialSeed(std::uint64_t batch_seed, int index) noexcept;

/// Runs the batch; writes trial_NNN.csv and manifest.jsonl to out_dir when given. Refuses
/// (InputError naming the directory) when out_dir already holds trials, unless force.
/// `keep` receives the full trials when non-null.
std::vector<TrialSummary> runBatch(const BatchOptions& options, std::vector<TrialResult>* keep = nullptr);

}  // namespace intentguide::sim
