// The project's front door: simulated teleoperation suites, every intent method scored on
// them causally, figures and a summary report.
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "intentguide/experiments/experiments.hpp"
#include "intentguide/experiments/score_json.hpp"
#include "intentguide/intent/evaluation.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/report/trial_figure.hpp"
#include "intentguide/sim/batch.hpp"

namespace intentguide::experiments {
namespace fs = std::filesystem;

int runDemo(const DemoOptions& options) {
  const DemoOptions* opt = &options;
  const auto t_start = std::chrono::steady_clock::now();
  fs::create_directories(opt->out);
  fmt::print(
      "intentguide demo: a simulated UR5 teleoperated through a haptic handle by simulated operators;\n"
      "every intent method is run causally on held-out trials (seeds {}+).\n\n",
      opt->seed);
  // A first look goes on without a shipped model (a partial install); the report says what did not run.
  nlohmann::ordered_json not_run = nlohmann::ordered_json::array();
  std::string not_run_md;
  auto skipped = [&](const char* method, const std::exception& e) {
    fmt::print("(not run: {}: {})\n", method, e.what());
    not_run.push_back({{"method", method}, {"reason", e.what()}});
    not_run_md += fmt::format("- `{}`: {}\n", method, e.what());
  };
  std::unique_ptr<intent::IntentModel> model;
  try {
    model = std::make_unique<intent::IntentModel>(intent::loadModel(intent::shippedModel(true, "")));
  } catch (const std::exception& e) {
    skipped("lstm", e);
  }
  std::unique_ptr<intent::TrajectronModel> trajectron;
  try {
    trajectron = std::make_unique<intent::TrajectronModel>(intent::loadTrajectron(intent::shippedTrajectronModel("")));
  } catch (const std::exception& e) {
    skipped("trajectron", e);
  }
  nlohmann::ordered_json summary;
  summary["seed"] = opt->seed;
  summary["not_run"] = not_run;
  summary["suites"] = nlohmann::ordered_json::array();
  std::string md =
      "# intentguide demo report\n\nHeld-out simulated trials (seeds never used for training), every method causal.\n"
      "TPR = share of rows, from the first full 40-sample window on, whose predicted goal is the row's goal.\n"
      "These suites come from the UR5 simulator the shipped LSTMs and the Robot Trajectron-style model were trained on "
      "(other seeds), so they flatter those two; guidance runs `fusion`, the method that leads on operator families never "
      "trained on (`intentguide "
      "experiment generalization`, README).\n\n";
  if (!not_run.empty()) md += "Not run (a shipped model could not be loaded):\n\n" + not_run_md + "\n";
  md +=
      "| scene | operator | trials | reached | mean time [s] | method | TPR pooled | earliness [s] | switches/trial |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  fmt::print("{:<9} {:<7} {:>6} {:>8} {:>9}  {:<10} {:>10} {:>13} {:>9}\n", "scene", "operator", "trials", "reached", "time [s]",
             "method", "TPR", "earliness [s]", "switches");
  std::uint64_t seed = opt->seed;
  for (const std::string scene : {"training", "random", "objects3", "objects7", "dynamic"})
    for (const std::string profile : {"expert", "novice"}) {
      sim::BatchOptions b;
      b.scene = scene;
      b.operator_profile = profile;
      b.trials = opt->trials;
      b.seed = seed++;
      b.out_dir = (fs::path(opt->out) / "trials" / fmt::format("{}_{}", scene, profile)).string();
      b.force = true;  // the demo folder is the demo's own
      b.threads = 2;
      b.progress = false;
      std::vector<sim::TrialResult> results;
      const auto s = sim::runBatch(b, &results);
      std::vector<Trial> trials;
      int reached = 0;
      double time = 0;
      for (std::size_t i = 0; i < s.size(); ++i) {
        reached += s[i].outcome == sim::TrialOutcome::Reached;
        time += s[i].duration;
        trials.push_back(std::move(results[i].trial));
      }
      int max_objects = 1;
      for (const auto& t : trials) max_objects = std::max(max_objects, t.num_objects);
      auto methods = intentMethods(model.get(), max_objects, {}, trajectron.get());
      nlohmann::ordered_json suite{{"scene", scene},
                                   {"operator", profile},
                                   {"trials", trials.size()},
                                   {"reached", reached},
                                   {"mean_time_s", time / static_cast<double>(trials.size())}};
      suite["results"] = nlohmann::ordered_json::array();
      bool first = true;
      for (auto& m : methods) {
        const intent::MethodScore sc = intent::evaluateMethod(*m, trials);
        suite["results"].push_back(scoreJson(sc));
        fmt::print("{:<9} {:<7} {:>6} {:>8} {:>9}  {:<10} {:>9.1f}% {:>13.2f} {:>9.2f}\n", first ? scene : "",
                   first ? profile : "", first ? fmt::format("{}", trials.size()) : "", first ? fmt::format("{}", reached) : "",
                   first ? fmt::format("{:.2f}", time / static_cast<double>(trials.size())) : "", sc.method, 100 * sc.tpr_pooled,
                   sc.earliness_s, sc.switches_per_trial);
        md += fmt::format("| {} | {} | {} | {} | {:.2f} | {} | {:.1f}% | {:.2f} | {:.2f} |\n", scene, profile, trials.size(),
                          reached, time / static_cast<double>(trials.size()), sc.method, 100 * sc.tpr_pooled, sc.earliness_s,
                          sc.switches_per_trial);
        first = false;
      }
      summary["suites"].push_back(suite);
      // Figures of the first trial: the standard trial figure plus probabilities over time.
      report::Figure fig = report::trialFigure(trials.front());
      for (auto& m : methods) fig.add(probabilityPanel(*m, trials.front(), fmt::format("p(object) over time: {}", m->name())));
      const fs::path svg = fs::path(opt->out) / fmt::format("{}_{}.svg", scene, profile);
      fig.save(svg.string());
      md += fmt::format("\n![{} {}]({}_{}.svg)\n\n", scene, profile, scene, profile);
    }
  // Guidance: the same seeded operators with and without the handle force.
  ExperimentOptions ct;
  ct.out = (fs::path(opt->out) / "completion_time").string();
  ct.seed = opt->seed;
  ct.trials = std::max(4, opt->trials);
  ct.force = true;
  ct.progress = false;
  ct.print = false;
  runCompletionTime(ct);
  {
    std::ifstream in(fs::path(ct.out) / "summary.json");
    const nlohmann::ordered_json r = nlohmann::ordered_json::parse(in);
    summary["completion_time"] = r;
    fmt::print("\ncompletion time, same seeded operators, guidance driven by '{}' ({} trials each):\n", r.value("method", ""),
               ct.trials);
    md +=
        "\n## Completion time with and without guidance\n\n| operator | no guidance [s] | guidance [s] | change "
        "|\n|---|---|---|---|\n";
    for (const auto& [op, v] : r.at("completion_time_s").items()) {
      const double a = v.at("no_guidance").get<double>(), b = v.at("guidance").get<double>();
      fmt::print("  {:<7} {:.2f} ± {:.2f} s  ->  {:.2f} ± {:.2f} s  ({:+.1f}%)\n", op, a, v.at("no_guidance_sd").get<double>(), b,
                 v.at("guidance_sd").get<double>(), 100 * (b / a - 1));
      md += fmt::format("| {} | {:.2f} ± {:.2f} | {:.2f} ± {:.2f} | {:+.1f}% |\n", op, a, v.at("no_guidance_sd").get<double>(), b,
                        v.at("guidance_sd").get<double>(), 100 * (b / a - 1));
    }
    md += "\n![completion time](completion_time/completion_time.svg)\n";
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  summary["wall_s"] = wall;
  std::ofstream(fs::path(opt->out) / "summary.json") << summary.dump(2) << "\n";
  std::ofstream(fs::path(opt->out) / "summary.md") << md;
  fmt::print("\nreport: {0}/summary.md (+ summary.json, one SVG figure per suite, trial files in {0}/trials/)  [{1:.0f} s]\n",
             opt->out, wall);
  return 0;
}

}  // namespace intentguide::experiments
