#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../intent/reference_lstm.hpp"
#include "../support/sim_trials.hpp"
#include "intentguide/intent/engine.hpp"
#include "intentguide/intent/evaluation.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/intent/trajectron.hpp"
#include "intentguide/training/dataset.hpp"
#include "intentguide/training/trainer.hpp"

using namespace intentguide;
using namespace intentguide::intent;

namespace {

std::vector<float> transposed(const std::vector<double>& v, int rows, int cols) {  // (rows, cols) -> (cols, rows)
  std::vector<float> t(v.size());
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      t[static_cast<std::size_t>(c * rows + r)] = static_cast<float>(v[static_cast<std::size_t>(r * cols + c)]);
  return t;
}

// A small network that trains in seconds (the tests' budget), seeded like any other.
training::TrainConfig smallNetwork(int epochs) {
  training::TrainConfig tc;
  tc.epochs = epochs;
  tc.learning_rate = 3e-3;
  tc.lstm1 = 24;
  tc.lstm2 = 12;
  tc.dense = 8;
  tc.progress = false;
  return tc;
}

}  // namespace

TEST(TorchGolden, EngineEqualsLibTorchOnTheThesisNetwork) {
  Rng rng(77);
  const Network net = randomThesisNetwork(rng, 2);
  std::vector<float> x(7 * 40 * 2);
  for (auto& v : x) v = static_cast<float>(rng.uniform(-2, 2));
  const std::vector<float> torch_out = training::torchForward(net, x.data(), 7, 40);
  InferenceEngine engine(std::make_shared<const Network>(net), 7, 40);
  std::vector<float> out(7);
  ASSERT_EQ(engine.forward(x.data(), 7, 40, out.data()), EngineStatus::Ok);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(out[static_cast<std::size_t>(i)], torch_out[static_cast<std::size_t>(i)], 1e-5) << i;
}

// tests/data/torch_golden.json: written by tools/golden/torch_golden.py with Debian's python3-torch.
TEST(TorchGolden, EngineEqualsPythonTorchGoldenFile) {
  std::ifstream in(std::string(INTENTGUIDE_TEST_DATA) + "/torch_golden.json");
  ASSERT_TRUE(in);
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& w = j.at("weights");
  auto W = [&](const char* k) { return w.at(k).get<std::vector<double>>(); };
  auto lstm = [&](const char* p, int in_size, int units, bool seq) {
    LstmLayer l;
    l.input = in_size;
    l.units = units;
    l.kernel = transposed(W((std::string(p) + ".weight_ih_l0").c_str()), 4 * units, in_size);
    l.recurrent = transposed(W((std::string(p) + ".weight_hh_l0").c_str()), 4 * units, units);
    const auto bi = W((std::string(p) + ".bias_ih_l0").c_str()), bh = W((std::string(p) + ".bias_hh_l0").c_str());
    for (std::size_t i = 0; i < bi.size(); ++i) l.bias.push_back(static_cast<float>(bi[i] + bh[i]));
    l.return_sequences = seq;
    return l;
  };
  auto dense = [&](const char* p, int in_size, int units, Activation a) {
    DenseLayer d;
    d.input = in_size;
    d.units = units;
    d.kernel = transposed(W((std::string(p) + ".weight").c_str()), units, in_size);
    for (double b : W((std::string(p) + ".bias").c_str())) d.bias.push_back(static_cast<float>(b));
    d.activation = a;
    return d;
  };
  auto net = std::make_shared<const Network>(
      2, std::vector<Layer>{lstm("l1", 2, 16, true), lstm("l2", 16, 8, false), dense("f1", 8, 4, Activation::Tanh),
                            dense("f2", 4, 1, Activation::Sigmoid)});
  const auto x64 = j.at("input").get<std::vector<double>>();
  const std::vector<float> x(x64.begin(), x64.end());
  const auto expected = j.at("output").get<std::vector<double>>();
  InferenceEngine engine(net, 5, 40);
  std::vector<float> out(5);
  ASSERT_EQ(engine.forward(x.data(), 5, 40, out.data()), EngineStatus::Ok);
  double spread = 0;
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(out[static_cast<std::size_t>(i)], expected[static_cast<std::size_t>(i)], 1e-5) << i;
    spread = std::max(spread, std::abs(expected[static_cast<std::size_t>(i)] - expected[0]));
  }
  EXPECT_GT(spread, 0.01) << "the golden outputs differ between inputs";
}

