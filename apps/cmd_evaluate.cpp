#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/core/progress.hpp"
#include "intentguide/intent/evaluation.hpp"

namespace intentguide::apps {
namespace fs = std::filesystem;

namespace {

std::vector<Trial> loadTrials(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    if (fs::is_directory(in)) {
      std::vector<std::string> here;
      for (const auto& e : fs::directory_iterator(in))
        if (e.is_regular_file() && e.path().extension() == ".csv") here.push_back(e.path().string());
      std::sort(here.begin(), here.end());
      if (here.empty()) throw InputError(in, 0, "--trials", "directory holds no .csv trial files", "option");
      files.insert(files.end(), here.begin(), here.end());
    } else {
      files.push_back(in);
    }
  }
  std::vector<Trial> trials;
  for (const auto& f : files) trials.push_back(readTrialCsv(f));
  return trials;
}

}  // namespace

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
  cmd->add_option("--hysteresis", opt->config.estimate.hysteresis, "Goal switch margin")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_flag("--json", opt->json, "Print one JSON object");
  registry["evaluate"] = [opt] {
    const std::vector<Trial> trials = loadTrials(opt->trials);
    std::vector<std::unique_ptr<intent::Predictor>> methods;
    const bool all = opt->method == "all";
    if (opt->method == "lstm" || (!opt->model.empty() && all))
      throw InputError(opt->model, 0, "--method", "the LSTM predictor needs a trained model; training is not in this build yet", "option");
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
        fmt::print("{:<10} {:>8} {:>9.2f}% {:>8.2f}% {:>13.2f} {:>10.2f}\n", s.method, s.trials, 100 * s.tpr_pooled, 100 * s.tpr_mean,
                   s.earliness_s, s.switches_per_trial);
      }
    }
    if (opt->json) fmt::print("{}\n", out.dump());
    return 0;
  };
}

}  // namespace intentguide::apps
