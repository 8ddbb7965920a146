// `intentguide experiment NAME`: the command wiring; the experiments are libs/experiments.
#include <memory>

#include "commands.hpp"
#include "intentguide/experiments/experiments.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/session/parameters.hpp"
#include "intentguide/sim/scenes.hpp"

namespace intentguide::apps {

using experiments::ExperimentOptions;

void addExperiment(CLI::App& app, Registry& registry) {
  auto opt = std::make_shared<ExperimentOptions>();
  auto* cmd = app.add_subcommand(
      "experiment",
      "Run a thesis experiment on the simulator and write a report: completion-time (guidance vs none), "
      "guidance-families (the predictor with and without guidance on every operator family), "
      "objects (3, 4, 7 objects), moving (moving objects, changes of mind), windows (window lengths 20..120, trains one "
      "model each), generalization (leave one operator family out, every method)");
  cmd->add_option("name", opt->name, "Experiment")
      ->required()
      ->check(CLI::IsMember({"completion-time", "guidance-families", "objects", "moving", "windows", "generalization"}));
  cmd->add_option("--out", opt->out, "Output directory")->required();
  cmd->add_option("--seed", opt->seed, "Seed")->capture_default_str();
  cmd->add_option("--trials", opt->trials, "Trials per operator (and scene)")->check(CLI::Range(2, 10000))->capture_default_str();
  cmd->add_option("--scene", opt->scene, "Scene")->check(CLI::IsMember(sim::sceneNames()))->capture_default_str();
  cmd->add_option("--method", opt->method, "Predictor driving the guidance")
      ->check(CLI::IsMember([] {
        std::vector<std::string> v{"auto"};
        for (const auto& m : intent::methodNames()) v.push_back(m);
        return v;
      }()))
      ->capture_default_str();
  cmd->add_option("--model", opt->model,
                  "Model file of method lstm (an intent model) or trajectron (train --trajectron); default: the shipped one");
  cmd->add_option("--gain", opt->gain, "Guidance gain")->check(CLI::Range(0.0, 3.0))->capture_default_str();
  cmd->add_option("--field", opt->field, "Attractive field: potential (straight) or harmonic (around the other objects)")
      ->check(CLI::IsMember({"potential", "harmonic"}))
      ->capture_default_str();
  cmd->add_option("--windows", opt->windows, "windows: window lengths (samples at 100 Hz), comma separated")
      ->delimiter(',')
      ->check(CLI::Range(20, 120))
      ->capture_default_str();
  cmd->add_option("--train-trials", opt->train_trials,
                  "windows: simulated training trials per scene and operator; generalization --train-lstm: LSTM training trials "
                  "per family")
      ->check(CLI::Range(4, 10000))
      ->capture_default_str();
  cmd->add_flag("--train-lstm", opt->train_lstm,
                "generalization: also train the LSTM per fold on the other families (independent sigmoids and softmax across "
                "the candidates; --epochs each; needs LibTorch)");
  cmd->add_option("--hold-out", opt->hold_out,
                  "generalization: the families to hold out, one fold each, comma separated (default: every family; the "
                  "others still train and select each fold)")
      ->delimiter(',');
  cmd->add_flag("--no-shipped-lstm", opt->skip_shipped_lstm,
                "generalization: leave out the shipped LSTM's rows (lstm, lstm+filter; about 3/4 of the run's time)");
  cmd->add_option("--threads", opt->threads,
                  "generalization, guidance-families: threads scoring the trials (0: every hardware thread; the report does not "
                  "depend on it)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  cmd->add_option("--recordings", opt->recordings,
                  "guidance-families: your trial files or directories, replayed with guidance instead of the families "
                  "(--trials, --seed unused)");
  cmd->add_option("--yield", opt->yield_s,
                  "guidance-families: s, how fast the yielding operator takes over where the force moved the hand")
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  cmd->add_option("--epochs", opt->epochs, "windows, generalization --train-lstm: maximum epochs per model")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_flag("--reuse", opt->reuse, "windows: load OUT/model_wW.igm when present instead of training (with --force)");
  cmd->add_flag("--force", opt->force, "Replace an existing report");
  auto config = std::make_shared<std::string>();
  cmd->add_option("--config", *config,
                  "completion-time, guidance-families, objects, moving: session YAML (config/intentguide.yaml) whose intent "
                  "parameters the methods run with (completion-time: and its shared control, but --gain and --field; "
                  "guidance-families: and its shared control, but --gain)");
  registry["experiment"] = [opt, config] {
    if (!config->empty()) {
      const session::SessionConfig sc = session::loadSessionConfig(*config);
      opt->intent = sc.runtime.intent;
      opt->control = sc.runtime.control;
    }
    if (opt->name == "completion-time") return experiments::runCompletionTime(*opt);
    if (opt->name == "guidance-families") return experiments::runGuidedFamilies(*opt);
    if (opt->name == "windows") return experiments::runWindowExperiment(*opt);
    if (opt->name == "generalization") return experiments::runGeneralization(*opt);
    return experiments::runIntentSuites(*opt);
  };
}

}  // namespace intentguide::apps
