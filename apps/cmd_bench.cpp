// `intentguide bench`: the command wiring; the measurements are experiments::runBench.
#include <memory>

#include "commands.hpp"
#include "intentguide/experiments/experiments.hpp"

namespace intentguide::apps {

void addBench(CLI::App& app, Registry& registry) {
  auto opt = std::make_shared<experiments::BenchOptions>();
  auto* cmd = app.add_subcommand("bench", "Time the intent engine against LibTorch and the FMA bound (medians, one run)");
  cmd->add_flag("--json", opt->json, "Print one JSON object");
  cmd->add_option("--loop-seconds", opt->loop_seconds, "Length of each device-loop run (s)")
      ->check(CLI::Range(0.5, 600.0))
      ->capture_default_str();
  cmd->add_option("--reps", opt->reps, "Timed repetitions per figure")->check(CLI::Range(5, 100000))->capture_default_str();
  registry["bench"] = [opt] { return experiments::runBench(*opt); };
}

}  // namespace intentguide::apps