TEST(Dataset, SplitIsByTrialAndLabelsMarkTheGoal) {
  const auto trials = intentguide::testing_support::simulatedTrials("training", "expert", 10, 5);
  training::DatasetConfig c;
  c.window = 20;
  c.stride = 5;
  const training::Dataset d = training::buildDataset(trials, c);
  EXPECT_EQ(d.train_trials.size() + d.validation_trials.size(), 10u);
  EXPECT_EQ(d.validation_trials.size(), 2u);
  for (const auto& v : d.validation_trials)
    for (const auto& t : d.train_trials) EXPECT_NE(v, t) << "a trial on both sides";
  EXPECT_NEAR(d.positive_fraction, 0.25, 1e-9) << "one goal among 4 objects per row";
  EXPECT_EQ(d.train.x.size(), d.train.count() * 20 * 2);
  EXPECT_GT(d.stddev[0], 0.0f);
  EXPECT_GT(d.mean[1], 0.0f);
  EXPECT_THROW((void)training::buildDataset(std::vector<Trial>{trials[0]}, c), std::invalid_argument);
}

TEST(Trainer, LearnsBetterThanChanceAndIsReproducibleFromItsSeed) {
  auto trials = intentguide::testing_support::simulatedTrials("training", "expert", 12, 9);
  training::DatasetConfig dc;
  dc.window = 20;
  dc.stride = 6;
  const training::Dataset d = training::buildDataset(trials, dc);
  training::TrainConfig tc = smallNetwork(10);
  training::TrainReport r1, r2;
  const IntentModel a = training::train(d, dc, tc, &r1);
  const IntentModel b = training::train(d, dc, tc, &r2);
  EXPECT_EQ(serialiseModel(a), serialiseModel(b)) << "same seed, same model";
  // Always predicting the 25 % base rate gives BCE 0.562.
  EXPECT_LT(r1.best_val_loss, 0.55);
  ASSERT_TRUE(std::isfinite(r1.best_val_loss));
  // The exported model runs in the engine and agrees with LibTorch.
  LstmPredictor p(a, 4);
  const TrialScore s = evaluateTrial(p, trials[0], {100.0, 20, {}});
  EXPECT_GT(s.scored_rows, 0);
  std::vector<float> x(3 * 20 * 2, 0.3f);
  const auto t = training::torchForward(*a.network, x.data(), 3, 20);
  InferenceEngine e(a.network, 3, 20);
  std::vector<float> o(3);
  e.forward(x.data(), 3, 20, o.data());
  EXPECT_NEAR(o[0], t[0], 1e-5);
}

TEST(Dataset, SequencesKeepWholeTrialsWithPerSampleLabelsAndTheSameSplit) {
  const auto trials = intentguide::testing_support::simulatedTrials("training", "expert", 10, 5);
  training::DatasetConfig c;
  const training::SequenceDataset s = training::buildSequenceDataset(trials, c);
  const training::Dataset w = training::buildDataset(trials, c);
  EXPECT_EQ(s.train_trials, w.train_trials) << "same split by trial";
  EXPECT_EQ(s.validation_trials, w.validation_trials);
  EXPECT_EQ(s.train.count(), 8u * 4u);  // one sequence per object of every training trial
  EXPECT_NEAR(s.positive_fraction, 0.25, 1e-9);
  std::size_t samples = 0;
  for (std::size_t i = 0; i < s.train.count(); ++i) {
    EXPECT_EQ(s.train.offset[i], samples);
    samples += s.train.length[i];
  }
  EXPECT_EQ(samples, s.train.samples());
  EXPECT_EQ(s.train.x.size(), 2 * samples);
  // Exactly one object is the goal at every labelled row of a trial.
  for (std::size_t t = 0; t < s.train.length[0]; ++t) {
    float goals = 0;
    for (std::size_t k = 0; k < 4; ++k) goals += std::max(s.train.y[s.train.offset[k] + t], 0.0f);
    EXPECT_EQ(goals, 1.0f) << t;
  }
}

