#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/sim/batch.hpp"
#include "intentguide/sim/families.hpp"
#include "intentguide/sim/scenes.hpp"

namespace intentguide::apps {

void addSimulate(CLI::App& app, Registry& registry) {
  auto opt = std::make_shared<sim::BatchOptions>();
  auto family = std::make_shared<std::string>();
  auto family_objects = std::make_shared<std::vector<int>>(std::vector<int>{3, 7});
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
  cmd->add_option("--robot-rate", opt->config.session.robot_rate, "Robot control rate (Hz): 125 CB3, 500 e-series")
      ->check(CLI::Range(10.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--timeout", opt->config.timeout, "Trial timeout (s)")->check(CLI::Range(1.0, 600.0))->capture_default_str();
  cmd->add_flag("!--no-progress", opt->progress, "Do not draw a progress bar");
  cmd->add_option("--family", *family,
                  "Instead of the UR5 simulator: an operator family of sim/families.hpp (minjerk, ofc, viapoint, hesitant, "
                  "teleop, joystick) under randomised sensor conditions")
      ->check(CLI::IsMember([] {
        std::vector<std::string> names;
        for (const sim::Family f : sim::allFamilies()) names.emplace_back(sim::toString(f));
        return names;
      }()));
  cmd->add_option("--family-objects", *family_objects, "--family: least and most objects per trial")
      ->expected(2)
      ->check(CLI::Range(2, 16));
  auto family_opts = std::make_shared<sim::FamilyTrialOptions>();
  cmd->add_option("--change-of-mind", family_opts->change_of_mind_probability,
                  "--family: probability that the operator changes goal during a trial")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--moving", family_opts->moving_probability, "--family: probability that the objects move")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  auto* sensor_rate = cmd->add_option("--sensor-rate", family_opts->sensors.rate_hz,
                                      "--family: fixed sensor conditions instead of randomised ones: this sample rate (Hz), "
                                      "--position-noise and --position-only, no other noise, jitter, drops or flicker")
                          ->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--position-noise", family_opts->sensors.position_noise_m, "--sensor-rate: σ of the EE position noise (m)")
      ->check(CLI::Range(0.0, 0.05))
      ->needs(sensor_rate);
  cmd->add_flag("--position-only", family_opts->sensors.position_only, "--sensor-rate: no orientation columns")
      ->needs(sensor_rate);
  registry["simulate"] = [opt, family, family_objects, family_opts, sensor_rate] {
    family_opts->random_sensors = sensor_rate->count() == 0;
    if (!family->empty()) {
      namespace fs = std::filesystem;
      sim::FamilyTrialOptions f = *family_opts;
      f.family = sim::familyFromString(*family);
      f.min_objects = std::min((*family_objects)[0], (*family_objects)[1]);
      f.max_objects = std::max((*family_objects)[0], (*family_objects)[1]);
      const auto trials = sim::generateFamilySuite(f, opt->trials, opt->seed);
      fs::create_directories(opt->out_dir);
      for (std::size_t i = 0; i < trials.size(); ++i)
        writeTrialCsv((fs::path(opt->out_dir) / fmt::format("trial_{:03d}.csv", i)).string(), trials[i], opt->force);
      fmt::print("wrote {} {} trials to {}\n", trials.size(), *family, opt->out_dir);
      return 0;
    }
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
