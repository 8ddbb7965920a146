// Window-length sweep: one LibTorch training per window, every method scored on the same
// held-out suites from the same first scored row (the first full window).
#include "intentguide/experiments/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "intentguide/core/error.hpp"
#include "intentguide/experiments/experiments.hpp"
#include "intentguide/experiments/score_json.hpp"
#include "intentguide/intent/evaluation.hpp"
#include "intentguide/report/svg_plot.hpp"
#ifdef INTENTGUIDE_HAVE_TORCH
#include "intentguide/training/trainer.hpp"
#endif

namespace intentguide::experiments {
namespace fs = std::filesystem;

#ifdef INTENTGUIDE_HAVE_TORCH
namespace {

// What a saved sweep model says of its training (provenance written by the trainer).
training::TrainReport reportFromProvenance(const intent::IntentModel& m) {
  training::TrainReport r;
  for (const auto& [k, v] : m.provenance) {
    if (k == "best_epoch") r.best_epoch = std::stoi(v);
    if (k == "epochs_run") r.epochs_run = std::stoi(v);
    if (k == "best_val_loss") r.best_val_loss = std::stod(v);
    if (k == "best_val_accuracy") r.best_val_accuracy = std::stod(v);
    if (k == "train_s") r.seconds = std::stod(v);
  }
  return r;
}

}  // namespace
#endif

int runSweep(const SweepOptions& o) {
#ifndef INTENTGUIDE_HAVE_TORCH
  (void)o;
  throw InputError("", 0, "sweep", "this build has no LibTorch (configure with -DINTENTGUIDE_WITH_TORCH=ON)", "command");
#else
  const fs::path out(o.out);
  if (fs::exists(out / "summary.json") && !o.force)
    throw InputError(o.out, 0, "--out", "already holds a sweep summary; refusing to overwrite (use --force)", "option");
  if (o.windows.empty()) throw InputError("", 0, "--window", "no window lengths given", "option");
  if (o.suites.empty()) throw InputError("", 0, "--test", "no held-out suites given", "option");
  fs::create_directories(out);
  int max_objects = 1;
  for (const auto& [name, trials] : o.suites)
    for (const auto& t : trials) max_objects = std::max(max_objects, t.num_objects);

  nlohmann::ordered_json summary{{"training_trials", o.train.size()},
                                 {"data", o.data_note},
                                 {"epochs", o.epochs},
                                 {"stride", o.dataset.stride},
                                 {"feature_mode", features::toString(o.dataset.mode)},
                                 {"seed", o.dataset.seed}};
  summary["windows"] = nlohmann::ordered_json::array();
  std::string table = "| window [samples] | window [s] | best epoch | val loss | val accuracy |";
  std::string rule = "|---|---|---|---|---|";
  for (const auto& [name, trials] : o.suites) {
    table += fmt::format(" {} LSTM | {} best baseline |", name, name);
    rule += "---|---|";
  }
  const int longest = *std::max_element(o.windows.begin(), o.windows.end());
  table += fmt::format(" mean LSTM | mean LSTM / best baseline, from sample {} |\n", longest) + rule + "---|---|\n";
  std::map<std::string, report::Series> lstm_curve, baseline_curve;
  report::Series common_lstm, common_best;
  for (const int w : o.windows) {
    training::DatasetConfig dc = o.dataset;
    dc.window = w;
    const fs::path model_path = out / fmt::format("model_w{}.igm", w);
    training::TrainReport rep;
    intent::IntentModel model;
    if (o.reuse && fs::exists(model_path)) {
      model = intent::loadModel(model_path.string());
      if (model.window != w)
        throw InputError(model_path.string(), 0, "window", fmt::format("is {}, expected {}", model.window, w), "key");
      rep = reportFromProvenance(model);
      if (o.print) fmt::print("window {}: reusing {}\n", w, model_path.string());
    } else {
      const training::Dataset data = training::buildDataset(o.train, dc);
      training::TrainConfig tc;
      tc.seed = dc.seed;
      tc.epochs = o.epochs;
      tc.progress = o.progress;
      if (o.print)
        fmt::print("window {} ({:.2f} s): {} / {} windows from {} / {} trials\n", w, w / dc.rate, data.train.count(),
                   data.validation.count(), data.train_trials.size(), data.validation_trials.size());
      model = training::train(data, dc, tc, &rep);
      model.provenance.emplace_back("data", o.data_note);
      model.provenance.emplace_back("sweep", fmt::format("window {} of {}", w, fmt::join(o.windows, ",")));
      model.provenance.emplace_back("train_s", fmt::format("{:.1f}", rep.seconds));
      intent::saveModel(model_path.string(), model, true);
    }

    nlohmann::ordered_json row{{"window", w},
                               {"window_s", w / dc.rate},
                               {"best_epoch", rep.best_epoch},
                               {"epochs_run", rep.epochs_run},
                               {"val_loss", rep.best_val_loss},
                               {"val_accuracy", rep.best_val_accuracy},
                               {"train_s", rep.seconds}};
    row["suites"] = nlohmann::ordered_json::array();
    table += fmt::format("| {} | {:.2f} | {}/{} | {:.4f} | {:.1f}% |", w, w / dc.rate, rep.best_epoch, rep.epochs_run,
                         rep.best_val_loss, 100 * rep.best_val_accuracy);
    intent::EvaluationConfig ec, common;
    ec.rate = common.rate = dc.rate;
    ec.window = w;
    common.window = longest;
    double lstm_sum = 0, lstm_common_sum = 0, best_common_sum = 0;
    for (const auto& [name, trials] : o.suites) {
      nlohmann::ordered_json suite{{"suite", name}, {"trials", trials.size()}};
      suite["results"] = nlohmann::ordered_json::array();
      double lstm = 0, best = -1, best_common = 0;
      std::string best_name;
      for (auto& m : intentMethods(&model, max_objects)) {
        const intent::MethodScore sc = intent::evaluateMethod(*m, trials, ec);
        const intent::MethodScore cs = intent::evaluateMethod(*m, trials, common);
        auto result = scoreJson(sc);
        result["tpr_pooled_common_start"] = cs.tpr_pooled;
        suite["results"].push_back(std::move(result));
        if (sc.method == "lstm") {
          lstm = sc.tpr_pooled;
          lstm_common_sum += cs.tpr_pooled;
        } else {
          best_common = std::max(best_common, cs.tpr_pooled);
          if (sc.tpr_pooled > best) {
            best = sc.tpr_pooled;
            best_name = sc.method;
          }
        }
      }
      best_common_sum += best_common;
      row["suites"].push_back(suite);
      table += fmt::format(" {:.1f}% | {:.1f}% ({}) |", 100 * lstm, 100 * best, best_name);
      lstm_sum += lstm;
      auto& lc = lstm_curve[name];
      lc.x.push_back(w);
      lc.y.push_back(100 * lstm);
      auto& bc = baseline_curve[name];
      bc.x.push_back(w);
      bc.y.push_back(100 * best);
    }
    const auto suites = static_cast<double>(o.suites.size());
    table += fmt::format(" {:.1f}% | {:.1f}% / {:.1f}% |\n", 100 * lstm_sum / suites, 100 * lstm_common_sum / suites,
                         100 * best_common_sum / suites);
    common_lstm.x.push_back(w);
    common_lstm.y.push_back(100 * lstm_common_sum / suites);
    common_best.x.push_back(w);
    common_best.y.push_back(100 * best_common_sum / suites);
    summary["windows"].push_back(row);
    if (o.print)
      fmt::print("window {}: val loss {:.4f}, mean held-out TPR {:.1f}%\n", w, rep.best_val_loss,
                 100 * lstm_sum / static_cast<double>(o.suites.size()));
    std::fflush(stdout);
    // Written after every window, so an interrupted sweep keeps what it measured.
    std::ofstream(out / "summary.json") << summary.dump(2) << "\n";
  }

  report::Panel p("TPR from each window's first sample (dashed: best baseline)", "window [samples at 100 Hz]", "TPR pooled [%]");
  int color = 0;
  for (const auto& [name, trials] : o.suites) {
    auto lc = lstm_curve[name];
    lc.label = name;
    lc.color = report::paletteColor(color);
    auto bc = baseline_curve[name];
    bc.color = report::paletteColor(color++);
    bc.dashed = true;
    p.add(lc);
    p.add(bc);
  }
  report::Panel q(fmt::format("Mean TPR, every window scored from sample {}", longest), "window [samples at 100 Hz]",
                  "TPR pooled [%]");
  // Both panels on one TPR scale, so the flat right one reads as flat.
  double lo = 100, hi = 0;
  for (const auto* curves : {&lstm_curve, &baseline_curve})
    for (const auto& [name, c] : *curves)
      for (double v : c.y) lo = std::min(lo, v), hi = std::max(hi, v);
  for (double v : common_lstm.y) lo = std::min(lo, v), hi = std::max(hi, v);
  const double x0 = o.windows.front() - 5.0, x1 = longest + 5.0;
  p.setLimits(std::min(x0, *std::min_element(o.windows.begin(), o.windows.end()) - 5.0), x1, lo - 2, hi + 2);
  q.setLimits(std::min(x0, *std::min_element(o.windows.begin(), o.windows.end()) - 5.0), x1, lo - 2, hi + 2);
  common_lstm.label = "LSTM";
  common_lstm.color = report::paletteColor(0);
  common_best.label = "best baseline";
  common_best.color = report::paletteColor(1);
  common_best.dashed = true;
  q.add(common_lstm);
  q.add(common_best);
  report::Figure fig(2, 560, 400);
  fig.add(std::move(p));
  fig.add(std::move(q));
  fig.save((out / "tpr_vs_window.svg").string());
  const std::string md = fmt::format(
      "# Window-length sweep (thesis Tables 5.2-5.5)\n\n{} training trials ({}), split 80/20 by trial; one model per window, "
      "at most {} epochs, stride {}, feature `{}`, seed {}. Every method is scored on the same held-out suites from the "
      "first full window on (TPR pooled; the best baseline named in brackets). A longer window also starts scoring later, "
      "past more of the ambiguous start of a reach; the last column scores every window from the same sample (the "
      "longest window's first), which separates the two effects.\n\n{}\n![TPR against window](tpr_vs_window.svg)\n",
      o.train.size(), o.data_note, o.epochs, o.dataset.stride, features::toString(o.dataset.mode), o.dataset.seed, table);
  std::ofstream(out / "summary.md") << md;
  if (o.print) fmt::print("\n{}", md);
  return 0;
#endif
}

}  // namespace intentguide::experiments

