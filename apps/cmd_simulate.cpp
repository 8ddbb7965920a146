#include <fmt/format.h>

#include <memory>

#include "commands.hpp"
#include "intentguide/sim/batch.hpp"
#include "intentguide/sim/scenes.hpp"

namespace intentguide::apps {

void addSimulate(CLI::App& app, Registry& registry) {
  auto opt = std::make_shared<sim::BatchOptions>();
  auto* cmd = app.add_subcommand("simulate", "Simulate teleoperation trials and write trial CSV files");
  cmd->add_option("--scene", opt->scene, "Scene")->check(CLI::IsMember(sim::sceneNames()))->capture_default_str();
  cmd->add_option("--operator", opt->operator_profile, "Operator profile")
      ->check(CLI::IsMember(sim::operatorNames()))
      ->capture_default_str();
  cmd->add_option("--trials", opt->trials, "Number of trials")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Batch seed (same seed, same files)")->capture_default_str();
  cmd->add_option("--objects", opt->random_objects, "Objects per scene for --scene random")
      ->check(CLI::Range(1, 12))
      ->capture_default_str();
  cmd->add_option("--out", opt->out_dir, "Output directory")->required();
  cmd->add_flag("--force", opt->force, "Replace trial files already in the output directory");
  cmd->add_option("--threads", opt->threads, "Worker threads")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--robot-rate", opt->config.robot_rate, "Robot control rate (Hz): 125 CB3, 500 e-series")
      ->check(CLI::Range(10.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--timeout", opt->config.timeout, "Trial timeout (s)")->check(CLI::Range(1.0, 600.0))->capture_default_str();
  cmd->add_flag("!--no-progress", opt->progress, "Do not draw a progress bar");
  registry["simulate"] = [opt] {
    const auto summaries = sim::runBatch(*opt);
    int reached = 0;
    double total = 0.0;
    for (const auto& s : summaries) {
      reached += s.outcome == sim::TrialOutcome::Reached ? 1 : 0;
      total += s.duration;
    }
    fmt::print("wrote {} trials to {} ({} reached the goal, mean duration {:.2f} s)\n", summaries.size(), opt->out_dir, reached,
               total / static_cast<double>(summaries.size()));
    return 0;
  };
}

}  // namespace intentguide::apps