// Truncated BPTT over whole trials: learns, is reproducible, and its exported per-sample
// network stepped by the engine equals LibTorch's windowed forward over the same prefix.
TEST(Trainer, StreamingLearnsIsReproducibleAndStepsInTheEngine) {
  auto trials = intentguide::testing_support::simulatedTrials("training", "expert", 12, 9);
  training::DatasetConfig dc;
  dc.window = 20;
  const training::SequenceDataset d = training::buildSequenceDataset(trials, dc);
  training::TrainConfig tc = smallNetwork(8);
  tc.tbptt = 40;
  tc.stream_batch = 8;
  training::TrainReport r1, r2;
  const IntentModel a = training::trainStreaming(d, dc, tc, &r1);
  const IntentModel b = training::trainStreaming(d, dc, tc, &r2);
  EXPECT_EQ(serialiseModel(a), serialiseModel(b)) << "same seed, same model";
  EXPECT_TRUE(a.streaming);
  EXPECT_EQ(parseModel(serialiseModel(a), "mem").streaming, true);
  EXPECT_LT(r1.best_val_loss, 0.55);  // the 25 % base rate gives BCE 0.562
  LstmPredictor p(a, 4);
  EXPECT_EQ(p.name(), "lstm-stream");
  const TrialScore s = evaluateTrial(p, trials[0], {100.0, 20, {}});
  EXPECT_GT(s.scored_rows, 0);
  // 30 engine steps == LibTorch over the 30-sample prefix (the last LSTM's last step).
  std::vector<Layer> layers = a.network->layers();
  std::get<LstmLayer>(layers[1]).return_sequences = false;
  const Network windowed(2, layers);
  Rng rng(2);
  std::vector<float> x(3 * 30 * 2);
  for (auto& v : x) v = static_cast<float>(rng.uniform(-1.5, 1.5));
  const auto t = training::torchForward(windowed, x.data(), 3, 30);
  InferenceEngine e(a.network, 3, 1);
  std::vector<float> frame(6), o(3);
  for (int step = 0; step < 30; ++step) {
    for (int n = 0; n < 3; ++n) std::copy_n(x.data() + (n * 30 + step) * 2, 2, frame.data() + n * 2);
    ASSERT_EQ(e.step(frame.data(), 3, o.data()), EngineStatus::Ok);
  }
  for (int n = 0; n < 3; ++n) EXPECT_NEAR(o[static_cast<std::size_t>(n)], t[static_cast<std::size_t>(n)], 1e-5) << n;
}

// Windows of one instant form a group: one window per object, exactly one the goal, for any N.
TEST(Dataset, GroupsHoldOneWindowPerObjectAndOneGoal) {
  auto trials = intentguide::testing_support::simulatedTrials("training", "expert", 4, 5);  // 4 objects
  for (auto& t : intentguide::testing_support::simulatedTrials("objects3", "expert", 4, 6)) trials.push_back(std::move(t));
  training::DatasetConfig c;
  c.window = 20;
  c.stride = 5;
  const training::Dataset d = training::buildDataset(trials, c);
  ASSERT_FALSE(d.train.groups.empty());
  std::size_t windows = 0, threes = 0, fours = 0;
  for (std::size_t g = 0; g < d.train.groups.size(); ++g) {
    EXPECT_EQ(d.train.groups[g], windows);
    const std::size_t n = d.train.groupSize(g);
    threes += n == 3;
    fours += n == 4;
    float goals = 0;
    for (std::size_t j = 0; j < n; ++j) goals += d.train.y[windows + j];
    EXPECT_EQ(goals, 1.0f) << g;
    windows += n;
  }
  EXPECT_EQ(windows, d.train.count());
  EXPECT_GT(threes, 0u);
  EXPECT_GT(fours, 0u);
  const training::SequenceDataset s = training::buildSequenceDataset(trials, c);
  ASSERT_EQ(s.train.trials.size(), s.train_trials.size());
  std::size_t sequences = 0;
  for (std::size_t g = 0; g < s.train.trials.size(); ++g) sequences += s.train.trialSize(g);
  EXPECT_EQ(sequences, s.train.count());
}