namespace intentguide::experiments {

int runWindowExperiment(const ExperimentOptions& o) {
#ifndef INTENTGUIDE_HAVE_TORCH
  throw InputError("", 0, "experiment windows", "this build has no LibTorch (configure with -DINTENTGUIDE_WITH_TORCH=ON)",
                   "command");
#endif
  const fs::path out(o.out);
  if (fs::exists(out / "summary.json") && !o.force)
    throw InputError(o.out, 0, "--out", "already holds an experiment summary; refusing to overwrite (use --force)", "option");
  SweepOptions s;
  s.windows = o.windows;
  s.epochs = o.epochs;
  s.out = o.out;
  s.force = true;  // checked above
  s.reuse = o.reuse;
  s.progress = o.progress;
  s.print = o.print;
  s.dataset.stride = 8;
  auto simulate = [&](const std::string& scene, const std::string& profile, int n, std::uint64_t seed, const std::string& dir) {
    return simulateSuite(scene, profile, n, seed, (out / dir / fmt::format("{}_{}", scene, profile)).string(), o.force);
  };
  std::uint64_t k = 0;
  for (const std::string scene : {"training", "random"})
    for (const std::string profile : {"expert", "novice"}) {
      for (auto& t : simulate(scene, profile, o.train_trials, o.seed + 1000 + k, "train_trials")) s.train.push_back(std::move(t));
      s.suites.emplace_back(fmt::format("{} {}", scene, profile), simulate(scene, profile, o.trials, o.seed + k, "trials"));
      ++k;
    }
  s.data_note =
      fmt::format("simulated: training and random scenes, expert and novice, {} each, seeds {}+", o.train_trials, o.seed + 1000);
  return runSweep(s);
}

}  // namespace intentguide::experiments
