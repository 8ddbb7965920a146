#include <fmt/format.h>

#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/experiments/trial_inputs.hpp"
#include "intentguide/training/dataset.hpp"
#ifdef INTENTGUIDE_HAVE_TORCH
#include "intentguide/training/trainer.hpp"
#endif

namespace intentguide::apps {

void addTrain(CLI::App& app, Registry& registry) {
  struct Options {
    std::vector<std::string> data;
    std::string out, mode{"ee_axis"}, objective{"independent"};
    bool force{false}, streaming{false}, trajectron{false};
    training::DatasetConfig dataset;
#ifdef INTENTGUIDE_HAVE_TORCH
    training::TrainConfig train;
#endif
    int epochs{40};
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("train", "Train the intent LSTM on trial files (LibTorch) and write a model file");
  cmd->add_option("--data", opt->data, "Trial files or directories")->required();
  cmd->add_option("--out", opt->out, "Output model file")->required();
  cmd->add_option("--window", opt->dataset.window, "Window (samples at 100 Hz)")
      ->check(CLI::Range(20, 120))
      ->capture_default_str();
  cmd->add_option("--stride", opt->dataset.stride, "Samples between training windows")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--feature-mode", opt->mode, "Direction feature")
      ->check(CLI::IsMember({"ee_axis", "heading"}))
      ->capture_default_str();
  cmd->add_option("--objective", opt->objective,
                  "independent: a sigmoid per object (the thesis); softmax: one logit per object, cross-entropy across the "
                  "candidates of the same instant")
      ->check(CLI::IsMember({"independent", "softmax"}))
      ->capture_default_str();
  cmd->add_option("--seed", opt->dataset.seed, "Seed (split, initialisation, shuffling)")->capture_default_str();
  cmd->add_option("--epochs", opt->epochs, "Maximum epochs")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_flag("--streaming", opt->streaming,
                "Train the streaming variant: whole trials, per-sample labels, truncated BPTT (one engine step per sample "
                "at run time; --window is then the warm-up before the first prediction)");
#ifdef INTENTGUIDE_HAVE_TORCH
  cmd->add_option("--patience", opt->train.patience, "Epochs without validation improvement before stopping")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--learning-rate", opt->train.learning_rate, "Adam learning rate")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();
  cmd->add_option("--tbptt", opt->train.tbptt, "Streaming: samples per truncated-BPTT chunk")
      ->check(CLI::Range(5, 1000))
      ->capture_default_str();
#endif
  cmd->add_flag("--trajectron", opt->trajectron,
                "Train the Robot Trajectron-style baseline instead (where each reach ends, from the hand's last 0.8 s; "
                "every trial, with or without orientation; --window, --stride, --feature-mode, --objective do not apply): "
                "score it with evaluate --trajectron-model");
  cmd->add_flag("--force", opt->force, "Replace an existing model file");
  registry["train"] = [opt]() -> int {
#ifndef INTENTGUIDE_HAVE_TORCH
    throw InputError("", 0, "train", "this build has no LibTorch (configure with -DINTENTGUIDE_WITH_TORCH=ON)", "command");
#else
    opt->dataset.mode = features::featureModeFromString(opt->mode);
    if (!opt->force && std::filesystem::exists(opt->out))
      throw InputError(opt->out, 0, "--out", "exists; refusing to overwrite (use --force)", "option");
    std::vector<Trial> trials = experiments::loadTrialInputs(opt->data, "--data");
    toMetres(trials, 1.0);  // warns of files that are not in metres
    if (opt->trajectron) {
      std::vector<const Trial*> ptrs;
      ptrs.reserve(trials.size());
      for (const auto& t : trials) ptrs.push_back(&t);
      training::TrajectronTrainConfig tc;
      tc.seed = opt->dataset.seed;
      tc.epochs = opt->epochs;
      tc.patience = opt->train.patience;
      tc.learning_rate = opt->train.learning_rate;
      training::TrainReport rep;
      intent::TrajectronModel m;
      try {
        m = training::trainTrajectron(ptrs, {}, tc, &rep);
      } catch (const std::invalid_argument& e) {
        throw InputError("", 0, "--data", e.what(), "option");
      }
      std::string sources;
      for (const auto& d : opt->data) sources += (sources.empty() ? "" : " ") + d;
      m.provenance.emplace_back("data", sources);
      intent::saveTrajectron(opt->out, m, opt->force);
      fmt::print("wrote {}: {} trials, best epoch {}/{} validation NLL {:.4f} ({:.0f} s)\n", opt->out, trials.size(),
                 rep.best_epoch, rep.epochs_run, rep.best_val_loss, rep.seconds);
      return 0;
    }
    if (opt->dataset.mode == features::FeatureMode::EeAxis) {  // the EE-axis model needs orientation
      const auto before = trials.size();
      std::erase_if(trials, [](const Trial& t) { return !t.has_orientation; });
      if (trials.size() < before)
        fmt::print("skipping {} position-only trials (--feature-mode ee_axis needs orientation; heading takes them)\n",
                   before - trials.size());
    }
    opt->train.objective = opt->objective == "softmax" ? training::Objective::Softmax : training::Objective::Independent;
    opt->train.seed = opt->dataset.seed;
    opt->train.epochs = opt->epochs;
    training::TrainReport rep;
    intent::IntentModel m;
    if (opt->streaming) {
      const training::SequenceDataset data = training::buildSequenceDataset(trials, opt->dataset);
      fmt::print("{} trials ({} train / {} validation), {} / {} object sequences ({} training samples), {:.1f}% positive\n",
                 trials.size(), data.train_trials.size(), data.validation_trials.size(), data.train.count(),
                 data.validation.count(), data.train.samples(), 100 * data.positive_fraction);
      m = training::trainStreaming(data, opt->dataset, opt->train, &rep);
    } else {
      const training::Dataset data = training::buildDataset(trials, opt->dataset);
      fmt::print("{} trials ({} train / {} validation), {} / {} windows of {} samples, {:.1f}% positive\n", trials.size(),
                 data.train_trials.size(), data.validation_trials.size(), data.train.count(), data.validation.count(),
                 opt->dataset.window, 100 * data.positive_fraction);
      m = training::train(data, opt->dataset, opt->train, &rep);
    }
    std::string sources;
    for (const auto& d : opt->data) sources += (sources.empty() ? "" : " ") + d;
    m.provenance.emplace_back("data", sources);
    intent::saveModel(opt->out, m, opt->force);
    fmt::print("wrote {}: best epoch {}/{} val loss {:.4f} val accuracy {:.2f}% ({:.0f} s)\n", opt->out, rep.best_epoch,
               rep.epochs_run, rep.best_val_loss, 100 * rep.best_val_accuracy, rep.seconds);
    return 0;
#endif
  };
}

}  // namespace intentguide::apps
