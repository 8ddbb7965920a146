// Thesis experiments 4 (moving objects, switch time) and 5 (3 and 7 objects): prediction
// without guidance on held-out simulated suites, every method causal.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "intentguide/core/error.hpp"
#include "intentguide/core/progress.hpp"
#include "intentguide/experiments/experiments.hpp"
#include "intentguide/experiments/score_json.hpp"
#include "intentguide/intent/evaluation.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/intent/model_file.hpp"
#include "intentguide/report/trial_figure.hpp"
#include "intentguide/sim/batch.hpp"

namespace intentguide::experiments {
namespace fs = std::filesystem;

report::Panel probabilityPanel(intent::Predictor& p, const Trial& raw, const std::string& title, Resample how) {
  const Trial t = resampleTrial(raw, 100.0, how);
  const int n = t.num_objects;
  std::string goals = fmt::format("goal {}", t.goal.front());  // the labelled goal sequence
  for (std::size_t r = 1; r < t.rows(); ++r)
    if (t.goal[r] != t.goal[r - 1]) goals += fmt::format(" -> {} at {:.1f} s", t.goal[r], t.t[r]);
  report::Panel panel(title + " (" + goals + ")", "t [s]", "p(object)");
  panel.setLimits(t.t.front(), t.t.back(), 0.0, 1.02);
  std::vector<report::Series> s(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    s[static_cast<std::size_t>(k)].label = fmt::format("object {}", k);
    s[static_cast<std::size_t>(k)].color = report::paletteColor(k);
  }
  intent::replayTrial(p, t, [&](std::size_t r, const double* probs) {
    for (int k = 0; k < n; ++k) {
      s[static_cast<std::size_t>(k)].x.push_back(t.t[r]);
      s[static_cast<std::size_t>(k)].y.push_back(probs[k]);
    }
  });
  for (auto& x : s) panel.add(std::move(x));
  return panel;
}

std::vector<Trial> simulateSuite(const std::string& scene, const std::string& profile, int trials, std::uint64_t seed,
                                 const std::string& dir, bool force) {
  sim::BatchOptions b;
  b.scene = scene;
  b.operator_profile = profile;
  b.trials = trials;
  b.seed = seed;
  b.out_dir = dir;
  b.force = force;
  b.threads = 2;
  b.progress = false;
  std::vector<sim::TrialResult> results;
  (void)sim::runBatch(b, &results);
  std::vector<Trial> out;
  out.reserve(results.size());
  for (auto& r : results) out.push_back(std::move(r.trial));
  return out;
}

std::vector<std::unique_ptr<intent::Predictor>> intentMethods(const intent::IntentModel* model, int max_objects,
                                                              const intent::FusionConfig& fusion,
                                                              const intent::TrajectronModel* trajectron) {
  std::vector<std::unique_ptr<intent::Predictor>> methods;
  intent::MethodOptions mo;
  mo.fusion = fusion;
  mo.model = model;
  mo.trajectron = trajectron;
  mo.max_objects = max_objects;
  if (model) methods.push_back(intent::makeMethod("lstm", mo));
  for (const auto& name : intent::methodNames())
    if (!intent::methodNeedsModel(name) && (!intent::methodNeedsTrajectron(name) || trajectron))
      methods.push_back(intent::makeMethod(name, mo));
  return methods;
}

int runIntentSuites(const ExperimentOptions& o) {
  const fs::path out(o.out);
  if (fs::exists(out / "summary.json") && !o.force)
    throw InputError(o.out, 0, "--out", "already holds an experiment summary; refusing to overwrite (use --force)", "option");
  fs::create_directories(out);
  const bool moving = o.name == "moving";
  const std::vector<std::string> scenes =
      moving ? std::vector<std::string>{"dynamic"} : std::vector<std::string>{"objects3", "training", "objects7"};
  std::unique_ptr<intent::IntentModel> model;
  if (o.method == "auto" || o.method == "lstm")
    model = std::make_unique<intent::IntentModel>(intent::loadModel(o.model.empty() ? intent::shippedModel(true) : o.model));
  // The Robot Trajectron-style peer beside them: the shipped model, or --model's with --method trajectron.
  std::unique_ptr<intent::TrajectronModel> trajectron;
  if (o.method == "auto" || o.method == "trajectron")
    trajectron = std::make_unique<intent::TrajectronModel>(intent::loadTrajectron(
        o.method == "trajectron" && !o.model.empty() ? o.model : intent::shippedTrajectronModel("--model")));
  nlohmann::ordered_json summary{{"experiment", o.name}, {"seed", o.seed}, {"trials", o.trials}};
  summary["suites"] = nlohmann::ordered_json::array();
  std::string md = fmt::format(
      "# {}\n\nHeld-out simulated trials (seed {}, {} per suite), no guidance, every method causal. TPR = share of rows, "
      "from the first full 40-sample window on, whose predicted goal is the row's goal. A goal change is followed when "
      "the prediction reaches the new goal and stays on it until the next change or the end; the latency is the time "
      "that took (median). The LSTM and the Robot Trajectron-style model were trained on this simulator (other seeds), so "
      "these suites flatter them; `intentguide experiment generalization` holds whole operator families out.\n\n"
      "| scene | operator | method | TPR pooled | earliness [s] | switches/trial | goal changes followed | switch latency [s] |\n"
      "|---|---|---|---|---|---|---|---|\n",
      moving ? "Moving objects and changes of mind (thesis Fig. 5.3)" : "Prediction with 3, 4 and 7 objects (thesis §5.4)",
      o.seed, o.trials);
  ProgressBar bar(o.name, scenes.size() * 2, "suites", o.progress);
  std::string figures;
  std::map<std::string, report::Series> tpr_by_method;
  report::Figure overview(1);
  std::uint64_t seed = o.seed;
  int suite_index = 0;
  for (const auto& scene : scenes)
    for (const std::string profile : {"expert", "novice"}) {
      const std::vector<Trial> trials = simulateSuite(scene, profile, o.trials, seed++,
                                                      (out / "trials" / fmt::format("{}_{}", scene, profile)).string(), o.force);
      int max_objects = 1;
      for (const auto& t : trials) max_objects = std::max(max_objects, t.num_objects);
      auto methods = intentMethods(model.get(), max_objects, o.intent.fusion, trajectron.get());
      nlohmann::ordered_json suite{{"scene", scene}, {"operator", profile}, {"trials", trials.size()}};
      suite["results"] = nlohmann::ordered_json::array();
      for (auto& m : methods) {
        const intent::MethodScore sc = intent::evaluateMethod(*m, trials);
        suite["results"].push_back(scoreJson(sc));
        md += fmt::format("| {} | {} | {} | {:.1f}% | {:.2f} | {:.2f} | {} / {} | {} |\n", scene, profile, sc.method,
                          100 * sc.tpr_pooled, sc.earliness_s, sc.switches_per_trial, sc.goal_changes_followed, sc.goal_changes,
                          sc.goal_changes_followed ? fmt::format("{:.2f}", sc.switch_latency_median_s) : "-");
        auto& series = tpr_by_method[sc.method];
        series.label = sc.method;
        series.markers = true;
        series.x.push_back(suite_index);
        series.y.push_back(100 * sc.tpr_pooled);
      }
      summary["suites"].push_back(suite);
      // The thesis's figure: the first trial in which the operator changed their mind (else the first).
      std::size_t shown = 0;
      for (std::size_t i = 0; i < trials.size(); ++i)
        if (std::adjacent_find(trials[i].goal.begin(), trials[i].goal.end(), std::not_equal_to<>()) != trials[i].goal.end()) {
          shown = i;
          break;
        }
      report::Figure fig = report::trialFigure(trials[shown]);
      for (auto& m : methods) fig.add(probabilityPanel(*m, trials[shown], fmt::format("p(object) over time: {}", m->name())));
      const std::string svg = fmt::format("{}_{}.svg", scene, profile);
      fig.save((out / svg).string());
      figures += fmt::format("\n![{} {}]({})\n", scene, profile, svg);
      ++suite_index;
      bar.tick();
    }
  report::Panel p("TPR per suite (" + fmt::format("{}", fmt::join(scenes, ", ")) + "; expert, novice each)", "suite",
                  "TPR pooled [%]");
  int color = 0;
  for (auto& [name, series] : tpr_by_method) {
    series.color = report::paletteColor(color++);
    p.add(series);
  }
  overview.add(std::move(p));
  overview.save((out / "tpr.svg").string());
  md +=
      "\n![TPR per suite](tpr.svg)\n\nThe first trial of each suite in which the operator changed their mind (else the "
      "first):\n" +
      figures;
  std::ofstream(out / "summary.json") << summary.dump(2) << "\n";
  std::ofstream(out / "summary.md") << md;
  if (o.print) fmt::print("{}", md);
  return 0;
}

}  // namespace intentguide::experiments
