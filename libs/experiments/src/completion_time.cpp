// Thesis experiments on the simulator: completion-time (Table 5.7): the same seeded operators
// reach with and without guidance; the difference is guidance alone. objects and moving are
// in cmd_experiment_suites.cpp.
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <tuple>

#include "intentguide/core/error.hpp"
#include "intentguide/core/progress.hpp"
#include "intentguide/core/statistics.hpp"
#include "intentguide/experiments/experiments.hpp"
#include "intentguide/intent/evaluation.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/report/svg_plot.hpp"
#include "intentguide/runtime/shared_control.hpp"
#include "intentguide/session/session.hpp"
#include "intentguide/sim/batch.hpp"

namespace intentguide::experiments {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxObjectsInScenes = 12;

// The model file at `path`, read and verified once per run, not once per trial.
template <class Model>
const Model& loadedOnce(const std::string& path, Model (*load)(const std::string&)) {
  static std::map<std::string, Model> loaded;
  auto it = loaded.find(path);
  if (it == loaded.end()) it = loaded.emplace(path, load(path)).first;
  return it->second;
}

std::unique_ptr<intent::Predictor> makePredictor(const ExperimentOptions& o, int max_objects, std::string& used) {
  std::string method = o.method;
  if (method == "auto") method = o.model.empty() ? "fusion" : "lstm";
  used = method;
  intent::MethodOptions mo;
  mo.max_objects = max_objects;
  mo.fusion = o.intent.fusion;
  mo.fusion_lstm = o.intent.fusion_lstm;
  if (intent::methodNeedsModel(method))
    mo.model = &loadedOnce(o.model.empty() ? intent::shippedModel(true) : o.model, &intent::loadModel);
  if (intent::methodNeedsTrajectron(method))
    mo.trajectron = &loadedOnce(o.model.empty() ? intent::shippedTrajectronModel("--model") : o.model, &intent::loadTrajectron);
  return intent::makeMethod(method, mo);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}
double sd(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return v.size() > 1 ? std::sqrt(s / static_cast<double>(v.size() - 1)) : 0.0;
}

// The runtime's own goal at each guidance step against the operator's, from the first 0.39 s
// on (the windowed methods' first full window). `wrong_s` is the time spent on a wrong goal:
// unlike a TPR, it does not drop when guidance shortens the part of a reach that is already
// right. `progress_*` samples the goal at equal shares of the reach (1 − distance to the goal
// / distance at the start, levels 0.05, 0.15, …, 0.95), so a faster trial weighs the same.
constexpr int kProgressLevels = 10;
struct OnlineScore {
  long scored{0}, right{0};
  double wrong_s{0.0};
  int trials{0};
  long progress_samples{0}, progress_right{0};
  std::array<long, kProgressLevels> level_samples{}, level_right{};  ///< the same, per progress level
  [[nodiscard]] double tpr() const { return scored ? static_cast<double>(right) / static_cast<double>(scored) : 0.0; }
  [[nodiscard]] double wrongPerTrial() const { return trials ? wrong_s / trials : 0.0; }
  [[nodiscard]] double progressTpr() const {
    return progress_samples ? static_cast<double>(progress_right) / static_cast<double>(progress_samples) : 0.0;
  }
  /// Per level; null where no trial got that far before it ended.
  [[nodiscard]] nlohmann::ordered_json levelTpr() const {
    auto v = nlohmann::ordered_json::array();
    for (int k = 0; k < kProgressLevels; ++k)
      v.push_back(level_samples[k]
                      ? nlohmann::ordered_json(static_cast<double>(level_right[k]) / static_cast<double>(level_samples[k]))
                      : nlohmann::ordered_json(nullptr));
    return v;
  }
};

void scoreOnline(const Trial& tr, const std::vector<std::pair<double, int>>& predicted, double dt, OnlineScore& online) {
  ++online.trials;
  int next_level = 0;
  double d0 = -1.0;
  for (const auto& [t, g] : predicted) {
    if (t < tr.t.front() + 0.39) continue;
    const auto it = std::upper_bound(tr.t.begin(), tr.t.end(), t);
    const std::size_t row = it == tr.t.begin() ? 0 : static_cast<std::size_t>(it - tr.t.begin() - 1);
    const int truth = tr.goal[row];
    if (truth < 0) continue;
    ++online.scored;
    online.right += g == truth ? 1 : 0;
    online.wrong_s += g == truth ? 0.0 : dt;
    const double d = (tr.ee_position[row] - tr.object(row, truth)).norm();
    if (d0 < 0.0) d0 = std::max(d, 1e-6);
    const double progress = 1.0 - d / d0;
    for (; next_level < kProgressLevels && progress >= (next_level + 0.5) / kProgressLevels; ++next_level) {
      ++online.progress_samples;
      online.progress_right += g == truth ? 1 : 0;
      ++online.level_samples[next_level];
      online.level_right[next_level] += g == truth ? 1 : 0;
    }
  }
}

// TPR over normalised time: each trial's scored rows split into tenths of its duration
// (intent::TrialScore::span_rows), the share of right rows per tenth, averaged over tenths and
// trials. A faster (guided) trial has fewer of the easy rows near the goal; this does not weigh
// them by count.
double normalisedTpr(intent::Predictor& p, const std::vector<Trial>& trials) {
  double sum = 0;
  int counted = 0;
  for (const auto& raw : trials) {
    const intent::TrialScore s = intent::evaluateTrial(p, resampleTrial(raw, 100.0));
    for (std::size_t b = 0; b < intent::kTimeSpans; ++b)
      if (s.span_rows[b] > 0) {
        sum += static_cast<double>(s.span_correct[b]) / s.span_rows[b];
        ++counted;
      }
  }
  return counted ? sum / counted : 0.0;
}

}  // namespace

