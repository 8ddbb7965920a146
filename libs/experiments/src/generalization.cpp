// experiment generalization: leave-one-family-out over operator families (sim/families.hpp
// and our UR5 simulator), every method, under randomised sensor conditions. The fusion
// method's parameters are selected on the training families of each fold only; the LSTMs are
// the shipped models, and with --train-lstm also LSTMs trained per fold on the training
// families (both objectives), so that a learned model meets the same held-out test.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "intentguide/core/error.hpp"
#include "intentguide/core/parallel.hpp"
#include "intentguide/core/progress.hpp"
#include "intentguide/experiments/experiments.hpp"
#include "intentguide/experiments/score_json.hpp"
#include "intentguide/intent/evaluation.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/intent/trajectron.hpp"
#include "intentguide/report/svg_plot.hpp"
#include "intentguide/sim/families.hpp"
#ifdef INTENTGUIDE_HAVE_TORCH
#include "intentguide/training/trainer.hpp"
#endif

namespace intentguide::experiments {
namespace fs = std::filesystem;

namespace {

using Factory = std::function<std::unique_ptr<intent::Predictor>(bool has_orientation)>;

// Scores one method on trials (those with orientation only if asked), in order: a fresh
// predictor per trial from the factory, which is told the trial's input kind (the LSTM's model
// depends on it); trials are scored on `threads` threads, the result does not depend on it.
std::vector<intent::TrialScore> score(const Factory& make, const std::vector<Trial>& trials, int threads,
                                      bool orientation_only = false) {
  std::vector<std::size_t> picked;
  for (std::size_t i = 0; i < trials.size(); ++i)
    if (!orientation_only || trials[i].has_orientation) picked.push_back(i);
  std::vector<intent::TrialScore> out(picked.size());
  parallelFor(static_cast<int>(picked.size()), threads, [&](int k) {
    const Trial& t = trials[picked[static_cast<std::size_t>(k)]];
    out[static_cast<std::size_t>(k)] = intent::evaluateTrial(*make(t.has_orientation), t);
  });
  return out;
}

// One run of a predictor over a trial: each update's probabilities and readiness, in order.
struct Recording {
  int n{0};
  std::vector<double> probs;  ///< n per update
  std::vector<char> ready;
};
// Runs `inner` and records what it said (sized for `rows` updates of `n` objects beforehand).
class Recorder final : public intent::Predictor {
 public:
  Recorder(std::unique_ptr<intent::Predictor> inner, Recording& out, std::size_t rows, int n)
      : inner_(std::move(inner)), out_(out) {
    out_.n = n;
    out_.probs.reserve(rows * static_cast<std::size_t>(n));
    out_.ready.reserve(rows);
  }
  std::string name() const override { return inner_->name(); }
  void reset(int n) override {
    inner_->reset(n);
    out_.n = n;
    out_.probs.clear();
    out_.ready.clear();
  }
  bool update(const intent::Sample& s, double* p) noexcept override {
    const bool ok = inner_->update(s, p);
    if (out_.ready.size() < out_.ready.capacity()) {  // (no allocation here)
      out_.probs.insert(out_.probs.end(), p, p + out_.n);
      out_.ready.push_back(ok ? 1 : 0);
    }
    return ok;
  }

 private:
  std::unique_ptr<intent::Predictor> inner_;
  Recording& out_;
};
// Says again what a recorded predictor said, update by update (the samples are not read).
class Replay final : public intent::Predictor {
 public:
  explicit Replay(const Recording& r, std::string name) : r_(r), name_(std::move(name)) {}
  std::string name() const override { return name_; }
  void reset(int) override { i_ = 0; }
  bool update(const intent::Sample&, double* p) noexcept override {
    if (i_ >= r_.ready.size()) {
      std::fill(p, p + r_.n, 1.0 / std::max(r_.n, 1));
      return false;
    }
    std::copy_n(r_.probs.begin() + static_cast<std::ptrdiff_t>(i_ * static_cast<std::size_t>(r_.n)), r_.n, p);
    return r_.ready[i_++] != 0;
  }

