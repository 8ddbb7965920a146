#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "../support/sim_trials.hpp"
#include "intentguide/intent/evaluation.hpp"
#include "intentguide/intent/predictor.hpp"

using namespace intentguide;
using namespace intentguide::intent;

TEST(GoalEstimator, CapsTheTopAndAppliesHysteresis) {
  GoalEstimator e({0.99, 0.2});
  double p[3] = {0.999, 0.0005, 0.0005};
  EXPECT_EQ(e.update(p, 3), 0);
  EXPECT_DOUBLE_EQ(p[0], 0.99);
  EXPECT_NEAR(p[1] + p[2], 0.01, 1e-12);
  double q[3] = {0.45, 0.55, 0.0};
  EXPECT_EQ(e.update(q, 3), 0) << "0.55 does not beat 0.45 by 0.2";
  double r[3] = {0.3, 0.7, 0.0};
  EXPECT_EQ(e.update(r, 3), 1);
  EXPECT_EQ(e.switches(), 1);
}

TEST(Baselines, InformedMethodsBeatNearestObjectOnSimulatedReaches) {
  const auto trials = intentguide::testing_support::simulatedTrials("training", "expert", 16, 31);
  auto nearest = makeNearest();
  auto bayes = makeBayes();
  auto hmm = makeHmm();
  auto closing = makeClosing();
  const double tn = evaluateMethod(*nearest, trials).tpr_pooled;
  const double tb = evaluateMethod(*bayes, trials).tpr_pooled;
  const double th = evaluateMethod(*hmm, trials).tpr_pooled;
  const double tc = evaluateMethod(*closing, trials).tpr_pooled;
  EXPECT_GT(tb, tn);
  EXPECT_GT(th, tn);
  EXPECT_GT(tc, tn);
  for (double t : {tn, tb, th, tc}) {
    EXPECT_GT(t, 0.3) << "better than chance (0.25)";
    EXPECT_LE(t, 1.0);
  }
}

// tests/data/javdani_golden.json: the peers' algorithm (ada_assistance_policy's Huber policy
// and goal predictor, as Gottardi et al.'s improved-apf runs it), written in Python from its
// description by tools/golden/javdani_golden.py: 600 samples at 100 Hz, a hand heading to goal 1
// that bends to goal 0 and rests 3 cm from it (the cap of 0.99 engages there).
TEST(Javdani, MatchesThePublishedAlgorithmSampleBySample) {
  std::ifstream in(std::string(INTENTGUIDE_TEST_DATA) + "/javdani_golden.json");
  ASSERT_TRUE(in) << "tests/data/javdani_golden.json";
  const auto golden = nlohmann::json::parse(in);
  std::vector<Eigen::Vector3d> goals;
  for (const auto& g : golden.at("goals")) goals.emplace_back(g[0].get<double>(), g[1].get<double>(), g[2].get<double>());
  const int n = static_cast<int>(goals.size());
  auto javdani = makeJavdani();
  javdani->reset(n);
  std::vector<double> p(static_cast<std::size_t>(n));
  double worst = 0, top = 0;
  const auto& ts = golden.at("t");
  ASSERT_EQ(ts.size(), 600U);
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const auto& e = golden.at("ee")[i];
    const Sample s{ts[i].get<double>(),
                   {e[0].get<double>(), e[1].get<double>(), e[2].get<double>()},
                   Eigen::Quaterniond::Identity(),
                   false,
                   goals.data(),
                   n};
    EXPECT_EQ(javdani->update(s, p.data()), i > 0);
    for (int k = 0; k < n; ++k)
      worst = std::max(worst, std::abs(p[static_cast<std::size_t>(k)] - golden.at("p")[i][k].get<double>()));
    top = std::max(top, p[0]);
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(top, 0.99, 1e-12) << "the rest by goal 0 reaches the cap";
  EXPECT_NEAR(p[0], 0.99, 1e-12);
}

TEST(Javdani, AHandRestingByAGoalGainsItWithTimeUpToTheCapAndFarFromAllNone) {
  const std::vector<Eigen::Vector3d> goals{{0.5, 0.0, 0.1}, {0.5, 0.4, 0.1}, {0.2, -0.3, 0.1}};
  auto javdani = makeJavdani();
  std::vector<double> p(3);
  javdani->reset(3);
  double last = 1.0 / 3;
  for (int i = 0; i < 1500; ++i) {  // 3 cm over goal 0, standing: only the per-update cost speaks
    javdani->update({i * 0.01, {0.5, 0.0, 0.13}, Eigen::Quaterniond::Identity(), false, goals.data(), 3}, p.data());
    ASSERT_GE(p[0], last - 1e-15) << "sample " << i;
    ASSERT_LE(p[0], 0.99 + 1e-12);
    last = p[0];
  }
  // Each update gains 0.01·(1.6 − (15·0.03 + 0.1)) = 0.0105 nats: 0.99 after about 5 s.
  EXPECT_NEAR(p[0], 0.99, 1e-12);
  EXPECT_NEAR(p[1], p[2], 1e-12);
  javdani->reset(3);
  for (int i = 0; i < 500; ++i)  // resting 30 cm or more from every goal: every cost is the same
    javdani->update({i * 0.01, {0.5, 0.0, 0.6}, Eigen::Quaterniond::Identity(), false, goals.data(), 3}, p.data());
  for (double v : p) EXPECT_NEAR(v, 1.0 / 3, 1e-12);
}

