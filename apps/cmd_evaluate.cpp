#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/core/file_io.hpp"
#include "intentguide/core/progress.hpp"
#include "intentguide/experiments/score_json.hpp"
#include "intentguide/experiments/trial_inputs.hpp"
#include "intentguide/intent/evaluation.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/intent/trajectron.hpp"
#include "intentguide/session/parameters.hpp"

namespace intentguide::apps {
namespace fs = std::filesystem;

void moveToToolPoint(Trial& trial, double tcp_offset, const Eigen::Vector3d& config_tcp, const std::string& config_file) {
  if (!config_tcp.isZero(0.0) && tcp_offset != 0.0)
    throw InputError(config_file, 0, "tcp_m", "is set and so is --tcp-offset: give the tool point once", "key");
  offsetAlongToolAxis(trial, tcp_offset, "--tcp-offset");
  offsetInToolFrame(trial, config_tcp, "tcp_m (" + config_file + ")");
}

void toMetres(std::vector<Trial>& trials, double position_scale) {
  std::size_t odd = 0;
  std::string first;
  for (auto& t : trials) {
    scalePositions(t, position_scale, "--position-scale");
    if (std::string w = positionUnitsWarning(t); !w.empty() && odd++ == 0) first = std::move(w);
  }
  if (odd > 0) fmt::print(stderr, "warning: {} of {} trial files: {}\n", odd, trials.size(), first);
}

void addResampleOption(CLI::App* cmd, std::string& mode) {
  cmd->add_option("--resample", mode,
                  "How rows are put on the 100 Hz grid: linear (between the rows around each point: reads up to one row "
                  "ahead) or hold (the last row at or before it: causal, as the runtime reads a slower sensor)")
      ->check(CLI::IsMember({"linear", "hold"}))
      ->capture_default_str();
}

void addEvaluate(CLI::App& app, Registry& registry) {
  struct Options {
    std::vector<std::string> trials;
    std::vector<std::string> methods{"all"};
    std::string model, trajectron_model;
    std::string session_config;
    std::string per_trial;
    std::string resample{"linear"};
    bool json{false}, force{false};
    double tcp_offset{0.0};
    double position_scale{1.0};
    intent::EvaluationConfig config;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "evaluate", "Score intent methods causally on trial files (TPR, earliness, switches, TPR over normalised time)");
  cmd->add_option("--trials", opt->trials, "Trial files or directories")->required();
  cmd->add_option("--method", opt->methods, "Methods to score, space- or comma-separated (as plot's), or all")
      ->delimiter(',')
      ->check(CLI::IsMember(withAll(intent::methodNames())))
      ->capture_default_str();
  cmd->add_option("--model", opt->model, "Intent model file (lstm)");
  cmd->add_option("--trajectron-model", opt->trajectron_model,
                  "Model of the Robot Trajectron-style baseline `trajectron` (intentguide train --trajectron; default: the "
                  "shipped one); scores it even where --method does not name it");
  cmd->add_option("--window", opt->config.window, "Window (samples): rows are scored from the first full window")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--hysteresis", opt->config.estimate.hysteresis, "Goal switch margin (default: the runtime's)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  auto* hysteresis = cmd->get_option("--hysteresis");
  cmd->add_option("--config", opt->session_config,
                  "Session YAML (config/intentguide.yaml): fusion's and fusion-lstm's parameters and the goal estimator as the "
                  "runtime runs them")
      ->excludes(hysteresis);
  cmd->add_option(
         "--tcp-offset", opt->tcp_offset,
         "m: score the point this far along the EE's tool axis (+z) from the recorded EE position, the same for every "
         "method (a flange logged instead of the fingertips: the fingertips' distance from it); needs orientation. --config's "
         "tcp_m does the same for any point of the EE frame")
      ->check(CLI::Range(-1.0, 1.0));
  cmd->add_option("--position-scale", opt->position_scale,
                  "multiply every position by this first: files in millimetres 0.001, centimetres 0.01 (trial files are in "
                  "metres)")
      ->check(CLI::Range(1e-6, 1e6))
      ->capture_default_str();
  addResampleOption(cmd, opt->resample);
  cmd->add_flag("--json", opt->json, "Print one JSON object");
  cmd->add_option("--per-trial", opt->per_trial,
                  "Also write one CSV row per method and trial (TPR, earliness, switches, changes followed) to this file");
  cmd->add_flag("--force", opt->force, "Replace an existing --per-trial file");
  registry["evaluate"] = [opt] {
    opt->config.resample = resampleMode(opt->resample);
    runtime::IntentSettings intent_settings;
    Eigen::Vector3d tcp = Eigen::Vector3d::Zero();  // the config's tool point, as the runtime reads it
    if (!opt->session_config.empty()) {
      const session::SessionConfig sc = session::loadSessionConfig(opt->session_config);
      intent_settings = sc.runtime.intent;
      opt->config.estimate = sc.runtime.control.estimate;
      tcp = sc.runtime.control.tcp;
    }
    std::vector<Trial> trials = experiments::loadTrialInputs(opt->trials, "--trials");
    toMetres(trials, opt->position_scale);
    for (auto& t : trials) moveToToolPoint(t, opt->tcp_offset, tcp, opt->session_config);
    const auto chosen = [&](const std::string& name) {
      return std::find(opt->methods.begin(), opt->methods.end(), name) != opt->methods.end();
    };
    if (!opt->trajectron_model.empty() && !chosen("trajectron")) opt->methods.emplace_back("trajectron");
    const bool all = chosen("all");
    int max_objects = 1;
    for (const auto& t : trials) max_objects = std::max(max_objects, t.num_objects);
    // The LSTM methods: --model for every trial, else the shipped model for each trial's input
    // (the EE-axis model with orientation, the heading model without).
    std::vector<intent::IntentModel> models;  // [0] with orientation (or --model), [1] without
    intent::MethodOptions mo;
    mo.max_objects = max_objects;
    mo.fusion = intent_settings.fusion;
    mo.fusion_lstm = intent_settings.fusion_lstm;
    bool any_oriented = false, any_position_only = false;
    for (const auto& t : trials) (t.has_orientation ? any_oriented : any_position_only) = true;
    if (all || std::any_of(opt->methods.begin(), opt->methods.end(), intent::methodNeedsModel)) {
      if (!opt->model.empty()) {
        models.push_back(intent::loadModel(opt->model));
        if (models[0].feature_mode == features::FeatureMode::EeAxis && any_position_only)
          throw InputError(opt->model, 0, "--model",
                           "model uses the EE-axis feature but some trials have no orientation (use a heading model)", "option");
      } else {
        models.push_back(intent::loadModel(intent::shippedModel(any_oriented)));
        if (any_oriented && any_position_only) models.push_back(intent::loadModel(intent::shippedModel(false)));
        if (models.size() == 2 && models[0].window != models[1].window)
          throw InputError(intent::shippedModel(false), 0, "--model",
                           fmt::format("the shipped models' windows differ ({} and {} samples): pass --model", models[0].window,
                                       models[1].window),
                           "option");
      }
      opt->config.window = models[0].window;
    }
    std::optional<intent::TrajectronModel> trajectron;
    if (all || chosen("trajectron")) {
      trajectron =
          intent::loadTrajectron(opt->trajectron_model.empty() ? intent::shippedTrajectronModel() : opt->trajectron_model);
      mo.trajectron = &*trajectron;
    }
    // Each method: one predictor per input kind (a second one only for an LSTM method on a mix).
    struct Method {
      std::unique_ptr<intent::Predictor> oriented, position_only;
    };
    std::vector<Method> methods;
    for (const auto& name : intent::methodNames()) {
      if (!all && !chosen(name)) continue;
      Method m{nullptr, nullptr};
      mo.model = models.empty() ? nullptr : &models[0];
      m.oriented = intent::makeMethod(name, mo);
      if (models.size() == 2 && intent::methodNeedsModel(name)) {
        mo.model = &models[1];
        m.position_only = intent::makeMethod(name, mo);
      }
      methods.push_back(std::move(m));
    }
    if (!opt->per_trial.empty()) {  // before the work, not after
      const fs::path parent = fs::path(opt->per_trial).parent_path();
      if (fs::is_directory(opt->per_trial))
        throw InputError(opt->per_trial, 0, "--per-trial", "is a directory, not a file", "option");
      if (!opt->force && fs::exists(opt->per_trial))
        throw InputError(opt->per_trial, 0, "--per-trial", "exists; pass --force to replace it", "option");
      if (!parent.empty() && !fs::is_directory(parent))
        throw InputError(opt->per_trial, 0, "--per-trial", fmt::format("no directory '{}'", parent.string()), "option");
    }
    std::vector<intent::MethodScore> scores;
    std::string tenths;  // the second table, one row per method
    nlohmann::ordered_json out;
    out["resample"] = opt->resample;
    out["results"] = nlohmann::ordered_json::array();
    if (!opt->json)
      fmt::print(
          "{} trials, window {} at {:g} Hz ({}), goal estimator cap {:g} hysteresis {:g}\n{:<12} {:>6} {:>10} {:>9} {:>13} "
          "{:>9} {:>8} {:>9} {:>11}\n",
          trials.size(), opt->config.window, opt->config.rate, opt->resample, opt->config.estimate.cap,
          opt->config.estimate.hysteresis, "method", "trials", "TPR pooled", "TPR mean", "earliness [s]", "switches", "steady",
          "followed", "latency [s]");
    for (auto& m : methods) {
      std::vector<intent::TrialScore> per_trial;
      per_trial.reserve(trials.size());
      for (const auto& t : trials)
        per_trial.push_back(
            intent::evaluateTrial(!t.has_orientation && m.position_only ? *m.position_only : *m.oriented, t, opt->config));
      const intent::MethodScore s = intent::poolScores(m.oriented->name(), std::move(per_trial));
      const double steady_rate = experiments::steadySwitches(s);
      if (opt->json) {
        out["results"].push_back(experiments::scoreJson(s));
      } else {
        fmt::print("{:<12} {:>6} {:>9.2f}% {:>8.2f}% {:>13.2f} {:>9.2f} {:>8.2f} {:>9} {:>11}\n", s.method, s.trials,
                   100 * s.tpr_pooled, 100 * s.tpr_mean, s.earliness_s, s.switches_per_trial, steady_rate,
                   fmt::format("{}/{}", s.goal_changes_followed, s.goal_changes),
                   s.goal_changes_followed ? fmt::format("{:.2f}", s.switch_latency_median_s) : "-");
      }
      tenths += fmt::format("{:<12}", s.method);
      for (const double v : s.tpr_by_span) tenths += fmt::format(" {:>5.1f}", 100 * v);
      tenths += '\n';
      scores.push_back(s);
    }
    if (!opt->json && !tenths.empty()) {
      fmt::print("\nTPR [%] by tenth of each trial's time from its first scored row\n{:<12}", "method");
      for (std::size_t b = 0; b < intent::kTimeSpans; ++b) fmt::print(" {:>5}", fmt::format("{}", b + 1));
      fmt::print("\n{}", tenths);
    }
    // Fusion (the shipped method) against each other one, paired over the same trials.
    const auto fusion = std::find_if(scores.begin(), scores.end(), [](const auto& s) { return s.method == "fusion"; });
    if (fusion != scores.end() && scores.size() > 1) {
      nlohmann::ordered_json diffs = nlohmann::ordered_json::object();
      if (!opt->json)
        fmt::print("\nfusion − method, pooled TPR [points], 95 % interval of a paired bootstrap over the trials (2000 draws)\n");
      for (const auto& s : scores) {
        if (&s == &*fusion) continue;
        const Interval d = intent::pairedBootstrap(*fusion, s);
        diffs[s.method] = {{"diff", d.value}, {"ci95", {d.lo, d.hi}}};
        if (!opt->json)
          fmt::print("{:<12} {:>+6.1f} [{:+.1f}, {:+.1f}]{}\n", s.method, 100 * d.value, 100 * d.lo, 100 * d.hi,
                     d.sign() > 0   ? "  fusion ahead"
                     : d.sign() < 0 ? "  fusion behind"
                                    : "");
      }
      out["fusion_minus"] = diffs;
    }
    if (!opt->per_trial.empty()) writeFileAtomically(opt->per_trial, experiments::perTrialCsv(scores), opt->force);
    if (opt->json) fmt::print("{}\n", out.dump());
    return 0;
  };
}

}  // namespace intentguide::apps