int runCompletionTime(const ExperimentOptions& o) {
  const fs::path out(o.out);
  if (fs::exists(out / "summary.json") && !o.force)
    throw InputError(o.out, 0, "--out", "already holds an experiment summary; refusing to overwrite (use --force)", "option");
  fs::create_directories(out);
  nlohmann::ordered_json summary;
  std::string used;
  std::string md = fmt::format(
      "# Completion time with and without guidance\n\nScene `{}`, {} trials per operator, seed {}, field `{}`. Same seeded "
      "operators in both conditions; only the handle force differs.\n\n"
      "| operator | no guidance [s] | guidance [s] | change [95 % CI] | trials reached (no / with) | TPR (no / with) | TPR over "
      "normalised time (no / with) | online TPR (no / with) | online TPR at equal progress (no / with, with − no [95 % CI]) | "
      "time on a wrong goal "
      "[s/trial] (no / "
      "with) |\n|---|---|---|---|---|---|---|---|---|---|\n",
      o.scene, o.trials, o.seed, o.field);
  report::Figure fig(2);
  ProgressBar bar("completion-time", static_cast<std::size_t>(2 * o.trials), "trial pairs", o.progress);
  for (const std::string profile_name : {"expert", "novice"}) {
    const sim::OperatorProfile profile = sim::operatorProfile(profile_name);
    std::vector<double> without, with;
    std::vector<Trial> trials_without, trials_with;
    int reached_without = 0, reached_with = 0;
    OnlineScore online_without, online_with;
    // Per trial pair: the online progress samples and the right ones (without, with guidance).
    std::vector<double> samples_without, right_without, samples_with, right_with;
    for (int i = 0; i < o.trials; ++i) {
      const std::uint64_t seed = sim::trialSeed(o.seed, i);
      Rng rng(seed);
      const sim::SceneSpec scene = sim::makeScene(o.scene, rng);
      const int goal = i % static_cast<int>(scene.objects.size());
      sim::SimConfig cfg;
      // The same shared control runs in both conditions (gain 0 without guidance: it predicts
      // online but pushes nothing, so the hand reproduces the plain trial exactly).
      const int n_objects = static_cast<int>(scene.objects.size());
      auto runWith = [&](double gain, OnlineScore& online) {
        sim::SimConfig guided = cfg;
        auto& control = guided.session.runtime.control;
        if (o.control) {  // the simulated rig keeps its handle frame
          const auto frame = control.shaping.device_to_robot;
          control = *o.control;
          control.shaping.device_to_robot = frame;
        }
        control.shaping.gain = gain;
        control.field = o.field == "harmonic" ? runtime::Field::Harmonic : runtime::Field::Potential;
        std::vector<std::pair<double, int>> predicted;  // (t, goal) at each guidance step
        const session::LoopObserver observe = [&](const session::LoopEvent& e) {
          predicted.emplace_back(e.t, e.out.control.goal);
          return true;
        };
        auto result = sim::runTrial(scene, profile, goal, seed, guided, makePredictor(o, n_objects, used), observe);
        const long samples = online.progress_samples, right = online.progress_right;
        scoreOnline(result.trial, predicted, 1.0 / guided.session.runtime.guidance_rate, online);
        return std::tuple{result, static_cast<double>(online.progress_samples - samples),
                          static_cast<double>(online.progress_right - right)};
      };
      const auto [a, a_samples, a_right] = runWith(0.0, online_without);
      const auto [b, b_samples, b_right] = runWith(o.gain, online_with);
      samples_without.push_back(a_samples);
      right_without.push_back(a_right);
      samples_with.push_back(b_samples);
      right_with.push_back(b_right);
      without.push_back(a.duration);
      with.push_back(b.duration);
      trials_without.push_back(a.trial);
      trials_with.push_back(b.trial);
      reached_without += a.outcome == sim::TrialOutcome::Reached;
      reached_with += b.outcome == sim::TrialOutcome::Reached;
      bar.tick();
    }
    // Paired bootstrap over the trial pairs: the time change and the change of the online TPR
    // at equal progress, with their 95 % intervals.
    const Interval time_change = bootstrapInterval(
        with.size(), [&](const std::vector<int>& k) { return pooledRatio(k, with, without) - 1.0; }, 2000, o.seed);
    const Interval progress_change = bootstrapInterval(
        with.size(),
        [&](const std::vector<int>& k) {
          return pooledRatio(k, right_with, samples_with) - pooledRatio(k, right_without, samples_without);
        },
        2000, o.seed);
    const auto json = [](const Interval& i) { return nlohmann::ordered_json{{"value", i.value}, {"ci95", {i.lo, i.hi}}}; };
    summary["paired_intervals"][profile_name] = {{"time_change", json(time_change)},
                                                 {"online_progress_tpr_change", json(progress_change)}};
    summary["per_trial"][profile_name] = {{"no_guidance_s", without},
                                          {"guidance_s", with},
                                          {"no_guidance_progress_levels", samples_without},
                                          {"no_guidance_progress_right", right_without},
                                          {"guidance_progress_levels", samples_with},
                                          {"guidance_progress_right", right_with}};
    summary["completion_time_s"][profile_name] = {{"guidance", mean(with)},
                                                  {"no_guidance", mean(without)},
                                                  {"guidance_sd", sd(with)},
                                                  {"no_guidance_sd", sd(without)},
                                                  {"trials", o.trials}};
    // Prediction accuracy of the same method on both sets (thesis Table 5.6: with guidance).
    {
      std::string unused;
      auto p = makePredictor(o, kMaxObjectsInScenes, unused);
      summary["tpr"][profile_name] = {{"guidance", intent::evaluateMethod(*p, trials_with).tpr_pooled},
                                      {"no_guidance", intent::evaluateMethod(*p, trials_without).tpr_pooled},
                                      {"guidance_normalised_time", normalisedTpr(*p, trials_with)},
                                      {"no_guidance_normalised_time", normalisedTpr(*p, trials_without)},
                                      {"guidance_online", online_with.tpr()},
                                      {"no_guidance_online", online_without.tpr()},
                                      {"guidance_online_progress", online_with.progressTpr()},
                                      {"no_guidance_online_progress", online_without.progressTpr()},
                                      {"guidance_online_by_progress_level", online_with.levelTpr()},
                                      {"no_guidance_online_by_progress_level", online_without.levelTpr()}};
      summary["wrong_goal_s_per_trial"][profile_name] = {{"guidance", online_with.wrongPerTrial()},
                                                         {"no_guidance", online_without.wrongPerTrial()}};
    }
    const auto& tpr = summary["tpr"][profile_name];
    md += fmt::format(
        "| {} | {:.2f} ± {:.2f} | {:.2f} ± {:.2f} | {:+.1f}% [{:+.1f}, {:+.1f}] | {} / {} | {:.1f}% / {:.1f}% | {:.1f}% / "
        "{:.1f}% | "
        "{:.1f}% / "
        "{:.1f}% | {:.1f}% / {:.1f}% ({:+.1f} [{:+.1f}, {:+.1f}]) | {:.2f} / {:.2f} |\n",
        profile_name, mean(without), sd(without), mean(with), sd(with), 100.0 * time_change.value, 100.0 * time_change.lo,
        100.0 * time_change.hi, reached_without, reached_with, 100 * tpr["no_guidance"].get<double>(),
        100 * tpr["guidance"].get<double>(), 100 * tpr["no_guidance_normalised_time"].get<double>(),
        100 * tpr["guidance_normalised_time"].get<double>(), 100 * online_without.tpr(), 100 * online_with.tpr(),
        100 * online_without.progressTpr(), 100 * online_with.progressTpr(), 100 * progress_change.value,
        100 * progress_change.lo, 100 * progress_change.hi, online_without.wrongPerTrial(), online_with.wrongPerTrial());
    report::Panel p(fmt::format("{}: completion time per trial", profile_name), "without guidance [s]", "with guidance [s]");
    report::Series pts;
    pts.markers = true;
    pts.color = report::paletteColor(profile_name == "expert" ? 0 : 1);
    pts.x = without;
    pts.y = with;
    pts.label = "one seeded trial";
    const double hi =
        std::max(*std::max_element(without.begin(), without.end()), *std::max_element(with.begin(), with.end())) * 1.05;
    report::Series diag;
    diag.x = {0, hi};
    diag.y = {0, hi};
    diag.dashed = true;
    diag.color = "#777777";
    diag.label = "no change";
    p.add(std::move(diag));
    p.add(std::move(pts));
    p.setLimits(0, hi, 0, hi);
    fig.add(std::move(p));
  }
  bar.finish();
  summary["method"] = used;
  summary["scene"] = o.scene;
  summary["seed"] = o.seed;
  summary["gain"] = o.gain;
  std::ofstream(out / "summary.json") << summary.dump(2) << "\n";
  md += fmt::format(
      "\nPredictor: `{}`; guidance: thesis dual-phase law, confidence-scaled, 12 N saturation. [95 % CI]: paired "
      "bootstrap over the trial pairs (2000 draws): an interval that holds 0 is a change the choice of trials can "
      "explain.\n\n![per "
      "trial](completion_time.svg)\n",
      used);
  std::ofstream(out / "summary.md") << md;
  fig.save((out / "completion_time.svg").string());
  if (o.print) fmt::print("{}", md);
  return 0;
}

}  // namespace intentguide::experiments