TEST(Evaluation, PerfectOracleScoresOneAndEarlinessIsTheFirstScoredSample) {
  // A predictor that reads the answer from the closest object at the end: on a straight reach
  // to object 0 along a line away from object 1, bayes is right from the first scored row.
  Trial t;
  t.num_objects = 2;
  for (int i = 0; i < 200; ++i) {
    t.t.push_back(i * 0.01);
    t.ee_position.emplace_back(0.002 * i, 0, 0.3);
    t.goal.push_back(0);
    t.object_position.emplace_back(1.0, 0, 0.3);
    t.object_position.emplace_back(-1.0, 0, 0.3);
  }
  auto bayes = makeBayes();
  const TrialScore s = evaluateTrial(*bayes, t);
  EXPECT_EQ(s.scored_rows, 200 - 39);
  EXPECT_EQ(s.correct_rows, s.scored_rows);
  EXPECT_DOUBLE_EQ(s.tpr, 1.0);
  EXPECT_TRUE(s.settled);
  EXPECT_NEAR(s.earliness, 0.39, 1e-9);
}

// A 2 Hz tracker: the hand sits by object 0 up to the row at 1.0 s and by object 1 from the row
// at 1.5 s on; the label is object 1 throughout. Scored on the 100 Hz grid, linear resampling
// moves the hand toward object 1 before the row that shows it there (nearest is right from
// 1.25 s), the hold does not: nearest is right from 1.5 s, what a loop reading the latest pose
// would predict.
TEST(Evaluation, HoldResamplingScoresWhatACausalLoopSees) {
  Trial t;
  t.num_objects = 2;
  for (int i = 0; i <= 6; ++i) {
    t.t.push_back(0.5 * i);
    t.ee_position.emplace_back(i <= 2 ? -0.4 : 0.4, 0, 0.3);
    t.goal.push_back(1);
    t.object_position.emplace_back(-0.5, 0, 0.3);
    t.object_position.emplace_back(0.5, 0, 0.3);
  }
  EvaluationConfig c;
  c.window = 1;
  auto nearest = makeNearest();
  const TrialScore linear = evaluateTrial(*nearest, t, c);
  c.resample = Resample::Hold;
  const TrialScore hold = evaluateTrial(*nearest, t, c);
  ASSERT_EQ(hold.scored_rows, 301);  // 0 … 3 s at 100 Hz
  EXPECT_EQ(linear.scored_rows, 301);
  EXPECT_EQ(hold.correct_rows, 151);         // from the row at 1.5 s on
  EXPECT_NEAR(linear.correct_rows, 176, 1);  // from 1.25 s, where the line crosses the midpoint
  EXPECT_EQ(hold.switches, linear.switches);
}

// TPR over normalised time: a straight reach to object 0 whose label names object 1 for the
// first half of its scored rows (and no goal for a few rows): bayes, right about the motion from
// the start, is wrong in the first five tenths and right in the last five.
TEST(Evaluation, TprOverNormalisedTimeSplitsEachTrialIntoTenths) {
  Trial t;
  t.num_objects = 2;
  const int rows = 239, first = 39;  // 200 scored rows: 20 per tenth
  for (int i = 0; i < rows; ++i) {
    t.t.push_back(i * 0.01);
    t.ee_position.emplace_back(0.002 * i, 0, 0.3);
    t.goal.push_back(i < first + 100 ? 1 : 0);
    t.object_position.emplace_back(1.0, 0, 0.3);
    t.object_position.emplace_back(-1.0, 0, 0.3);
  }
  for (int i = 200; i < 205; ++i) t.goal[static_cast<std::size_t>(i)] = -1;  // tenth index 8 (rows 199-218): 15 scored
  auto bayes = makeBayes();
  const TrialScore s = evaluateTrial(*bayes, t);
  for (std::size_t b = 0; b < kTimeSpans; ++b) {
    EXPECT_EQ(s.span_rows[b], b == 8 ? 15 : 20) << "tenth " << b;
    EXPECT_EQ(s.span_correct[b], b < 5 ? 0 : s.span_rows[b]) << "tenth " << b;
  }
  EXPECT_EQ(s.scored_rows, 195);
  // Pooled over a second trial that is right throughout: each tenth is the mean of the two.
  Trial right = t;
  std::fill(right.goal.begin(), right.goal.end(), 0);
  const MethodScore m = evaluateMethod(*bayes, {t, right});
  for (std::size_t b = 0; b < kTimeSpans; ++b) EXPECT_DOUBLE_EQ(m.tpr_by_span[b], b < 5 ? 0.5 : 1.0) << "tenth " << b;
  // Too short to split (no row past the first scored one): no tenth counts.
  Trial short_trial = t;
  short_trial.t.resize(40);
  short_trial.ee_position.resize(40);
  short_trial.goal.resize(40);
  short_trial.object_position.resize(80);
  const TrialScore none = evaluateTrial(*bayes, short_trial);
  EXPECT_EQ(none.scored_rows, 1);
  for (std::size_t b = 0; b < kTimeSpans; ++b) EXPECT_EQ(none.span_rows[b], 0);
}

