// `intentguide demo`: the command wiring; the demo itself is experiments::runDemo.
#include <memory>

#include "commands.hpp"
#include "intentguide/experiments/experiments.hpp"

namespace intentguide::apps {

void addDemo(CLI::App& app, Registry& registry) {
  auto opt = std::make_shared<experiments::DemoOptions>();
  auto* cmd = app.add_subcommand("demo", "Simulated teleoperation, every intent method scored, figures and a report");
  cmd->add_option("--out", opt->out, "Output directory (the demo's own files in it are replaced)")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Seed of the evaluation trials")->capture_default_str();
  cmd->add_option("--trials", opt->trials, "Trials per scene and operator")->check(CLI::Range(1, 1000))->capture_default_str();
  registry["demo"] = [opt] { return experiments::runDemo(*opt); };
}

}  // namespace intentguide::apps