// Cross-entropy across the candidates (3- and 4-object trials in one batch): learns below the
// uniform guess, reproducible, a linear head, the file says "softmax", and the predictor's
// probabilities are the softmax of the engine's logits.
TEST(Trainer, SoftmaxAcrossCandidatesLearnsForAnyObjectCount) {
  auto trials = intentguide::testing_support::simulatedTrials("training", "expert", 8, 9);
  for (auto& t : intentguide::testing_support::simulatedTrials("objects3", "expert", 6, 10)) trials.push_back(std::move(t));
  training::DatasetConfig dc;
  dc.window = 20;
  dc.stride = 6;
  const training::Dataset d = training::buildDataset(trials, dc);
  double uniform = 0;  // the loss of the uniform guess: mean ln N over the validation groups
  for (std::size_t g = 0; g < d.validation.groups.size(); ++g)
    uniform += std::log(static_cast<double>(d.validation.groupSize(g)));
  uniform /= static_cast<double>(d.validation.groups.size());
  training::TrainConfig tc = smallNetwork(8);
  tc.objective = training::Objective::Softmax;
  training::TrainReport r1, r2;
  const IntentModel a = training::train(d, dc, tc, &r1);
  const IntentModel b = training::train(d, dc, tc, &r2);
  EXPECT_EQ(serialiseModel(a), serialiseModel(b)) << "same seed, same model";
  EXPECT_LT(r1.best_val_loss, 0.85 * uniform) << "uniform guess " << uniform;
  EXPECT_GT(r1.best_val_accuracy, 0.5);
  EXPECT_EQ(a.scores, IntentModel::Scores::Softmax);
  EXPECT_EQ(std::get<DenseLayer>(a.network->layers().back()).activation, Activation::Linear);
  EXPECT_NE(serialiseModel(a).find("\"scores\":\"softmax\""), std::string::npos);
  EXPECT_EQ(parseModel(serialiseModel(a), "mem").scores, IntentModel::Scores::Softmax);
  // Predictor = softmax over the engine's logits of the same window.
  LstmPredictor p(a, 4);
  const auto unseen = intentguide::testing_support::simulatedTrials("training", "expert", 6, 77);
  const MethodScore ms = evaluateMethod(p, unseen, {100.0, 20, {}});
  EXPECT_GT(ms.tpr_pooled, 0.4) << "4 objects: chance 0.25";
  p.reset(3);
  std::vector<Eigen::Vector3d> objects{{0.5, -0.2, 0.05}, {0.5, 0.0, 0.05}, {0.5, 0.2, 0.05}};
  double probs[3];
  bool ready = false;
  for (int i = 0; i < 25; ++i) {
    Sample smp;
    smp.t = 0.01 * i;
    smp.ee = Eigen::Vector3d(0.2 + 0.004 * i, 0.05, 0.3);
    smp.objects = objects.data();
    smp.count = 3;
    ready = p.update(smp, probs);
  }
  ASSERT_TRUE(ready);
  EXPECT_NEAR(probs[0] + probs[1] + probs[2], 1.0, 1e-9);
  EXPECT_GT(std::abs(probs[0] - probs[2]), 1e-4) << "not the uniform fallback";
}

TEST(Trainer, StreamingSoftmaxLearnsAcrossEachTrialsObjects) {
  auto trials = intentguide::testing_support::simulatedTrials("training", "expert", 10, 9);
  for (auto& t : intentguide::testing_support::simulatedTrials("objects3", "expert", 4, 10)) trials.push_back(std::move(t));
  training::DatasetConfig dc;
  dc.window = 20;
  const training::SequenceDataset d = training::buildSequenceDataset(trials, dc);
  training::TrainConfig tc = smallNetwork(6);
  tc.tbptt = 40;
  tc.stream_batch = 8;
  tc.objective = training::Objective::Softmax;
  training::TrainReport r;
  const IntentModel a = training::trainStreaming(d, dc, tc, &r);
  EXPECT_TRUE(a.streaming);
  EXPECT_EQ(a.scores, IntentModel::Scores::Softmax);
  EXPECT_LT(r.best_val_loss, 0.85 * std::log(4.0));  // at most ln 4 for the uniform guess
  LstmPredictor p(a, 4);
  const MethodScore ms =
      evaluateMethod(p, intentguide::testing_support::simulatedTrials("training", "expert", 6, 77), {100.0, 20, {}});
  EXPECT_GT(ms.tpr_pooled, 0.4) << "4 objects: chance 0.25";
}