// Paired bootstrap of the pooled-TPR difference over trials, against the binomial law of the
// resampled trials (a method wrong on k of n trials that another gets right).
TEST(Evaluation, PairedBootstrapIntervalFollowsTheTrialsThatDiffer) {
  auto trials = [](const std::vector<int>& correct) {
    std::vector<TrialScore> out;
    for (std::size_t i = 0; i < correct.size(); ++i) {
      TrialScore s;
      s.source = "trial_" + std::to_string(i);
      s.scored_rows = 100;
      s.correct_rows = correct[i];
      out.push_back(s);
    }
    return out;
  };
  const std::vector<int> all(40, 100);
  std::vector<int> ten_wrong = all, one_better = all;
  for (int i = 0; i < 10; ++i) ten_wrong[static_cast<std::size_t>(4 * i)] = 0;
  one_better[7] = 0;
  const MethodScore a = poolScores("a", trials(all));
  // The same scores: no difference, whatever is drawn.
  const Interval same = pairedBootstrap(a, poolScores("b", trials(all)));
  EXPECT_EQ(same.value, 0.0);
  EXPECT_EQ(same.lo, 0.0);
  EXPECT_EQ(same.hi, 0.0);
  EXPECT_EQ(same.sign(), 0);
  // Wrong on 10 of 40 trials: diff 0.25; each draw is Binomial(40, 1/4)/40, whose 2.5 / 97.5 %
  // quantiles are 5/40 and 16/40 (2000 draws: within one trial of them).
  const Interval ten = pairedBootstrap(a, poolScores("b", trials(ten_wrong)));
  EXPECT_DOUBLE_EQ(ten.value, 0.25);
  EXPECT_NEAR(ten.lo, 5.0 / 40, 1.01 / 40);
  EXPECT_NEAR(ten.hi, 16.0 / 40, 1.01 / 40);
  EXPECT_EQ(ten.sign(), 1);
  EXPECT_EQ(pairedBootstrap(poolScores("b", trials(ten_wrong)), a).sign(), -1);
  // One trial makes the whole difference: draws without it (36 % of them) give 0, so the
  // interval holds 0.
  const Interval one = pairedBootstrap(a, poolScores("b", trials(one_better)));
  EXPECT_NEAR(one.value, 0.025, 1e-12);
  EXPECT_EQ(one.lo, 0.0);
  EXPECT_GT(one.hi, 0.025);
  EXPECT_EQ(one.sign(), 0);
  // Deterministic for a seed; other trials are refused.
  const Interval again = pairedBootstrap(a, poolScores("b", trials(ten_wrong)));
  EXPECT_EQ(again.lo, ten.lo);
  EXPECT_EQ(again.hi, ten.hi);
  EXPECT_THROW((void)pairedBootstrap(a, poolScores("b", trials(std::vector<int>(39, 100)))), std::invalid_argument);
  auto renamed = trials(all);
  renamed[3].source = "elsewhere";
  EXPECT_THROW((void)pairedBootstrap(a, poolScores("b", renamed)), std::invalid_argument);
}

// A reach toward object 0 that turns to object 1 at 1.5 s: the switch latency is the time from
// the label change until the prediction is on object 1 and stays there.
TEST(Evaluation, SwitchLatencyFollowsAChangeOfMind) {
  Trial t;
  t.num_objects = 2;
  Eigen::Vector3d ee(0, 0, 0.3);
  for (int i = 0; i < 400; ++i) {
    t.t.push_back(i * 0.01);
    const bool second = i >= 150;
    ee += Eigen::Vector3d(second ? -0.004 : 0.002, 0, 0);
    t.ee_position.push_back(ee);
    t.goal.push_back(second ? 1 : 0);
    t.object_position.emplace_back(1.0, 0, 0.3);
    t.object_position.emplace_back(-1.0, 0, 0.3);
  }
  auto closing = makeClosing();
  const TrialScore s = evaluateTrial(*closing, t);
  EXPECT_EQ(s.goal_changes, 1);
  ASSERT_EQ(s.switch_latencies.size(), 1u);
  EXPECT_GT(s.switch_latencies[0], 0.0);
  EXPECT_LT(s.switch_latencies[0], 1.0);
  const MethodScore m = evaluateMethod(*closing, {t, t});
  EXPECT_EQ(m.goal_changes, 2);
  EXPECT_EQ(m.goal_changes_followed, 2);
  EXPECT_DOUBLE_EQ(m.switch_latency_median_s, s.switch_latencies[0]);
  // A predictor that never moves off object 0 does not follow the change.
  auto nearest = makeNearest();
  Trial far = t;
  for (std::size_t r = 0; r < far.rows(); ++r) far.object_position[2 * r + 1] = Eigen::Vector3d(-50, 0, 0.3);
  EXPECT_EQ(evaluateTrial(*nearest, far).switch_latencies.size(), 0u);
}
