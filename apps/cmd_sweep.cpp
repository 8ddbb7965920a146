#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/experiments/sweep.hpp"
#include "intentguide/experiments/trial_inputs.hpp"

namespace intentguide::apps {

void addSweep(CLI::App& app, Registry& registry) {
  struct Options {
    std::vector<std::string> data, tests;
    std::string mode{"ee_axis"};
    experiments::SweepOptions sweep;
  };
  auto opt = std::make_shared<Options>();
  opt->sweep.dataset.stride = 4;
  auto* cmd = app.add_subcommand("sweep", "Train and evaluate one intent model per window length (thesis Tables 5.2-5.5)");
  cmd->add_option("--window", opt->sweep.windows, "Window lengths (samples at 100 Hz), comma separated")
      ->delimiter(',')
      ->check(CLI::Range(20, 120))
      ->capture_default_str();
  cmd->add_option("--data", opt->data, "Training trial files or directories")->required();
  cmd->add_option("--test", opt->tests, "Held-out suites: DIR or NAME=DIR (repeatable)")->required();
  cmd->add_option("--out", opt->sweep.out, "Report folder (models, summary.json, summary.md, SVG)")->required();
  cmd->add_option("--epochs", opt->sweep.epochs, "Maximum epochs per model")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--stride", opt->sweep.dataset.stride, "Samples between training windows")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--feature-mode", opt->mode, "Direction feature")
      ->check(CLI::IsMember({"ee_axis", "heading"}))
      ->capture_default_str();
  cmd->add_option("--seed", opt->sweep.dataset.seed, "Seed (split, initialisation, shuffling)")->capture_default_str();
  cmd->add_flag("--reuse", opt->sweep.reuse, "Load OUT/model_wW.igm when present instead of training (re-score)");
  cmd->add_flag("--force", opt->sweep.force, "Replace an existing report");
  registry["sweep"] = [opt] {
    experiments::SweepOptions s = opt->sweep;
    s.dataset.mode = features::featureModeFromString(opt->mode);
    s.train = experiments::loadTrialInputs(opt->data, "--data");
    toMetres(s.train, 1.0);  // warns of files that are not in metres
    for (const auto& d : opt->data) s.data_note += (s.data_note.empty() ? "" : " ") + d;
    for (const auto& t : opt->tests) {
      const auto eq = t.find('=');
      const std::string dir = eq == std::string::npos ? t : t.substr(eq + 1);
      std::string name = eq == std::string::npos ? std::filesystem::path(dir).filename().string() : t.substr(0, eq);
      if (name.empty()) name = dir;
      s.suites.emplace_back(name, experiments::loadTrialInputs({dir}, "--test"));
      toMetres(s.suites.back().second, 1.0);
    }
    return experiments::runSweep(s);
  };
}

}  // namespace intentguide::apps