 private:
  const Recording& r_;
  std::string name_;
  std::size_t i_{0};
};

using Wrapper = std::function<std::unique_ptr<intent::Predictor>(std::unique_ptr<intent::Predictor>)>;
// Scores `make`'s predictor, then each wrapper around it (the goal filter, a product with
// fusion), on the trials, running the inner predictor once per trial: the wrappers read its
// recorded outputs, the same numbers (the trials are on the evaluation grid already). For the
// LSTM, whose windowed inference is most of a harness run, this saves a run per wrapper.
// Returns the inner predictor's scores first, then each wrapper's.
std::vector<std::vector<intent::TrialScore>> scoreWithWrappers(const Factory& make, const std::vector<Wrapper>& wrappers,
                                                               const std::vector<Trial>& trials, int threads) {
  std::vector<std::vector<intent::TrialScore>> out(wrappers.size() + 1, std::vector<intent::TrialScore>(trials.size()));
  parallelFor(static_cast<int>(trials.size()), threads, [&](int k) {
    const auto i = static_cast<std::size_t>(k);
    const Trial& t = trials[i];
    Recording rec;
    auto first = make(t.has_orientation);
    const std::string name = first->name();
    Recorder recorder(std::move(first), rec, t.rows(), t.num_objects);
    out[0][i] = intent::evaluateTrial(recorder, t);
    for (std::size_t w = 0; w < wrappers.size(); ++w) {
      auto wrapped = wrappers[w](std::make_unique<Replay>(rec, name));
      out[w + 1][i] = intent::evaluateTrial(*wrapped, t);
    }
  });
  return out;
}

// The scores (one per trial, in order) of the trials with orientation.
std::vector<intent::TrialScore> withOrientation(const std::vector<intent::TrialScore>& scores, const std::vector<Trial>& trials) {
  std::vector<intent::TrialScore> out;
  for (std::size_t i = 0; i < trials.size(); ++i)
    if (trials[i].has_orientation) out.push_back(scores[i]);
  return out;
}

// Fusion scored on the trials with orientation only: what `angle` (which needs it) is compared with.
constexpr const char* kFusionOriented = "fusion/oriented";

// Whether the shipped LSTMs were trained on this family (other seeds): every family of
// scripts/train_default_models.sh and our UR5 simulator; joystick came after them.
bool shippedModelsHaveSeen(const std::string& family) { return family != "joystick"; }
// The methods fusion must beat on a held-out family: everything but fusion itself and the
// shipped LSTMs where they have seen the family.
bool rivals(const std::string& m, const std::string& family) {
  return m != "fusion" && m != kFusionOriented && (!shippedModelsHaveSeen(family) || (m != "lstm" && m != "lstm+filter"));
}
// Fusion's TPR on the trials method m was scored on.
double fusionLikeFor(const std::string& m, const std::map<std::string, double>& tpr) {
  return tpr.at(m == "angle" ? kFusionOriented : "fusion");
}
bool fusionFirst(const std::map<std::string, double>& tpr, const std::string& family) {
  return std::all_of(tpr.begin(), tpr.end(),
                     [&](const auto& mt) { return !rivals(mt.first, family) || fusionLikeFor(mt.first, tpr) >= mt.second; });
}

// Selection objective: pooled TPR less a cost for goal switches (guidance follows every one).
double objective(const intent::MethodScore& p) { return p.tpr_pooled - 0.01 * p.switches_per_trial; }

std::vector<intent::FusionConfig> fusionGrid() {
  std::vector<intent::FusionConfig> grid;
  for (double beta : {40.0, 80.0, 160.0})
    for (double hazard : {2.0, 4.0, 8.0})
      for (double wh : {1.0})
        for (double wa : {0.0, 5.0})
          for (double wn : {1.0, 2.0}) {
            intent::FusionConfig c;
            c.beta = beta;
            c.hazard_per_m = hazard;
            c.w_heading = wh;
            c.w_axis = wa;
            c.w_near = wn;
            grid.push_back(c);
          }
  return grid;
}

std::string describe(const intent::FusionConfig& c) {
  const std::string beta = c.beta_hypotheses > 1 ? fmt::format("beta {:g}/m (the central of {} rationalities, spread {:g})",
                                                               c.beta, c.beta_hypotheses, c.beta_spread)
                                                 : fmt::format("beta {:g}/m", c.beta);
  return fmt::format("{}, hazard {:g}/m, w_heading {:g}, w_axis {:g}, w_near {:g}", beta, c.hazard_per_m, c.w_heading, c.w_axis,
                     c.w_near);
}

// The selection objective of each grid point on each family's training trials, scored once:
// every fold but one reads the same family's figure (7 folds: a seventh of the work).
class GridObjectives {
 public:
  explicit GridObjectives(int threads) : threads_(threads), grid_(fusionGrid()) {}
  [[nodiscard]] const std::vector<intent::FusionConfig>& grid() const { return grid_; }
  double operator()(std::size_t point, const std::vector<Trial>& trials) {
    const auto key = std::pair{point, &trials};
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
    const intent::FusionConfig& c = grid_[point];
    const double v =
        objective(intent::poolScores("fusion", score([&](bool) { return intent::makeFusion(c); }, trials, threads_)));
    return cache_[key] = v;
  }

