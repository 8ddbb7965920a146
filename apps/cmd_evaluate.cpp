#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/core/progress.hpp"
#include "intentguide/intent/evaluation.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "shipped_models.hpp"
#include "trial_inputs.hpp"

namespace intentguide::apps {
namespace fs = std::filesystem;

void addEvaluate(CLI::App& app, Registry& registry) {
  struct Options {
    std::vector<std::string> trials;
    std::string method{"all"};
    std::string model;
    bool json{false};
    intent::EvaluationConfig config;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("evaluate", "Score intent methods causally on trial files (TPR, earliness, switches)");
  cmd->add_option("--trials", opt->trials, "Trial files or directories")->required();
  cmd->add_option("--method", opt->method, "Method")
      ->check(CLI::IsMember({"all", "lstm", "bayes", "hmm", "closing", "nearest"}))
      ->capture_default_str();
  cmd->add_option("--model", opt->model, "Intent model file (lstm)");
  cmd->add_option("--window", opt->config.window, "Window (samples): rows are scored from the first full window")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--hysteresis", opt->config.estimate.hysteresis, "Goal switch margin")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_flag("--json", opt->json, "Print one JSON object");
  registry["evaluate"] = [opt] {
    const std::vector<Trial> trials = loadTrialInputs(opt->trials, "--trials");
    std::vector<std::unique_ptr<intent::Predictor>> methods;
    const bool all = opt->method == "all";
    if (all || opt->method == "lstm") {
      bool orientation = true;
      for (const auto& t : trials) orientation = orientation && t.has_orientation;
      const std::string model = opt->model.empty() ? shippedModel(orientation) : opt->model;
      intent::IntentModel m = intent::loadModel(model);
      if (m.feature_mode == features::FeatureMode::EeAxis && !orientation)
        throw InputError(model, 0, "--model",
                         "model uses the EE-axis feature but some trials have no orientation (use a heading model)", "option");
      int max_objects = 1;
      for (const auto& t : trials) max_objects = std::max(max_objects, t.num_objects);
      opt->config.window = m.window;
      methods.push_back(std::make_unique<intent::LstmPredictor>(std::move(m), max_objects));
    }
    if (all || opt->method == "bayes") methods.push_back(intent::makeBayes());
    if (all || opt->method == "hmm") methods.push_back(intent::makeHmm());
    if (all || opt->method == "closing") methods.push_back(intent::makeClosing());
    if (all || opt->method == "nearest") methods.push_back(intent::makeNearest());
    nlohmann::ordered_json out;
    out["results"] = nlohmann::ordered_json::array();
    if (!opt->json)
      fmt::print("{} trials, window {} at {:g} Hz\n{:<10} {:>8} {:>10} {:>9} {:>13} {:>10}\n", trials.size(), opt->config.window,
                 opt->config.rate, "method", "trials", "TPR pooled", "TPR mean", "earliness [s]", "switches");
    for (auto& m : methods) {
      const intent::MethodScore s = intent::evaluateMethod(*m, trials, opt->config);
      if (opt->json) {
        out["results"].push_back({{"method", s.method},
                                  {"trials", s.trials},
                                  {"tpr_pooled", s.tpr_pooled},
                                  {"tpr_mean", s.tpr_mean},
                                  {"earliness_s", s.earliness_s},
                                  {"switches_per_trial", s.switches_per_trial}});
      } else {
        fmt::print("{:<10} {:>8} {:>9.2f}% {:>8.2f}% {:>13.2f} {:>10.2f}\n", s.method, s.trials, 100 * s.tpr_pooled,
                   100 * s.tpr_mean, s.earliness_s, s.switches_per_trial);
      }
    }
    if (opt->json) fmt::print("{}\n", out.dump());
    return 0;
  };
}

}  // namespace intentguide::apps
