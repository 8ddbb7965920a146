#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/core/trial.hpp"
#include "intentguide/experiments/experiments.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/intent/trajectron.hpp"
#include "intentguide/report/trial_figure.hpp"
#include "intentguide/session/parameters.hpp"

namespace intentguide::apps {

void addPlot(CLI::App& app, Registry& registry) {
  struct Options {
    std::string file, out, model, trajectron_model, session_config, resample{"linear"};
    std::vector<std::string> methods;
    bool force{false};
    double tcp_offset{0.0};
    double position_scale{1.0};
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("plot", "Draw a trial file as an SVG figure (top view, speed, distances, angles)");
  cmd->add_option("file", opt->file, "Trial CSV")->required();
  cmd->add_option("--out", opt->out, "Output SVG (default: the trial's name with .svg)");
  cmd->add_flag("--force", opt->force, "Replace an existing output file");
  cmd->add_option("--method", opt->methods,
                  "Add a panel of p(object) over time per method: fusion, lstm, lstm+filter, fusion-lstm, bayes, javdani, hmm, "
                  "closing, nearest, heading, angle, or all")
      ->delimiter(',')
      ->check(CLI::IsMember(withAll(intent::methodNames())));
  cmd->add_option("--model", opt->model, "Intent model for lstm (default: the shipped one for the trial's input)");
  cmd->add_option("--trajectron-model", opt->trajectron_model,
                  "Model of the Robot Trajectron-style baseline `trajectron` (intentguide train --trajectron; default: the "
                  "shipped one); draws its panel even where --method does not name it");
  cmd->add_option("--config", opt->session_config,
                  "Session YAML (config/intentguide.yaml): fusion's and fusion-lstm's parameters as the runtime runs them");
  cmd->add_option("--tcp-offset", opt->tcp_offset,
                  "m: the hand is this far along the EE's tool axis (+z) from the recorded EE position (as evaluate; "
                  "--config's tcp_m does the same for any point of the EE frame)")
      ->check(CLI::Range(-1.0, 1.0));
  cmd->add_option("--position-scale", opt->position_scale,
                  "multiply every position by this first (as evaluate: files in millimetres 0.001)")
      ->check(CLI::Range(1e-6, 1e6))
      ->capture_default_str();
  addResampleOption(cmd, opt->resample);
  registry["plot"] = [opt] {
    std::vector<Trial> read{readTrialCsv(opt->file)};
    toMetres(read, opt->position_scale);
    Trial t = std::move(read.front());
    session::SessionConfig sc;
    if (!opt->session_config.empty()) sc = session::loadSessionConfig(opt->session_config);
    moveToToolPoint(t, opt->tcp_offset, sc.runtime.control.tcp, opt->session_config);
    if (!opt->model.empty() && opt->methods.empty()) opt->methods = {"lstm"};
    std::string out = opt->out.empty() ? std::filesystem::path(opt->file).replace_extension(".svg").string() : opt->out;
    if (!opt->force && std::filesystem::exists(out))
      throw InputError(out, 0, "--out", "exists; refusing to overwrite (use --force)", "option");
    report::Figure fig = report::trialFigure(t);
    std::vector<std::unique_ptr<intent::Predictor>> predictors;
    const bool all = std::find(opt->methods.begin(), opt->methods.end(), "all") != opt->methods.end();
    auto wants = [&](const std::string& m) {
      return all || std::find(opt->methods.begin(), opt->methods.end(), m) != opt->methods.end();
    };
    intent::IntentModel m;
    intent::MethodOptions mo;
    mo.max_objects = t.num_objects;
    if (!opt->session_config.empty()) {
      mo.fusion = sc.runtime.intent.fusion;
      mo.fusion_lstm = sc.runtime.intent.fusion_lstm;
    }
    bool needs_model = false;
    for (const auto& name : intent::methodNames()) needs_model = needs_model || (wants(name) && intent::methodNeedsModel(name));
    if (needs_model) {
      m = intent::loadModel(opt->model.empty() ? intent::shippedModel(t.has_orientation) : opt->model);
      if (m.feature_mode == features::FeatureMode::EeAxis && !t.has_orientation)
        throw InputError(opt->model, 0, "--model", "model uses the EE-axis feature but the trial has no orientation", "option");
      mo.model = &m;
    }
    std::optional<intent::TrajectronModel> trajectron;
    if (wants("trajectron") || !opt->trajectron_model.empty()) {
      trajectron =
          intent::loadTrajectron(opt->trajectron_model.empty() ? intent::shippedTrajectronModel() : opt->trajectron_model);
      mo.trajectron = &*trajectron;
    }
    for (const auto& name : intent::methodNames())
      if (wants(name) || (name == "trajectron" && trajectron)) predictors.push_back(intent::makeMethod(name, mo));
    for (auto& p : predictors)
      fig.add(
          experiments::probabilityPanel(*p, t, fmt::format("p(object) over time: {}", p->name()), resampleMode(opt->resample)));
    fig.save(out);
    fmt::print("wrote {}\n", out);
    return 0;
  };
}

}  // namespace intentguide::apps