 private:
  int threads_;
  std::vector<intent::FusionConfig> grid_;
  std::map<std::pair<std::size_t, const std::vector<Trial>*>, double> cache_;
};

// The grid point that scores best on `train` (mean objective over the families given).
intent::FusionConfig selectFusion(const std::vector<const std::vector<Trial>*>& train, GridObjectives& objectives) {
  double best = -1e9;
  intent::FusionConfig chosen;
  for (std::size_t i = 0; i < objectives.grid().size(); ++i) {
    double sum = 0;
    for (const auto* trials : train) sum += objectives(i, *trials);
    if (sum > best) best = sum, chosen = objectives.grid()[i];
  }
  return chosen;
}

struct Family {
  std::string name;
  std::vector<Trial> train, mixed, static4;
  std::vector<Trial> lstm_train;  ///< --train-lstm: the LSTMs' training trials
};

// A fold's LSTM pair: the EE-axis model for trials with orientation, the heading model without.
struct ModelPair {
  std::unique_ptr<intent::IntentModel> ee, heading;
  [[nodiscard]] const intent::IntentModel& pick(bool orientation) const { return orientation ? *ee : *heading; }
};

#ifdef INTENTGUIDE_HAVE_TORCH
// Both LSTMs (EE axis, heading) trained on the training families' trials with each objective
// (the shipped architecture and window, stride 10, seeded); each dataset is built once.
struct FoldModels {
  ModelPair independent, softmax;
};
FoldModels trainFoldModels(const std::vector<const std::vector<Trial>*>& train, const ExperimentOptions& o) {
  std::vector<Trial> all, oriented;
  for (const auto* suite : train)
    for (const auto& t : *suite) {
      all.push_back(t);
      if (t.has_orientation) oriented.push_back(t);
    }
  if (oriented.size() < 2)
    throw InputError("", 0, "--train-trials", "too few training trials with orientation for the EE-axis model; raise it",
                     "option");
  FoldModels fold;
  for (const bool ee : {true, false}) {
    training::DatasetConfig dc;
    dc.window = 40;
    dc.stride = 10;  // the shipped recipe's 4 costs 2.5x the time for little: neighbouring windows overlap
    dc.seed = o.seed;
    dc.mode = ee ? features::FeatureMode::EeAxis : features::FeatureMode::Heading;
    const training::Dataset data = training::buildDataset(ee ? oriented : all, dc);
    for (const auto objective : {training::Objective::Independent, training::Objective::Softmax}) {
      training::TrainConfig tc;
      tc.epochs = o.epochs;
      tc.seed = o.seed;
      tc.objective = objective;
      tc.progress = o.progress;
      ModelPair& pair = objective == training::Objective::Softmax ? fold.softmax : fold.independent;
      (ee ? pair.ee : pair.heading) = std::make_unique<intent::IntentModel>(training::train(data, dc, tc));
    }
  }
  return fold;
}
#endif

}  // namespace

int runGeneralization(const ExperimentOptions& o) {
  const fs::path out(o.out);
  if (fs::exists(out / "summary.json") && !o.force)
    throw InputError(o.out, 0, "--out", "already holds an experiment summary; refusing to overwrite (use --force)", "option");
  std::vector<std::string> names;
  for (sim::Family f : sim::allFamilies()) names.push_back(sim::toString(f));
  names.emplace_back("ur5sim");
  for (const auto& h : o.hold_out)
    if (std::find(names.begin(), names.end(), h) == names.end())
      throw InputError("", 0, "--hold-out", fmt::format("unknown family '{}' (families: {})", h, fmt::join(names, ", ")),
                       "option");
  const auto heldOut = [&](const std::string& name) {
    return o.hold_out.empty() || std::find(o.hold_out.begin(), o.hold_out.end(), name) != o.hold_out.end();
  };
  const int threads = o.threads > 0 ? o.threads : hardwareThreads();
  const auto run = [threads](const Factory& make, const std::vector<Trial>& trials, bool orientation_only = false) {
    return score(make, trials, threads, orientation_only);
  };
  fs::create_directories(out);
  const int n_test = o.trials, n_train = std::max(4, o.trials / 2);

  // Suites: each generated family, and our UR5 simulator (random scenes, both profiles).
  std::vector<Family> families;
  ProgressBar gen("generate", sim::allFamilies().size() + 1, "families", o.progress);
  std::uint64_t seed = o.seed * 7777 + 1;
  const auto generateFamily = [&](sim::Family f) {
    Family fam{sim::toString(f), {}, {}, {}, {}};
    sim::FamilyTrialOptions mixed;
    mixed.family = f;
    fam.train = sim::generateFamilySuite(mixed, n_train, seed++);
    fam.mixed = sim::generateFamilySuite(mixed, n_test, seed++);
    sim::FamilyTrialOptions s4 = mixed;
    s4.min_objects = s4.max_objects = 4;
    s4.change_of_mind_probability = 0.0;
    s4.moving_probability = 0.0;
    fam.static4 = sim::generateFamilySuite(s4, n_test, seed++);
    families.push_back(std::move(fam));
    gen.tick();
  };
  // The joystick family came last: generated after our UR5 simulator, so every other suite keeps
  // the trials (seeds) it had before it.
  for (sim::Family f : sim::allFamilies())
    if (f != sim::Family::Joystick) generateFamily(f);
  {
    Family ours{"ur5sim", {}, {}, {}, {}};
    for (const std::string profile : {"expert", "novice"}) {
      auto add = [&](std::vector<Trial>& to, const std::string& scene, int count) {
        auto t = simulateSuite(scene, profile, count, seed++, "", true);
        to.insert(to.end(), std::make_move_iterator(t.begin()), std::make_move_iterator(t.end()));
      };
      add(ours.train, "random", n_train / 2);
      add(ours.mixed, "dynamic", std::max(1, n_test / 4));
      add(ours.mixed, "objects7", std::max(1, n_test / 4));
      add(ours.static4, "random", std::max(1, n_test / 2));
    }
    families.push_back(std::move(ours));
    gen.tick();
  }
  generateFamily(sim::Family::Joystick);
  gen.finish();
  if (o.train_lstm) {
#ifndef INTENTGUIDE_HAVE_TORCH
    throw InputError("", 0, "--train-lstm", "this build has no LibTorch (configure with -DINTENTGUIDE_WITH_TORCH=ON)", "option");
#endif
    std::uint64_t lstm_seed = o.seed * 7777 + 5000;
    for (auto& fam : families) {
      if (fam.name == "ur5sim") {
        for (const std::string profile : {"expert", "novice"})
          for (const std::string scene : {"random", "objects3", "objects7", "dynamic"}) {
            auto t = simulateSuite(scene, profile, std::max(1, o.train_trials / 8), lstm_seed++, "", true);
            fam.lstm_train.insert(fam.lstm_train.end(), std::make_move_iterator(t.begin()), std::make_move_iterator(t.end()));
          }
      } else {
        sim::FamilyTrialOptions f;
        f.family = sim::familyFromString(fam.name);
        fam.lstm_train = sim::generateFamilySuite(f, o.train_trials, lstm_seed++);
      }
    }
  }
  // Resampled once to the model rate (what evaluation would do for every method and grid point).
  for (auto& f : families)
    for (auto* suite : {&f.train, &f.mixed, &f.static4, &f.lstm_train})
      for (auto& t : *suite) t = resampleTrial(t, 100.0);

  const bool have_models = !o.skip_shipped_lstm && fs::exists(fs::path(intent::shippedModel(true))) &&
                           fs::exists(fs::path(intent::shippedModel(false)));
  std::unique_ptr<intent::IntentModel> ee_model, heading_model;
  if (have_models) {
    ee_model = std::make_unique<intent::IntentModel>(intent::loadModel(intent::shippedModel(true)));
    heading_model = std::make_unique<intent::IntentModel>(intent::loadModel(intent::shippedModel(false)));
  }
  constexpr int kMax = 16;
  constexpr double kProductWeight = 0.5;  // fusion × LSTM^0.5: fixed beforehand, not tuned on any fold
  auto lstm = [&](bool orientation) -> std::unique_ptr<intent::Predictor> {
    return std::make_unique<intent::LstmPredictor>(orientation ? *ee_model : *heading_model, kMax);
  };

  nlohmann::ordered_json summary{
      {"experiment", "generalization"}, {"seed", o.seed}, {"trials_per_suite", n_test}, {"training_trials_per_family", n_train}};
  if (o.train_lstm)
    summary["lstm_training"] = {{"trials_per_family", o.train_trials},
                                {"epochs", o.epochs},
                                {"window", 40},
                                {"stride", 10},
                                {"objectives", {"independent", "softmax"}}};
  summary["folds"] = nlohmann::ordered_json::array();
  std::string md = fmt::format(
      "# Generalization: leave one operator family out\n\n"
      "Seed {}. Each fold holds one family out: `fusion`'s parameters are selected (grid of {} points, objective pooled "
      "TPR − 0.01 · switches/trial) on the other families' training trials only, then every method is scored on the "
      "held-out family's trials. `lstm` and `lstm+filter` are the shipped models (EE-axis model for trials with "
      "orientation, heading model without), trained on every family but joystick with other seeds: not held out here but for "
      "joystick, shown for "
      "reference.{} Sensor conditions are randomised per trial "
      "(`randomSensorConditions`: 20–200 Hz, 0.5–3 mm noise with drift, 1–5° orientation noise, jitter, drops, "
      "perception noise and flicker, 30 % position only). `mixed`: 3–7 objects, 20 % changes of mind, 20 % moving "
      "objects; `static4`: 4 static objects, no change of mind. Scored with the runtime's goal estimator (cap {:g}, "
      "hysteresis {:g}), from the first full 40-sample window on. `angle` is scored on trials with orientation only. "
      "`trajectron`: a Robot Trajectron-style predictor (Song et al. 2024: where the hand's motion ends, a Gaussian mixture "
      "from an LSTM over its last 0.8 s, read at the goals; `intent/trajectron.hpp`), trained in each fold on the other "
      "families' training trials (builds with LibTorch only). "
      "steady switches = switches per trial on trials without a change of mind. `fusion − it`: fusion's pooled TPR minus "
      "the method's on the same trials (fusion/oriented's for `angle`), in points, with a 95 % interval from a paired "
      "bootstrap over the suite's trials (2000 draws): an interval that holds 0 is a difference the choice of trials "
      "can explain.\n\n",
      o.seed, fusionGrid().size(),
      o.train_lstm
          ? fmt::format(" `lstm-dr` (independent sigmoids, binary cross-entropy) and `lstm-softmax` (one logit per object, "
                        "cross-entropy across the candidates; `+filter`: the goal filter on top; `fusion×lstm-softmax`: fusion's "
                        "probabilities times the softmax LSTM's to the power 0.5; `-lp`: the LSTM's log-probabilities low-passed "
                        "over 0.3 s "
                        "first) are trained in each fold on "
                        "the other families only ({} trials per family, both feature modes, window 40, stride 10, at most {} "
                        "epochs, seed {}): domain randomisation over every family and sensor condition but the held-out one.",
                        o.train_trials, o.epochs, o.seed)
          : std::string(),
      intent::kRuntimeGoalEstimate.cap, intent::kRuntimeGoalEstimate.hysteresis);
  std::map<std::string, std::map<std::string, double>> tpr_table;  // suite -> method -> TPR
  std::vector<std::string> suite_order;
  std::vector<std::string> method_order;
  const auto folds =
      static_cast<std::size_t>(std::count_if(families.begin(), families.end(), [&](const Family& f) { return heldOut(f.name); }));
  GridObjectives objectives(threads);  // shared by every fold's selection and the selection on all families
  ProgressBar bar("folds", folds, "folds", o.progress);
  for (std::size_t held = 0; held < families.size(); ++held) {
    if (!heldOut(families[held].name)) continue;
    std::vector<const std::vector<Trial>*> train;
    train.reserve(families.size());
    for (std::size_t j = 0; j < families.size(); ++j)
      if (j != held) train.push_back(&families[j].train);
    const intent::FusionConfig chosen = selectFusion(train, objectives);
    ModelPair dr, softmax;                              // --train-lstm: trained on this fold's training families
    std::optional<intent::TrajectronModel> trajectron;  // trained on this fold's training families
#ifdef INTENTGUIDE_HAVE_TORCH
    {
      std::vector<const Trial*> fold_trials;
      for (const auto* suite : train)
        for (const auto& t : *suite) fold_trials.push_back(&t);
      training::TrajectronTrainConfig tc;
      tc.seed = o.seed;
      tc.progress = false;
      trajectron = training::trainTrajectron(fold_trials, {}, tc);
    }
#endif
#ifdef INTENTGUIDE_HAVE_TORCH
    if (o.train_lstm) {
      std::vector<const std::vector<Trial>*> lstm_train;
      for (std::size_t j = 0; j < families.size(); ++j)
        if (j != held) lstm_train.push_back(&families[j].lstm_train);
      FoldModels trained = trainFoldModels(lstm_train, o);
      dr = std::move(trained.independent);
      softmax = std::move(trained.softmax);
    }
#endif
    nlohmann::ordered_json fold{{"held_out", families[held].name}, {"fusion_selected", describe(chosen)}};
    fold["suites"] = nlohmann::ordered_json::array();
    md += fmt::format("## held out: {}\n\nfusion selected on the others: {}\n\n", families[held].name, describe(chosen));
    md +=
        "| suite | method | TPR pooled | fusion − it [95 % CI] | earliness [s] | switches/trial | steady switches | changes "
        "followed | follow latency [s] |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [suite_name, trials] :
         {std::pair{std::string("mixed"), &families[held].mixed}, std::pair{std::string("static4"), &families[held].static4}}) {
      std::vector<std::pair<std::string, std::vector<intent::TrialScore>>> rows;
      const Wrapper filter = [](std::unique_ptr<intent::Predictor> p) { return intent::makeGoalFilter(std::move(p), {}, kMax); };
      rows.emplace_back("fusion", run([&](bool) { return intent::makeFusion(chosen); }, *trials));
      if (have_models) {
        auto scores = scoreWithWrappers(lstm, {filter}, *trials, threads);
        rows.emplace_back("lstm", std::move(scores[0]));
        rows.emplace_back("lstm+filter", std::move(scores[1]));
      }
      if (dr.ee) {
        auto make = [&](const ModelPair& pair) {
          return [&pair, kMax](bool o2) -> std::unique_ptr<intent::Predictor> {
            return std::make_unique<intent::LstmPredictor>(pair.pick(o2), kMax);
          };
        };
        rows.emplace_back("lstm-dr", run(make(dr), *trials));
        const Wrapper times_fusion = [&](std::unique_ptr<intent::Predictor> p) {
          return intent::makeProduct(intent::makeFusion(chosen), std::move(p), kProductWeight, kMax);
        };
        auto scores = scoreWithWrappers(make(softmax), {filter, times_fusion}, *trials, threads);
        rows.emplace_back("lstm-softmax", std::move(scores[0]));
        rows.emplace_back("lstm-softmax+filter", std::move(scores[1]));
        rows.emplace_back("fusion×lstm-softmax", std::move(scores[2]));
        rows.emplace_back("fusion×lstm-softmax-lp", run(
                                                        [&](bool o2) {
                                                          intent::MethodOptions mo;
                                                          mo.model = &softmax.pick(o2);
                                                          mo.max_objects = kMax;
                                                          mo.fusion = chosen;
                                                          return intent::makeMethod("fusion-lstm", mo);
                                                        },
                                                        *trials));
      }
      rows.emplace_back("bayes", run([](bool) { return intent::makeBayes(); }, *trials));
      rows.emplace_back("javdani", run([](bool) { return intent::makeJavdani(); }, *trials));
      if (trajectron)
        rows.emplace_back("trajectron", run([&](bool) { return intent::makeTrajectron(*trajectron, kMax); }, *trials));
      rows.emplace_back("hmm", run([](bool) { return intent::makeHmm(); }, *trials));
      rows.emplace_back("closing", run([](bool) { return intent::makeClosing(); }, *trials));
      rows.emplace_back("nearest", run([](bool) { return intent::makeNearest(); }, *trials));
      rows.emplace_back("heading", run([](bool) { return intent::makeHeading(); }, *trials));
      rows.emplace_back(kFusionOriented, withOrientation(rows.front().second, *trials));
      rows.emplace_back("angle", run([](bool) { return intent::makeAngle(); }, *trials, true));
      const std::string key = families[held].name + "/" + suite_name;
      suite_order.push_back(key);
      nlohmann::ordered_json suite{{"suite", suite_name}, {"trials", trials->size()}};
      suite["results"] = nlohmann::ordered_json::array();
      std::vector<intent::MethodScore> pooled;
      pooled.reserve(rows.size());
      for (auto& [m, s] : rows) {
        pooled.push_back(intent::poolScores(m, std::move(s)));
        tpr_table[key][m] = pooled.back().tpr_pooled;
      }
      const auto& tprs = tpr_table[key];
      const std::string& family = families[held].name;
      const bool fusion_first = fusionFirst(tprs, family);
      nlohmann::ordered_json beaten_by = nlohmann::ordered_json::object();
      for (const auto& [m, v] : tprs)
        if (rivals(m, family) && v > fusionLikeFor(m, tprs)) beaten_by[m] = v - fusionLikeFor(m, tprs);
      suite["fusion_first"] = fusion_first;
      suite["beaten_by"] = beaten_by;
      const auto pooledOf = [&](const std::string& m) -> const intent::MethodScore& {
        return *std::find_if(pooled.begin(), pooled.end(), [&](const auto& p) { return p.method == m; });
      };
      for (const auto& p : pooled) {
        const std::string& m = p.method;
        const double steady = steadySwitches(p);
        // Fusion (on the same trials) minus this method, with its paired-bootstrap interval.
        const std::string like = m == "angle" ? kFusionOriented : "fusion";
        const bool compared = m != "fusion" && m != kFusionOriented;
        const Interval d = compared ? intent::pairedBootstrap(pooledOf(like), p, 2000, o.seed) : Interval{};
        if (std::find(method_order.begin(), method_order.end(), m) == method_order.end()) method_order.push_back(m);
        suite["results"].push_back({{"method", m},
                                    {"trials", p.trials},
                                    {"tpr_pooled", p.tpr_pooled},
                                    {"earliness_s", p.earliness_s},
                                    {"switches_per_trial", p.switches_per_trial},
                                    {"switches_per_steady_trial", steady},
                                    {"goal_changes", p.goal_changes},
                                    {"goal_changes_followed", p.goal_changes_followed},
                                    {"follow_latency_median_s", p.switch_latency_median_s}});
        if (compared) suite["results"].back()["fusion_minus"] = {{"against", like}, {"diff", d.value}, {"ci95", {d.lo, d.hi}}};
        const bool bold = m == "fusion" ? fusion_first : beaten_by.contains(m);
        md += fmt::format("| {} | {} | {}{:.1f}%{} | {} | {:.2f} | {:.2f} | {:.2f} | {} / {} | {} |\n", suite_name, m,
                          bold ? "**" : "", 100 * p.tpr_pooled, bold ? "**" : "",
                          compared ? fmt::format("{:+.1f} [{:+.1f}, {:+.1f}]", 100 * d.value, 100 * d.lo, 100 * d.hi) : "",
                          p.earliness_s, p.switches_per_trial, steady, p.goal_changes_followed, p.goal_changes,
                          p.goal_changes_followed ? fmt::format("{:.2f}", p.switch_latency_median_s) : "-");
      }
      fold["suites"].push_back(suite);
    }
    md += "\n";
    summary["folds"].push_back(fold);
    bar.tick();
  }
  bar.finish();
  // Overview table and the parameters selected on every family (what ships).
  std::vector<const std::vector<Trial>*> all;
  all.reserve(families.size());
  for (const auto& f : families) all.push_back(&f.train);
  const intent::FusionConfig on_all = selectFusion(all, objectives);
  summary["fusion_selected_on_all_families"] = describe(on_all);
  std::string table = "| held-out suite | " + fmt::format("{}", fmt::join(method_order, " | ")) + " |\n|---|";
  for (std::size_t i = 0; i < method_order.size(); ++i) table += "---|";
  table += "\n";
  int fusion_first = 0;
  for (const auto& key : suite_order) {
    const auto& tprs = tpr_table[key];
    const std::string family = key.substr(0, key.find('/'));
    const bool first = fusionFirst(tprs, family);
    fusion_first += first ? 1 : 0;
    table += "| " + key + " |";
    for (const auto& m : method_order) {
      const double v = tprs.count(m) ? tprs.at(m) : 0.0;
      const bool bold = m == "fusion" ? first : rivals(m, family) && v > fusionLikeFor(m, tprs);
      table += bold ? fmt::format(" **{:.1f}** |", 100 * v) : fmt::format(" {:.1f} |", 100 * v);
    }
    table += "\n";
  }
  summary["fusion_first_on_suites"] = fusion_first;
  summary["suites"] = suite_order.size();
  const std::string head = fmt::format(
      "## Overview: pooled TPR [%] on each held-out family\n\n{}\n`fusion` is first (or tied) on {} of {} held-out "
      "suites, like for like: against every method trained or tuned without the held-out family (not the shipped "
      "`lstm`, `lstm+filter`, which have seen it, but for joystick), and against `angle` on the same trials (`{}`: fusion on the "
      "trials "
      "with orientation). Bold: a method that beats fusion so; fusion where none does. Selected on all families (the "
      "shipped defaults follow it but for `w_near`, kept at 2 by the robustness suites: README): {}.\n\n![TPR per held-out "
      "suite](generalization.svg)\n\n",
      table, fusion_first, suite_order.size(), kFusionOriented, describe(on_all));
  md.insert(md.find("## held out"), head);