// The Robot Trajectron-style baseline's trainer: the validation NLL LibTorch reports equals
// the one our engine and mixture reading give on the same examples (the export's layouts,
// the head's meaning), it beats a Gaussian fitted to the endpoints regardless of the motion,
// the same seed gives the same network, and the predictor finds the goals of unseen trials.
TEST(Trainer, TrajectronLearnsWhereReachesEndAndReadsLikeLibTorch) {
  const auto trials = intentguide::testing_support::simulatedTrials("training", "expert", 40, 21);
  std::vector<const Trial*> ptrs;
  for (const auto& t : trials) ptrs.push_back(&t);
  const TrajectronConfig c;
  training::TrajectronTrainConfig tc;
  tc.epochs = 60;
  tc.patience = 10;
  tc.stride_s = 0.02;
  tc.progress = false;
  training::TrainReport r1, r2;
  const TrajectronModel a = training::trainTrajectron(ptrs, c, tc, &r1);
  const TrajectronModel b = training::trainTrajectron(ptrs, c, tc, &r2);
  EXPECT_EQ(r1.best_val_loss, r2.best_val_loss);
  EXPECT_EQ(std::get<DenseLayer>(a.network->layers().back()).bias, std::get<DenseLayer>(b.network->layers().back()).bias);

  std::vector<float> x, y;  // the validation examples: every fifth trial
  for (std::size_t i = 4; i < trials.size(); i += 5) trajectronExamples(trials[i], c, tc.stride_s, x, y);
  const auto n = static_cast<int>(y.size() / 3);
  ASSERT_GT(n, 20);
  InferenceEngine engine(a.network, 1, c.history);
  TrajectronConfig no_window = c;
  no_window.goal_window = 0;
  std::vector<float> head(static_cast<std::size_t>(c.components) * kTrajectronComponentOutputs);
  double nll = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(engine.forward(x.data() + static_cast<std::ptrdiff_t>(i) * c.history * 9, 1, c.history, head.data()),
              EngineStatus::Ok);
    // The target as a goal seen from the origin, in endpoint_scale units.
    const Eigen::Vector3d target = c.endpoint_scale * Eigen::Vector3d(y[3 * i], y[3 * i + 1], y[3 * i + 2]).cast<double>();
    double ld = 0;
    trajectronGoalLogDensity(head.data(), no_window, Eigen::Vector3d::Zero(), &target, 1, &ld);
    nll -= ld - 1.5 * std::log(2 * M_PI);
    const Eigen::Vector3d u = target / c.endpoint_scale;
    mean += u;
    sq += u.cwiseProduct(u);
  }
  nll /= n;
  EXPECT_NEAR(nll, r1.best_val_loss, 1e-3 * std::max(1.0, std::abs(nll)));
  mean /= n;
  const Eigen::Vector3d var = sq / n - mean.cwiseProduct(mean);
  const double gaussian_nll = 0.5 * (var.array().log().sum() + 3 * (1 + std::log(2 * M_PI)));
  EXPECT_LT(r1.best_val_loss, gaussian_nll - 1.0) << "no better than ignoring the motion";

  const auto unseen = intentguide::testing_support::simulatedTrials("training", "expert", 6, 77);
  std::vector<TrialScore> scores;
  for (const auto& t : unseen) {
    auto p = makeTrajectron(a, 8);
    scores.push_back(evaluateTrial(*p, t));
  }
  EXPECT_GT(poolScores("trajectron", scores).tpr_pooled, 0.5) << "4 objects: chance is 0.25";
  EXPECT_THROW((void)training::trainTrajectron({ptrs.front()}, c, tc), std::invalid_argument);
}
