#include <fmt/format.h>

#include <chrono>
#include <memory>

#include "commands.hpp"
#include "intentguide/sim/batch.hpp"

namespace intentguide::apps {

struct DemoOptions {
  std::string out{"intentguide-demo"};
  std::uint64_t seed{7};
  int trials{6};
};

void addDemo(CLI::App& app, Registry& registry) {
  auto opt = std::make_shared<DemoOptions>();
  auto* cmd = app.add_subcommand("demo", "Short simulated teleoperation run with a summary");
  cmd->add_option("--out", opt->out, "Output directory (its trial files are replaced)")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Seed")->capture_default_str();
  cmd->add_option("--trials", opt->trials, "Trials per operator profile")->check(CLI::Range(1, 1000))->capture_default_str();
  registry["demo"] = [opt] {
    fmt::print("intentguide demo: a simulated UR5 teleoperated through a haptic handle by simulated operators\n\n");
    fmt::print("{:<10} {:<8} {:>7} {:>9} {:>10} {:>9} {:>11} {:>12}\n", "scene", "operator", "trials", "reached", "time [s]",
               "path [m]", "corrections", "goal changes");
    for (const std::string scene : {"training", "objects7", "dynamic"})
      for (const std::string profile : {"expert", "novice"}) {
        sim::BatchOptions b;
        b.scene = scene;
        b.operator_profile = profile;
        b.trials = opt->trials;
        b.seed = opt->seed;
        b.out_dir = fmt::format("{}/{}_{}", opt->out, scene, profile);
        b.force = true;  // the demo folder is the demo's own
        b.threads = 2;
        b.progress = false;
        const auto t0 = std::chrono::steady_clock::now();
        const auto s = sim::runBatch(b);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        int reached = 0, corr = 0, changes = 0;
        double time = 0, path = 0;
        for (const auto& x : s) {
          reached += x.outcome == sim::TrialOutcome::Reached;
          time += x.duration;
          path += x.path_length;
          corr += x.corrections;
          changes += x.goal_changes;
        }
        const double n = static_cast<double>(s.size());
        fmt::print("{:<10} {:<8} {:>7} {:>9} {:>10.2f} {:>9.3f} {:>11.1f} {:>12}   ({:.1f} s wall)\n", scene, profile, s.size(),
                   reached, time / n, path / n, corr / n, changes, wall);
      }
    fmt::print("\ntrial files (the trial contract, 125 Hz): {}/<scene>_<operator>/trial_NNN.csv\n", opt->out);
    return 0;
  };
}

}  // namespace intentguide::apps