  report::Figure fig(1, 1500, 420);
  report::Panel panel("Pooled TPR on the held-out family (leave-one-family-out)", "held-out suite", "TPR pooled [%]");
  const double width = 0.8 / static_cast<double>(method_order.size());
  for (std::size_t m = 0; m < method_order.size(); ++m) {
    for (std::size_t s = 0; s < suite_order.size(); ++s) {
      const double x0 = static_cast<double>(s) - 0.4 + width * static_cast<double>(m);
      panel.rect(x0, 0, x0 + width * 0.9, 100 * tpr_table[suite_order[s]][method_order[m]],
                 report::paletteColor(static_cast<int>(m)), s == 0 ? method_order[m] : std::string());
    }
  }
  for (std::size_t s = 0; s < suite_order.size(); ++s)  // under the bars, staggered so that neighbours do not overlap
    panel.text(static_cast<double>(s) - 0.4, s % 2 == 0 ? -6 : -13, suite_order[s]);
  panel.setLimits(-0.6, static_cast<double>(suite_order.size()) - 0.4, -16, 160);  // the legend's room at the top
  fig.add(std::move(panel));
  fig.save((out / "generalization.svg").string());
  std::ofstream(out / "summary.json") << summary.dump(2) << "\n";
  std::ofstream(out / "summary.md") << md;
  if (o.print) fmt::print("{}", md);
  return 0;
}

}  // namespace intentguide::experiments
