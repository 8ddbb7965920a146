#pragma once
// Simulated trials for tests, in memory.
#include <cstdint>
#include <vector>

#include "intentguide/sim/batch.hpp"

namespace intentguide::testing_support {

inline std::vector<Trial> simulatedTrials(const char* scene, const char* op, int n, std::uint64_t seed) {
  sim::BatchOptions o;
  o.scene = scene;
  o.operator_profile = op;
  o.trials = n;
  o.seed = seed;
  o.progress = false;
  std::vector<sim::TrialResult> results;
  (void)sim::runBatch(o, &results);
  std::vector<Trial> out;
  for (auto& r : results) out.push_back(std::move(r.trial));
  return out;
}

}  // namespace intentguide::testing_support
