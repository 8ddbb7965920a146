// The shipped intent method (fusion), the angle and heading rules, and the goal filter.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

#include "intentguide/core/rng.hpp"
#include "intentguide/core/trial.hpp"
#include "intentguide/intent/evaluation.hpp"
#include "intentguide/intent/predictor.hpp"
#include "intentguide/sim/families.hpp"

using namespace intentguide;
using namespace intentguide::intent;

namespace {

// A straight reach from `start` toward objects[goal] sampled at `rate`, then `hold` s still.
Trial straightReach(const std::vector<Eigen::Vector3d>& objects, int goal, double rate, double seconds, double hold = 0.0,
                    double noise = 0.0, std::uint64_t seed = 1) {
  Rng rng(seed);
  Trial t;
  t.num_objects = static_cast<int>(objects.size());
  const Eigen::Vector3d start(0.2, 0.0, 0.3);
  const Eigen::Vector3d end = objects[static_cast<std::size_t>(goal)] + Eigen::Vector3d(0, 0, 0.02);
  const int n = static_cast<int>((seconds + hold) * rate);
  for (int i = 0; i <= n; ++i) {
    const double time = i / rate;
    const double s = std::min(1.0, time / seconds);
    const double mj = s * s * s * (10 - 15 * s + 6 * s * s);
    t.t.push_back(time);
    t.ee_position.push_back(start + mj * (end - start) + Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * noise);
    t.goal.push_back(goal);
    for (const auto& o : objects) t.object_position.push_back(o);
  }
  return t;
}

// The trial's first `rows` rows.
Trial firstRows(Trial t, std::size_t rows) {
  t.t.resize(rows);
  t.ee_position.resize(rows);
  if (t.has_orientation) t.ee_orientation.resize(rows);
  t.goal.resize(rows);
  t.object_position.resize(rows * static_cast<std::size_t>(t.num_objects));
  return t;
}

std::vector<double> finalProbabilities(Predictor& p, const Trial& t) {
  std::vector<double> probs(static_cast<std::size_t>(t.num_objects));
  p.reset(t.num_objects);
  for (std::size_t r = 0; r < t.rows(); ++r) {
    Sample s;
    s.t = t.t[r];
    s.ee = t.ee_position[r];
    s.has_rotation = t.has_orientation;
    if (t.has_orientation) s.rotation = t.ee_orientation[r];
    std::vector<Eigen::Vector3d> objs;
    for (int k = 0; k < t.num_objects; ++k) objs.push_back(t.object(r, k));
    s.objects = objs.data();
    s.count = t.num_objects;
    p.update(s, probs.data());
  }
  return probs;
}

const std::vector<Eigen::Vector3d> kObjects{{0.6, -0.2, 0.05}, {0.6, 0.0, 0.05}, {0.6, 0.2, 0.05}, {0.45, 0.3, 0.05}};

// An expert with fixed scores, ready or not.
class Fixed final : public Predictor {
 public:
  Fixed(std::vector<double> p, bool ready) : p_(std::move(p)), ready_(ready) {}
  std::string name() const override { return "fixed"; }
  void reset(int) override {}
  bool update(const Sample&, double* p) noexcept override {
    std::copy(p_.begin(), p_.end(), p);
    return ready_;
  }

 private:
  std::vector<double> p_;
  bool ready_;
};

// The hand at rest before the first three objects.
// A family's trials without changes of mind or moving objects, under fixed sensor conditions
// (set o.sensors), so a test compares configurations on one kind of noise.
sim::FamilyTrialOptions fixedSensorTrials(sim::Family family) {
  sim::FamilyTrialOptions o;
  o.family = family;
  o.change_of_mind_probability = 0.0;
  o.moving_probability = 0.0;
  o.random_sensors = false;
  return o;
}

Sample threeObjects() {
  Sample s;
  s.ee = Eigen::Vector3d(0.2, 0, 0.3);
  s.objects = kObjects.data();
  s.count = 3;
  return s;
}

}  // namespace

// With the extra cues and hazards off, no low-pass and an infinitesimal step, fusion is MaxEnt
// goal inference: the same probabilities as the independent `bayes` implementation.
TEST(Fusion, ReducesToMaxEntInferenceWithTheCuesOff) {
  FusionConfig c;
  c.position_tau = 0.0;
  c.object_tau = 0.0;
  c.step = 1e-12;
  c.hazard_per_m = c.hazard_per_s = 0.0;
  c.w_heading = c.w_curve = c.w_axis = c.w_near = c.w_stop = 0.0;
  c.approach_m = 0.0;   // distances to the centres, as bayes measures them
  c.above_prior = 0.0;  // and no hypothesis of a hand coming from above
  c.kappa_axis = 0.0;
  c.coherence_gain = 0.0;  // every step counts fully
  c.beta = 25.0;
  c.beta_hypotheses = 1;  // one rationality, as bayes has
  auto fusion = makeFusion(c);
  auto bayes = makeBayes(BayesConfig{25.0});
  const Trial t = straightReach(kObjects, 1, 100.0, 1.5, 0.0, 0.001, 3);
  for (std::size_t upto : {10u, 60u, 150u}) {
    const Trial prefix = firstRows(t, upto);
    const auto a = finalProbabilities(*fusion, prefix);
    const auto b = finalProbabilities(*bayes, prefix);
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-9) << "row " << upto << " object " << k;
  }
}

// Not knowing how rational the operator is (beta_hypotheses): the score is the mean of the
// filters with beta/spread, beta and beta·spread, each run alone, at every row of a reach.
TEST(Fusion, TheRationalitiesScoresAreTheMeanOfTheirFilters) {
  FusionConfig mixed;
  ASSERT_EQ(mixed.beta_hypotheses, 3);  // the default
  mixed.beta_spread = 4.0;
  FusionConfig one = mixed;
  one.beta_hypotheses = 1;
  const Trial t = straightReach(kObjects, 1, 100.0, 1.5, 0.0, 0.001, 3);  // position only
  std::vector<std::unique_ptr<Predictor>> alone;
  for (double f : {0.25, 1.0, 4.0}) {
    FusionConfig c = one;
    c.beta = mixed.beta * f;
    alone.push_back(makeFusion(c));
  }
  auto fusion = makeFusion(mixed);
  for (std::size_t upto : {5u, 40u, 90u, 150u}) {
    const Trial prefix = firstRows(t, upto);
    const auto p = finalProbabilities(*fusion, prefix);
    std::vector<std::vector<double>> q;
    for (auto& a : alone) q.push_back(finalProbabilities(*a, prefix));
    for (std::size_t k = 0; k < p.size(); ++k)
      EXPECT_NEAR(p[k], (q[0][k] + q[1][k] + q[2][k]) / 3.0, 1e-12) << "row " << upto << " object " << k;
  }
}

TEST(Fusion, SameEvidenceAtAnySampleRateAndSpeed) {
  auto fusion = makeFusion();
  const auto fast = finalProbabilities(*fusion, straightReach(kObjects, 2, 200.0, 1.0));
  const auto slow = finalProbabilities(*fusion, straightReach(kObjects, 2, 10.0, 30.0));
  EXPECT_GT(fast[2], 0.9);
  for (std::size_t k = 0; k < fast.size(); ++k) EXPECT_NEAR(fast[k], slow[k], 0.03) << k;
}

TEST(Fusion, StandingStillWithSensorNoiseAddsNoEvidence) {
  // Reach half-way toward object 0, then stand for 40 s with 2 mm position noise.
  auto fusion = makeFusion();
  Trial t = straightReach(kObjects, 0, 100.0, 1.0);
  const auto after_reach = finalProbabilities(*fusion, t);
  Trial still = straightReach(kObjects, 0, 100.0, 1.0, 40.0, 0.002, 5);
  const auto after_wait = finalProbabilities(*fusion, still);
  EXPECT_EQ(std::max_element(after_wait.begin(), after_wait.end()) - after_wait.begin(), 0);
  EXPECT_GT(after_wait[0], 0.8);
  EXPECT_NEAR(after_wait[0], after_reach[0], 0.1);
  // The HMM baseline, whose evidence comes per second, drifts in the same wait.
  auto hmm = makeHmm();
  EXPECT_GT(std::abs(finalProbabilities(*hmm, still)[0] - finalProbabilities(*hmm, t)[0]), 0.0);
}

// The same wait at 9.4 Hz with 3 mm noise (a slow, noisy tracker): the 0.05 s position low-pass
// averages almost nothing at that rate, so noise alone moves it past the 5 mm step and fakes
// evidence; with the step triggered by a slower low-pass (trigger_tau, 0.2 s by default) far
// fewer steps fire and the reach's belief survives the wait.
TEST(Fusion, ASlowerStepTriggerKeepsTheBeliefThroughNoiseAtALowRate) {
  const Trial reach = straightReach(kObjects, 0, 9.4, 1.0);
  const Trial still = straightReach(kObjects, 0, 9.4, 1.0, 40.0, 0.003, 5);
  const auto drift = [&](const FusionConfig& c) {
    auto f = makeFusion(c);
    const double before = finalProbabilities(*f, reach)[0];
    return std::abs(finalProbabilities(*f, still)[0] - before);
  };
  FusionConfig trigger_only;  // the trigger alone: every step counts fully, the hazard on the step's path
  trigger_only.coherence_gain = 0.0;
  trigger_only.hazard_tau = 0.0;
  trigger_only.cue_path = 0.0;   // the cues read each sample
  trigger_only.stop_hold = 0.0;  // and the stopping point only while decelerating
  FusionConfig plain_trigger = trigger_only;
  plain_trigger.trigger_tau = 0.0;
  const double plain = drift(plain_trigger), triggered = drift(trigger_only), defaults = drift(FusionConfig{});
  std::printf("belief drift over 40 s of 3 mm noise at 9.4 Hz: plain %.3f, trigger_tau 0.2 s %.3f, defaults %.3f\n", plain,
              triggered, defaults);
  EXPECT_GT(plain, 0.05);
  EXPECT_LT(triggered, 0.3 * plain);
  EXPECT_LT(defaults, 0.3 * plain);
}

// Slow clutch teleoperation toward moving objects, seen through noisy sensors (3° orientation
// noise, 2.5 mm perception noise with 1–3 cm flicker): with the objects and the EE axis
// low-passed (the defaults object_tau, axis_tau) the goal flips far less than reading each
// raw sample.
TEST(Fusion, NoisySensorsFlipTheGoalLessWithTheLowPasses) {
  sim::FamilyTrialOptions o = fixedSensorTrials(sim::Family::Teleop);
  o.moving_probability = 1.0;
  o.sensors.position_noise_m = 0.001;
  o.sensors.orientation_noise_rad = 0.05;
  o.sensors.object_noise_m = 0.0025;
  o.sensors.flicker_probability = 0.02;
  const auto suite = sim::generateFamilySuite(o, 12, 37);
  const auto switches = [&](const FusionConfig& c) {
    auto fusion = makeFusion(c);
    return evaluateMethod(*fusion, suite, EvaluationConfig{}).switches_per_trial;  // the runtime's goal estimator
  };
  FusionConfig filtered_config;
  filtered_config.rotation_beta = 0.0;  // the low-passes alone (the turn evidence: below)
  filtered_config.w_axis = 5.0;         // the EE axis read each sample in the score, which orientation noise sways
  filtered_config.cue_path = 0.0;       // (not low-passed over the path: that test is below)
  FusionConfig raw = filtered_config;
  raw.object_tau = raw.axis_tau = 0.0;
  const double filtered = switches(filtered_config);
  const double unfiltered = switches(raw);
  EXPECT_LT(filtered, 0.6 * unfiltered) << "filtered " << filtered << ", raw " << unfiltered << " switches per trial";
}

// A tracker like a Kinect's hand joint (30 Hz, 1 cm of position noise, position only, 6
// objects): the jitter makes 5 mm evidence steps back and forth. Weighted by the coherence of
// consecutive steps (and the hazard counting a slower low-pass's path) the goal flips far less,
// at no cost in accuracy.
TEST(Fusion, IncoherentStepsOfANoisyTrackerFlipTheGoalLess) {
  sim::FamilyTrialOptions o = fixedSensorTrials(sim::Family::MinJerk);
  o.min_objects = o.max_objects = 6;
  o.sensors.rate_hz = 30.0;
  o.sensors.position_noise_m = 0.01;
  o.sensors.position_only = true;
  const auto suite = sim::generateFamilySuite(o, 16, 24);
  const auto score = [&](const FusionConfig& c) {
    auto fusion = makeFusion(c);
    return evaluateMethod(*fusion, suite, EvaluationConfig{});  // the runtime's goal estimator
  };
  FusionConfig no_stop;  // the stopping point's cue apart (its own cost in such noise below)
  no_stop.w_stop = 0.0;
  FusionConfig every_step = no_stop;
  every_step.coherence_gain = 0.0;
  every_step.hazard_tau = 0.0;
  const auto weighted = score(no_stop), plain = score(every_step), shipped = score(FusionConfig{});
  std::printf(
      "1 cm at 30 Hz: switches per trial %.2f (every step counts) -> %.2f, TPR %.3f -> %.3f; shipped (with the stopping "
      "point) "
      "%.2f, %.3f\n",
      plain.switches_per_trial, weighted.switches_per_trial, plain.tpr_pooled, weighted.tpr_pooled, shipped.switches_per_trial,
      shipped.tpr_pooled);
  EXPECT_LT(weighted.switches_per_trial, 0.75 * plain.switches_per_trial);
  EXPECT_GT(weighted.tpr_pooled, plain.tpr_pooled - 0.01);
  EXPECT_LT(shipped.switches_per_trial, 0.8 * plain.switches_per_trial);
  EXPECT_GT(shipped.tpr_pooled, weighted.tpr_pooled - 0.02);
}

// Slow teleoperation on a slow, noisy tracker (9.4 Hz, 3 mm, position only: a joystick and a
// camera). The stopping point reads a derivative: from the position_tau velocity and at full
// weight whatever the steps' coherence, the tracker's noise makes decelerations that move the
// goal; from a slower velocity and weighted by the coherence, far fewer, at no cost in TPR.
TEST(Fusion, TheStoppingPointIsNotReadFromSensorNoise) {
  sim::FamilyTrialOptions o = fixedSensorTrials(sim::Family::Teleop);
  o.sensors.rate_hz = 9.4;
  o.sensors.position_noise_m = 0.003;
  o.sensors.position_only = true;
  const auto suite = sim::generateFamilySuite(o, 16, 77);
  EvaluationConfig e;
  e.window = 10;
  const auto score = [&](const FusionConfig& c) {
    auto fusion = makeFusion(c);
    return evaluateMethod(*fusion, suite, e);
  };
  FusionConfig now;  // the cues read each sample (their low-pass over the path: below)
  now.cue_path = 0.0;
  now.stop_hold = 0.0;  // the point read while decelerating only (its hold at rest: a test of its own)
  FusionConfig before = now;
  before.stop_velocity_tau = before.position_tau;
  before.stop_coherent = false;
  const auto old_way = score(before), shipped = score(now);
  std::printf("9.4 Hz, 3 mm: switches per trial %.2f -> %.2f, TPR %.3f -> %.3f\n", old_way.switches_per_trial,
              shipped.switches_per_trial, old_way.tpr_pooled, shipped.tpr_pooled);
  EXPECT_LT(shipped.switches_per_trial, 0.8 * old_way.switches_per_trial);
  EXPECT_GT(shipped.tpr_pooled, old_way.tpr_pooled - 0.01);
}

// Slow joystick teleoperation (axis by axis, long pauses, 1–2 cm corrections over the goal) on a
// slow tracker: read each sample, the proximity, heading and stopping-point cues flip a near tie
// between the accumulated evidence and proximity; low-passed over 6 cm of path (cue_path, the
// default) far less, at no cost in TPR, and a fast minimum-jerk reach is read as before.
TEST(Fusion, CuesLowPassedOverThePathFlipTheGoalLessInSlowCorrections) {
  sim::FamilyTrialOptions o = fixedSensorTrials(sim::Family::Joystick);
  o.sensors.rate_hz = 9.4;
  o.sensors.position_noise_m = 0.002;
  o.sensors.position_only = true;
  const auto joystick = sim::generateFamilySuite(o, 16, 91);
  sim::FamilyTrialOptions m = fixedSensorTrials(sim::Family::MinJerk);
  const auto minjerk = sim::generateFamilySuite(m, 16, 92);
  FusionConfig low_passed;
  low_passed.stop_hold = 0.0;  // the stopping point while decelerating only (held at rest, it steadies the goal too)
  FusionConfig each_sample = low_passed;
  each_sample.cue_path = 0.0;
  const auto score = [](const FusionConfig& c, const std::vector<Trial>& suite) {
    auto fusion = makeFusion(c);
    return evaluateMethod(*fusion, suite, EvaluationConfig{});  // the runtime's goal estimator
  };
  const auto before = score(each_sample, joystick), after = score(low_passed, joystick);
  const auto fast_before = score(each_sample, minjerk), fast_after = score(low_passed, minjerk);
  std::printf(
      "joystick at 9.4 Hz: switches per trial %.2f -> %.2f, TPR %.3f -> %.3f; minjerk TPR %.3f -> %.3f, earliness "
      "%.2f s -> %.2f s\n",
      before.switches_per_trial, after.switches_per_trial, before.tpr_pooled, after.tpr_pooled, fast_before.tpr_pooled,
      fast_after.tpr_pooled, fast_before.earliness_s, fast_after.earliness_s);
  EXPECT_LT(after.switches_per_trial, 0.8 * before.switches_per_trial);
  EXPECT_GT(after.tpr_pooled, before.tpr_pooled - 0.01);
  EXPECT_GT(fast_after.tpr_pooled, fast_before.tpr_pooled - 0.01);
}

namespace {

// A hand standing still for `seconds` at 100 Hz while its two objects swap places over the first
// second: object 0 leaves from beside it, object 1 (the goal) comes.
Trial objectsSwapBesideAStillHand(double seconds) {
  Trial t;
  t.num_objects = 2;
  const Eigen::Vector3d hand(0.4, 0.0, 0.1);
  for (int i = 0; i <= static_cast<int>(seconds * 100); ++i) {
    const double s = std::min(i / 100.0, 1.0);
    t.t.push_back(i / 100.0);
    t.ee_position.push_back(hand);
    t.goal.push_back(1);
    t.object_position.push_back(hand + Eigen::Vector3d(0.05 + 0.3 * s, 0.0, -0.05));
    t.object_position.push_back(hand + Eigen::Vector3d(0.35 - 0.3 * s, 0.0, -0.05));
  }
  return t;
}

}  // namespace

// The path's low-pass counts cue_rest_speed while the hand stands: the cues still follow a scene
// that changes under a still hand (here the object beside it leaves, another comes), within a
// few cue_path / cue_rest_speed; with no rest speed they would not move at all.
TEST(Fusion, CuesFollowObjectsThatMoveWhileTheHandStands) {
  const Trial t = objectsSwapBesideAStillHand(30.0);
  auto shipped = makeFusion(FusionConfig{});
  FusionConfig frozen;
  frozen.cue_rest_speed = 0.0;
  auto still = makeFusion(frozen);
  const double p = finalProbabilities(*shipped, t)[1], q = finalProbabilities(*still, t)[1];
  std::printf("the object now beside a still hand after 30 s: P %.3f (no rest speed: %.3f)\n", p, q);
  EXPECT_GT(p, 0.8);
  EXPECT_LT(q, 0.5);
}

// Where a trial starts says nothing of its goal: with the start's proximity taken off
// (near_from_start 1), a hand resting where it started favours no object by its distance, where
// the plain proximity (the default) names the nearest. Once the hand has come closer to an
// object, that object leads.
TEST(Fusion, WithTheStartsProximityTakenOffTheStartFavoursNoObject) {
  const std::vector<Eigen::Vector3d> objects{{0.35, 0.0, 0.3}, {0.2, 0.3, 0.3}, {0.2, -0.45, 0.3}};  // 0.15 / 0.3 / 0.45 m
  Trial t;
  t.num_objects = 3;
  for (int i = 0; i <= 200; ++i) {  // 2 s at rest
    t.t.push_back(i / 100.0);
    t.ee_position.push_back(Eigen::Vector3d(0.2, 0.0, 0.3));
    t.goal.push_back(2);
    for (const auto& o : objects) t.object_position.push_back(o);
  }
  FusionConfig ratio;
  ratio.near_from_start = 1.0;
  ASSERT_EQ(FusionConfig{}.near_from_start, 0.0);  // the default: the plain proximity
  auto from_start = makeFusion(ratio), plain = makeFusion(FusionConfig{});
  const auto p = finalProbabilities(*from_start, t), q = finalProbabilities(*plain, t);
  for (double v : p) EXPECT_NEAR(v, 1.0 / 3.0, 1e-9);
  EXPECT_GT(q[0], 0.6) << "the plain proximity favours the object nearest the start";
  Trial closer = t;  // then 1 s toward the far object, 15 cm of its 45
  for (int i = 1; i <= 100; ++i) {
    closer.t.push_back(2.0 + i / 100.0);
    closer.ee_position.push_back(Eigen::Vector3d(0.2, -0.0015 * i, 0.3));
    closer.goal.push_back(2);
    for (const auto& o : objects) closer.object_position.push_back(o);
  }
  const auto r = finalProbabilities(*from_start, closer);
  EXPECT_GT(r[2], 0.9) << r[0] << " " << r[1] << " " << r[2];
  // An object that comes to a still hand gains as with the plain cue (the offset is the start's).
  EXPECT_GT(finalProbabilities(*from_start, objectsSwapBesideAStillHand(10.0))[1], 0.8);
}

// position_tau_s may be 0 (no low-pass); two samples on the same timestamp then must not
// divide 0 by 0 and poison the belief.
TEST(Fusion, NoLowPassAndARepeatedTimestampStayFinite) {
  FusionConfig c;
  c.position_tau = 0.0;
  auto fusion = makeFusion(c);
  Trial t = straightReach(kObjects, 2, 100.0, 1.0);
  for (std::size_t r = 1; r < t.rows(); r += 7) t.t[r] = t.t[r - 1];
  const auto p = finalProbabilities(*fusion, t);
  for (double v : p) EXPECT_TRUE(std::isfinite(v));
  EXPECT_EQ(std::max_element(p.begin(), p.end()) - p.begin(), 2);
}

TEST(Fusion, FollowsAChangeOfMind) {
  // Toward object 0 for 15 cm, then to object 2.
  Trial a = straightReach(kObjects, 0, 100.0, 1.0);
  const Eigen::Vector3d mid = a.ee_position[40];
  Trial t;
  t.num_objects = static_cast<int>(kObjects.size());
  for (int i = 0; i <= 40; ++i) {
    t.t.push_back(a.t[static_cast<std::size_t>(i)]);
    t.ee_position.push_back(a.ee_position[static_cast<std::size_t>(i)]);
    t.goal.push_back(0);
    for (const auto& o : kObjects) t.object_position.push_back(o);
  }
  for (int i = 1; i <= 150; ++i) {
    const double s = i / 150.0, mj = s * s * s * (10 - 15 * s + 6 * s * s);
    t.t.push_back(0.4 + i / 100.0);
    t.ee_position.push_back(mid + mj * (kObjects[2] + Eigen::Vector3d(0, 0, 0.02) - mid));
    t.goal.push_back(2);
    for (const auto& o : kObjects) t.object_position.push_back(o);
  }
  auto fusion = makeFusion();
  const TrialScore s = evaluateTrial(*fusion, t);
  EXPECT_EQ(s.goal_changes, 1);
  ASSERT_EQ(s.switch_latencies.size(), 1u);
  EXPECT_LT(s.switch_latencies[0], 1.0);
  EXPECT_LE(s.switches, 4);  // the second path sweeps past object 1 on its way to object 2
}

TEST(Fusion, AWristThatPointsElsewhereDoesNotOverrideTheMotion) {
  // The axis stays on object 3 the whole reach to object 1.
  Trial t = straightReach(kObjects, 1, 100.0, 1.5, 0.3);
  t.has_orientation = true;
  for (std::size_t r = 0; r < t.rows(); ++r)
    t.ee_orientation.push_back(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), kObjects[3] - t.ee_position[0]));
  auto fusion = makeFusion();
  const auto p = finalProbabilities(*fusion, t);
  EXPECT_EQ(std::max_element(p.begin(), p.end()) - p.begin(), 1);
  EXPECT_GT(evaluateTrial(*fusion, t).tpr, 0.6);
  auto angle = makeAngle();
  EXPECT_LT(evaluateTrial(*angle, t).tpr, 0.1);  // the angle rule is fooled
}

TEST(Fusion, AnInformativeWristMakesItEarlier) {
  // The axis points at the goal from the first sample: fusion is right earlier with it than without.
  Trial t = straightReach(kObjects, 2, 100.0, 2.0);
  Trial with = t;
  with.has_orientation = true;
  for (std::size_t r = 0; r < t.rows(); ++r)
    with.ee_orientation.push_back(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), kObjects[2] - t.ee_position[r]));
  auto fusion = makeFusion();
  EvaluationConfig ec;
  ec.window = 1;
  const TrialScore plain = evaluateTrial(*fusion, t, ec), axis = evaluateTrial(*fusion, with, ec);
  EXPECT_GT(axis.tpr, plain.tpr);
  EXPECT_LT(axis.earliness, plain.earliness);
}

TEST(Baselines, AngleAndHeadingRules) {
  const Trial t = straightReach(kObjects, 0, 100.0, 1.0);
  auto heading = makeHeading();
  const auto ph = finalProbabilities(*heading, t);  // the last heading is held when the hand stops
  EXPECT_EQ(std::max_element(ph.begin(), ph.end()) - ph.begin(), 0);
  auto angle = makeAngle();
  double probs[4];
  angle->reset(4);
  Sample s;
  s.ee = Eigen::Vector3d(0.2, 0, 0.3);
  s.objects = kObjects.data();
  s.count = 4;
  EXPECT_FALSE(angle->update(s, probs));  // no orientation: not applicable
  EXPECT_DOUBLE_EQ(probs[0], 0.25);
  s.has_rotation = true;
  s.rotation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), kObjects[3] - s.ee);
  EXPECT_TRUE(angle->update(s, probs));
  EXPECT_GT(probs[3], 0.9);
}

TEST(GoalFilter, SmoothsAFlickeringScorerIntoFewSwitches) {
  // A scorer that is right 70 % of the samples, at random, and otherwise picks another object.
  class Flicker final : public Predictor {
   public:
    std::string name() const override { return "flicker"; }
    void reset(int n) override { n_ = n; }
    bool update(const Sample&, double* p) noexcept override {
      const int pick = rng_.bernoulli(0.7) ? 0 : 1 + rng_.index(n_ - 1);
      for (int k = 0; k < n_; ++k) p[k] = k == pick ? 0.7 : 0.3 / (n_ - 1);
      return true;
    }

   private:
    Rng rng_{9};
    int n_{1};
  };
  const Trial t = straightReach(kObjects, 0, 100.0, 3.0);
  Flicker raw;
  auto filtered = makeGoalFilter(std::make_unique<Flicker>(), {}, 4);
  EXPECT_EQ(filtered->name(), "flicker+filter");
  const TrialScore a = evaluateTrial(raw, t), b = evaluateTrial(*filtered, t);
  EXPECT_GT(a.switches, 20);
  EXPECT_LE(b.switches, 2);
  EXPECT_GT(b.tpr, 0.95);
}

TEST(Fusion, InvalidInputGivesUniformAndRecovers) {
  auto fusion = makeFusion();
  fusion->reset(4);
  double p[4];
  Sample s;
  s.objects = kObjects.data();
  s.count = 4;
  s.ee = Eigen::Vector3d(std::nan(""), 0, 0);
  EXPECT_FALSE(fusion->update(s, p));
  EXPECT_DOUBLE_EQ(p[2], 0.25);
  s.ee = Eigen::Vector3d(0.2, 0, 0.3);
  s.t = std::nan("");
  EXPECT_TRUE(fusion->update(s, p));
  double sum = 0;
  for (double x : p) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

// P ∝ P_a · P_b^w, normalised; b not ready → a alone.
TEST(Product, MultipliesTheExpertsWithBsWeight) {
  auto product = makeProduct(std::make_unique<Fixed>(std::vector<double>{0.5, 0.3, 0.2}, true),
                             std::make_unique<Fixed>(std::vector<double>{0.1, 0.1, 0.8}, true), 0.5, 3);
  EXPECT_EQ(product->name(), "fixed×fixed");
  product->reset(3);
  const Sample s = threeObjects();
  double p[3];
  EXPECT_TRUE(product->update(s, p));
  const double u[3] = {0.5 * std::sqrt(0.1), 0.3 * std::sqrt(0.1), 0.2 * std::sqrt(0.8)};
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], u[k] / (u[0] + u[1] + u[2]), 1e-12) << k;
  auto waiting = makeProduct(std::make_unique<Fixed>(std::vector<double>{0.5, 0.3, 0.2}, true),
                             std::make_unique<Fixed>(std::vector<double>{0.1, 0.1, 0.8}, false), 0.5, 3);
  waiting->reset(3);
  EXPECT_TRUE(waiting->update(s, p));
  EXPECT_DOUBLE_EQ(p[0], 0.5);
}

// b flickers between two objects every sample; a is undecided. The runtime's goal estimator
// follows the plain product's flips; with b's log-probabilities low-passed (tau_b) the two
// objects stay within its hysteresis and the goal stays.
TEST(Product, ALowPassOnBStopsItsFlickerFromFlippingTheProduct) {
  class Flicker final : public Predictor {
   public:
    std::string name() const override { return "flicker"; }
    void reset(int) override { i_ = 0; }
    bool update(const Sample&, double* p) noexcept override {
      const bool odd = (i_++ % 2) != 0;
      p[0] = odd ? 0.6 : 0.3;
      p[1] = odd ? 0.3 : 0.6;
      p[2] = 0.1;
      return true;
    }

   private:
    int i_{0};
  };
  const auto flips = [](double tau) {
    auto product =
        makeProduct(std::make_unique<Fixed>(std::vector<double>(3, 1.0 / 3.0), true), std::make_unique<Flicker>(), 1.0, 3, tau);
    product->reset(3);
    Sample s = threeObjects();
    double p[3];
    GoalEstimator estimate(kRuntimeGoalEstimate);
    int before = 0;
    for (int i = 0; i < 200; ++i) {
      s.t = 0.01 * i;
      (void)product->update(s, p);
      (void)estimate.update(p, 3);
      if (i == 99) before = estimate.switches();
    }
    return estimate.switches() - before;  // goal switches in the second second
  };
  EXPECT_GE(flips(0.0), 99);
  EXPECT_EQ(flips(0.3), 0);
}

// A hesitant hover: the hand stops half-way between objects 0 and 1 and stays, the wrist aimed
// at object 1. Wrist evidence with time (kappa_axis_per_s) makes the aimed object win the
// hover; without it the motion alone cannot tell the two apart. The angle cue is sharper than
// the cosine near the aimed object.
TEST(Fusion, AnAimedWristDecidesAHoverWithWristEvidenceOverTime) {
  const Eigen::Vector3d mid = 0.5 * (kObjects[0] + kObjects[1]) + Eigen::Vector3d(-0.15, 0, 0.15);
  Trial t = straightReach({kObjects[0], kObjects[1], kObjects[2], kObjects[3], mid}, 4, 100.0, 1.0, 2.0);
  t.num_objects = 4;  // the fifth "object" was only the hover point
  std::vector<Eigen::Vector3d> objects;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    for (int k = 0; k < 4; ++k) objects.push_back(kObjects[static_cast<std::size_t>(k)]);
    t.goal[r] = 1;
  }
  t.object_position = objects;
  t.has_orientation = true;
  for (std::size_t r = 0; r < t.rows(); ++r)
    t.ee_orientation.push_back(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), kObjects[1] - t.ee_position[r]));
  FusionConfig timed;
  timed.kappa_axis_per_s = 5.0;
  FusionConfig untimed;
  auto a = makeFusion(timed), b = makeFusion(untimed);
  const auto pa = finalProbabilities(*a, t), pb = finalProbabilities(*b, t);
  EXPECT_GT(pa[1], 0.9) << "aimed at for 2 s";
  EXPECT_GT(pa[1], pb[1]);
  FusionConfig cosine = untimed;
  cosine.axis_angle = false;
  auto c = makeFusion(cosine);
  EXPECT_GT(pb[1], finalProbabilities(*c, t)[1]) << "the angle cue separates the aimed object more than the cosine";
}

// A detour: the hand bows 12 cm toward object 0 on its way to object 1 (a via-point around an
// obstacle), the wrist aimed at object 1 all along. The motion alone favours object 0 for the
// first half; the wrist's density evidence (wrist_kappa) tells that this wrist points within
// a degree of one object and outweighs the detour. A wrist that points at nothing (straight
// up) is told apart as uninformative: the probabilities are those of position-only input.
TEST(Fusion, AnAimedWristOutweighsADetourAndAWristAimedAtNothingIsIgnored) {
  Trial t = straightReach(kObjects, 1, 100.0, 2.0, 0.3);
  const Eigen::Vector3d start = t.ee_position.front(), end = t.ee_position.back();
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double s = std::clamp((t.ee_position[r] - start).dot(end - start) / (end - start).squaredNorm(), 0.0, 1.0);
    t.ee_position[r] += Eigen::Vector3d(0.0, -0.12, 0.0) * std::sin(3.14159265358979 * s);
  }
  Trial aimed = t, up = t;
  aimed.has_orientation = up.has_orientation = true;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    aimed.ee_orientation.push_back(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), kObjects[1] - t.ee_position[r]));
    up.ee_orientation.push_back(Eigen::Quaterniond::Identity());  // tool z points up, at no object
  }
  FusionConfig on;
  on.rotation_beta = 0.0;  // the density evidence alone (the turns also follow object 1 here)
  on.w_axis = 5.0;         // with the axis cue in the score, which the aimed states weight
  on.cue_path = 0.0;       // read each sample
  on.tcp_hypotheses = 1;   // the recorded point: points ahead along an aimed axis lead too (a test of their own)
  FusionConfig off = on;
  off.wrist_kappa = 0.0;
  auto with = makeFusion(on), without = makeFusion(off);
  const double tpr_with = evaluateTrial(*with, aimed).tpr, tpr_without = evaluateTrial(*without, aimed).tpr;
  EXPECT_GT(tpr_with, tpr_without + 0.15) << "with " << tpr_with << ", without " << tpr_without;
  auto shipped = makeFusion(FusionConfig{});  // the density, the turns, no axis cue in the score
  EXPECT_GT(evaluateTrial(*shipped, aimed).tpr, 0.95);
  EXPECT_LT(evaluateTrial(*without, t).tpr, 0.7) << "the detour does mislead the motion cues";
  const auto p_up = finalProbabilities(*with, up), p_plain = finalProbabilities(*with, t);
  const auto mid = [&](const Trial& trial) {  // probabilities half-way through the reach
    Trial half = trial;
    const std::size_t rows = trial.rows() / 2;
    half.t.resize(rows);
    half.ee_position.resize(rows);
    half.goal.resize(rows);
    if (half.has_orientation) half.ee_orientation.resize(rows);
    half.object_position.resize(rows * static_cast<std::size_t>(trial.num_objects));
    return finalProbabilities(*with, half);
  };
  const auto m_up = mid(up), m_plain = mid(t);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(p_up[static_cast<std::size_t>(k)], p_plain[static_cast<std::size_t>(k)], 0.02) << k;
    EXPECT_NEAR(m_up[static_cast<std::size_t>(k)], m_plain[static_cast<std::size_t>(k)], 0.05) << k;
  }
}

// Via-point and hesitant reaches (the path detours toward a distractor or hovers between two),
// randomised sensors with 1–5° of orientation noise: where the operator's wrist turns toward
// the goal at the onset of the reach and keeps tracking it, the direction of each turn tells
// the goal while the path misleads. With the turn evidence fusion reads such wrists at least as
// well as the angle rule does (which trusts every wrist); where the wrist never turns only the
// orientation noise makes turns (of a few degrees, in every direction), which cost little.
TEST(Fusion, AWristThatTurnsTowardTheGoalTellsItDuringADetour) {
  std::vector<Trial> lead, fixed;
  for (const auto family : {sim::Family::ViaPoint, sim::Family::Hesitant}) {
    sim::FamilyTrialOptions o;
    o.family = family;
    o.min_objects = o.max_objects = 4;
    o.change_of_mind_probability = 0.0;
    o.moving_probability = 0.0;
    for (auto& t : sim::generateFamilySuite(o, 40, 41)) {
      if (!t.has_orientation) continue;
      if (t.meta("wrist") == std::optional<std::string>("lead")) lead.push_back(t);
      if (t.meta("wrist") == std::optional<std::string>("fixed")) fixed.push_back(t);
    }
  }
  ASSERT_GE(lead.size(), 20u);
  ASSERT_GE(fixed.size(), 8u);
  FusionConfig no_turns;
  no_turns.rotation_beta = 0.0;
  const auto tpr = [](const std::unique_ptr<Predictor>& p, const std::vector<Trial>& suite) {
    return evaluateMethod(*p, suite).tpr_pooled;
  };
  const double with = tpr(makeFusion(), lead), without = tpr(makeFusion(no_turns), lead), angle = tpr(makeAngle(), lead);
  std::printf("lead wrists (%zu trials): fusion %.3f, without turns %.3f, angle rule %.3f\n", lead.size(), with, without, angle);
  EXPECT_GT(with, without + 0.05);
  EXPECT_GE(with, angle);
  const double fixed_with = tpr(makeFusion(), fixed), fixed_without = tpr(makeFusion(no_turns), fixed);
  std::printf("fixed wrists (%zu trials): fusion %.3f, without turns %.3f\n", fixed.size(), fixed_with, fixed_without);
  EXPECT_GT(fixed_with, fixed_without - 0.06) << "orientation noise makes a few turns of a still wrist";
}

// A wrist held still gives no turn evidence at all, even aimed at a distractor; a turn toward
// the goal after the onset raises the goal's probability; a NaN-free belief either way.
TEST(Fusion, OnlyTheWristsTurnsAreTurnEvidence) {
  Trial t = straightReach(kObjects, 1, 100.0, 1.5, 0.3);
  t.has_orientation = true;
  Trial turning = t;
  const Eigen::Vector3d down(0, 0, -1);
  Eigen::Vector3d axis = down;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    t.ee_orientation.push_back(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), kObjects[3] - t.ee_position[0]));
    if (r > 20) axis = (axis + 0.05 * ((kObjects[1] - t.ee_position[r]).normalized() - axis)).normalized();
    turning.ee_orientation.push_back(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis));
  }
  FusionConfig no_turns;
  no_turns.rotation_beta = 0.0;
  auto a = makeFusion(), b = makeFusion(no_turns);
  const auto still = finalProbabilities(*a, t), still_off = finalProbabilities(*b, t);
  for (std::size_t k = 0; k < still.size(); ++k) EXPECT_DOUBLE_EQ(still[k], still_off[k]) << k;
  const auto mean_goal = [&](Predictor& p) {  // mean P(object 1) over the reach
    double sum = 0;
    int rows = 0;
    for (std::size_t upto = 10; upto <= 150; upto += 10, ++rows) {
      sum += finalProbabilities(p, firstRows(turning, upto))[1];
    }
    return sum / rows;
  };
  const double on = mean_goal(*a), off = mean_goal(*b);
  std::printf("a wrist turning toward object 1: mean P(object 1) %.3f, without turn evidence %.3f\n", on, off);
  EXPECT_GT(on, off + 0.05) << "the turn toward object 1 tells it before the path does: " << on << " vs " << off;
  for (double v : finalProbabilities(*a, turning)) EXPECT_TRUE(std::isfinite(v));
}

TEST(Fusion, WhereTheHandWouldStopTellsApartObjectsAlongTheLine) {
  // A minimum-jerk reach that stops 8 cm short of the near object (an approach point); the far
  // object lies 20 cm further on the same line, a third one off it. Until the hand stops, the
  // progress toward both is the same.
  const std::vector<Eigen::Vector3d> objects{{0.48, 0.0, 0.3}, {0.68, 0.0, 0.3}, {0.4, 0.25, 0.3}};
  const Eigen::Vector3d start(0.2, 0.0, 0.3), end(0.4, 0.0, 0.3);
  auto reach = [&](double until) {  // the first `until` of a 1.2 s stroke at 100 Hz
    Trial t;
    t.num_objects = 3;
    for (int i = 0; i <= static_cast<int>(until * 120); ++i) {
      const double s = i / 120.0, mj = s * s * s * (10 - 15 * s + 6 * s * s);
      t.t.push_back(i / 100.0);
      t.ee_position.push_back(start + mj * (end - start));
      t.goal.push_back(0);
      for (const auto& o : objects) t.object_position.push_back(o);
    }
    return t;
  };
  FusionConfig on, off, fast;
  on.cue_path = off.cue_path = fast.cue_path = 0.0;  // the cue as it is each sample (the shipped low-pass: below)
  on.w_stop = 3.0;
  off.w_stop = 0.0;
  fast.stop_velocity_tau = fast.position_tau;  // the velocity of the evidence: the cue from 70 % of the stroke
  auto with = makeFusion(on), without = makeFusion(off), with_fast = makeFusion(fast);
  for (double until : {0.7, 0.75, 0.8}) {
    const auto p = finalProbabilities(*with, reach(until)), q = finalProbabilities(*without, reach(until)),
               f = finalProbabilities(*with_fast, reach(until));
    std::printf("%.0f %% of the stroke: P(near) %.3f with the stopping point (%.3f from the faster velocity), %.3f without\n",
                100 * until, p[0], f[0], q[0]);
    EXPECT_GT(f[0], 0.9) << until;
    EXPECT_GT(f[0], q[0] + 0.05) << until;
    if (until >= 0.75) {  // the shipped 0.1 s velocity low-pass reads the deceleration a little later
      EXPECT_GT(p[0], 0.9) << until;
      EXPECT_GT(p[0], q[0] + 0.05) << until;
    }
  }
  // Shipped, the cues are low-passed over 6 cm of path (cue_path): the stopping point counts a
  // few centimetres later, by the stroke's end.
  auto shipped = makeFusion(FusionConfig{});
  for (double until : {0.8, 0.9, 1.0})
    std::printf("%.0f %% of the stroke: shipped P(near) %.3f\n", 100 * until, finalProbabilities(*shipped, reach(until))[0]);
  EXPECT_GT(finalProbabilities(*shipped, reach(0.9))[0], 0.9);
  // Passing the near object at speed to stop short of the far one: no stopping point near it.
  Trial past;
  past.num_objects = 3;
  const Eigen::Vector3d far_end(0.6, 0.0, 0.3);
  for (int i = 0; i <= 150; ++i) {
    const double s = i / 150.0, mj = s * s * s * (10 - 15 * s + 6 * s * s);
    past.t.push_back(i / 100.0);
    past.ee_position.push_back(start + mj * (far_end - start));
    past.goal.push_back(1);
    for (const auto& o : objects) past.object_position.push_back(o);
  }
  EXPECT_GT(finalProbabilities(*with, past)[1], 0.9);
}

// Once the hand has stopped where it decelerated toward, that point stays evidence while it
// rests (stop_hold): a reach that stops 8 cm short of the near object (the far one 20 cm on
// along the line), then a wrist that turns slowly toward the third object, off the line, while
// the hand rests. Without the hold the stopping point's weight fades within a fraction of a
// second of rest and the turns take the belief; with it the goal keeps it. Moving on to the
// third object, the held point fades.
TEST(Fusion, TheStoppingPointStaysEvidenceWhileTheHandRests) {
  const std::vector<Eigen::Vector3d> objects{{0.48, 0.0, 0.3}, {0.68, 0.0, 0.3}, {0.4, 0.25, 0.3}};
  const Eigen::Vector3d start(0.2, 0.0, 0.3), end(0.4, 0.0, 0.3), third(0.4, 0.23, 0.3);
  Trial t;
  t.num_objects = 3;
  t.has_orientation = true;
  const auto add = [&](double time, const Eigen::Vector3d& x, double tilt) {  // tilt: rad from straight down toward +y
    t.t.push_back(time);
    t.ee_position.push_back(x);
    t.ee_orientation.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi + tilt, Eigen::Vector3d::UnitX())));
    t.goal.push_back(0);
    for (const auto& o : objects) t.object_position.push_back(o);
  };
  for (int i = 0; i <= 120; ++i) {  // a 1.2 s stroke at 100 Hz, the wrist straight down
    const double s = i / 120.0, mj = s * s * s * (10 - 15 * s + 6 * s * s);
    add(i / 100.0, start + mj * (end - start), 0.0);
  }
  const std::size_t stroke = t.rows();
  for (int i = 1; i <= 300; ++i) add(1.2 + i / 100.0, end, 0.4 * i / 300.0);  // 3 s at rest, the wrist tilting 0.4 rad
  const std::size_t rest = t.rows();
  for (int i = 1; i <= 120; ++i) {  // then on to the third object
    const double s = i / 120.0, mj = s * s * s * (10 - 15 * s + 6 * s * s);
    add(4.2 + i / 100.0, end + mj * (third - end), 0.4);
  }
  FusionConfig held, faded;
  held.tcp_hypotheses = faded.tcp_hypotheses = 1;  // the recorded point (the hypotheses: a test of their own)
  faded.stop_hold = 0.0;
  ASSERT_GT(held.stop_hold, 0.0);  // shipped
  const auto run = [&](const FusionConfig& c, std::size_t rows) {
    Trial part = t;
    part.t.resize(rows);
    part.ee_position.resize(rows);
    part.ee_orientation.resize(rows);
    part.goal.resize(rows);
    part.object_position.resize(rows * 3);
    auto f = makeFusion(c);
    return finalProbabilities(*f, part);
  };
  const auto h_stop = run(held, stroke), f_stop = run(faded, stroke);
  const auto h_rest = run(held, rest), f_rest = run(faded, rest);
  const auto h_on = run(held, t.rows());
  std::printf(
      "P(near): stopped %.3f / %.3f, after 3 s at rest with the turning wrist %.3f held / %.3f faded; moved on: P(third) %.3f\n",
      h_stop[0], f_stop[0], h_rest[0], f_rest[0], h_on[2]);
  EXPECT_GT(h_stop[0], 0.9);
  EXPECT_NEAR(h_stop[0], f_stop[0], 0.02);  // the same until the hand rests
  EXPECT_GT(h_rest[0], 0.6);                // kept
  EXPECT_LT(f_rest[0], 0.5);                // lost to the turns
  EXPECT_GT(h_rest[0], f_rest[0] + 0.3);
  EXPECT_GT(h_on[2], 0.9);
}

// The console's way (and a grasp's from above): a stroke at constant height to a point 21 cm
// above the goal (the console's hover), a hold, then down. Measured to the centres, the level
// stroke makes more progress toward a farther object ahead than toward the one it ends above
// (whose distance stops falling at 21 cm); measured to approach segments of the console's
// height (20 cm), not. Passing 8 cm above another object at speed does not take the goal.
// The default (centres, and the from-above hypothesis inferred from the path, `above_prior`)
// keeps the goal too, and a reach straight at an object makes it fade again.
TEST(Fusion, AHandThatComesOverItsGoalThenDescendsKeepsIt) {
  const std::vector<Eigen::Vector3d> objects{{0.55, -0.3, 0.05}, {0.68, -0.05, 0.06}, {0.62, 0.25, 0.04}, {0.42, 0.45, 0.07}};
  auto path = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to, double seconds, double hold, int goal) {
    Trial t;
    t.num_objects = 4;
    for (int i = 0; i <= static_cast<int>((seconds + hold) * 100); ++i) {
      const double s = std::min(1.0, i / (100 * seconds)), mj = s * s * s * (10 - 15 * s + 6 * s * s);
      t.t.push_back(i / 100.0);
      t.ee_position.push_back(from + mj * (to - from));
      t.goal.push_back(goal);
      for (const auto& o : objects) t.object_position.push_back(o);
    }
    return t;
  };
  const Eigen::Vector3d start(0.40, -0.37, 0.25), above(0.62, 0.25, 0.25);
  FusionConfig segment, centre;
  segment.approach_m = 0.2;
  segment.above_prior = centre.above_prior = 0.0;
  segment.stop_hold = centre.stop_hold = 0.0;            // the stopping point held where the hand rests mends it too
  segment.beta_hypotheses = centre.beta_hypotheses = 1;  // one rationality (their mean: 0.51 to the centres)
  auto with = makeFusion(segment), without = makeFusion(centre), inferred = makeFusion();
  const Trial over = path(start, above, 1.2, 1.0, 2);
  const auto p = finalProbabilities(*with, over), q = finalProbabilities(*without, over);
  const auto d = finalProbabilities(*inferred, over);
  std::printf(
      "held 21 cm above the goal: P(goal) %.3f to the approach segments, %.3f to the centres (P(ahead) %.3f), "
      "%.3f inferring the approach\n",
      p[2], q[2], q[3], d[2]);
  EXPECT_GT(p[2], 0.9);
  EXPECT_LT(q[2], 0.5);  // what the segments mend
  EXPECT_GT(d[2], 0.8);  // and the inference, without being told
  // Straight at object 0 (4 cm above it) from 25 cm up, passing near over object 1's side: the
  // inferred approach keeps object 0 as the centres do.
  const Trial direct = path(Eigen::Vector3d(0.30, 0.20, 0.30), objects[0] + Eigen::Vector3d(0, 0, 0.04), 1.2, 0.3, 0);
  EXPECT_GT(finalProbabilities(*inferred, direct)[0], 0.9);
  EXPECT_GT(finalProbabilities(*without, direct)[0], 0.9);
  Trial down = path(above, objects[2] + Eigen::Vector3d(0, 0, 0.02), 0.8, 0.3, 2);
  Trial whole = over;
  for (std::size_t r = 1; r < down.rows(); ++r) {
    whole.t.push_back(over.t.back() + down.t[r]);
    whole.ee_position.push_back(down.ee_position[r]);
    whole.goal.push_back(2);
    for (int k = 0; k < 4; ++k) whole.object_position.push_back(down.object(r, k));
  }
  EXPECT_GT(finalProbabilities(*with, whole)[2], 0.95);
  // 8 cm over object 1 at full speed, on to stop above object 2.
  const Trial past = path(Eigen::Vector3d(0.68, -0.35, 0.14), Eigen::Vector3d(0.62, 0.25, 0.14), 1.2, 0.5, 2);
  EXPECT_GT(finalProbabilities(*with, past)[2], 0.9);
}

// The same from-above stroke seen in a camera's axes (x right = the table's y, y down, z forward:
// no axis of that frame is up): the objects' plane tells the up direction (infer_up), so fusion
// reads the stroke as in the table's axes (to 1e-3: the centres' heights differ by 3 cm, so the
// plane's normal is a degree or two off up); with +z taken as up it does not.
TEST(Fusion, TheObjectsPlaneTellsUpInACamerasAxes) {
  const std::vector<Eigen::Vector3d> objects{{0.55, -0.3, 0.05}, {0.68, -0.05, 0.06}, {0.62, 0.25, 0.04}, {0.42, 0.45, 0.07}};
  const auto camera = [](const Eigen::Vector3d& p) { return Eigen::Vector3d(p.y(), 1.0 - p.z(), p.x() + 0.5); };
  Trial table, seen;
  table.num_objects = seen.num_objects = 4;
  const Eigen::Vector3d start(0.40, -0.37, 0.25), above(0.62, 0.25, 0.25);
  for (int i = 0; i <= 220; ++i) {
    const double s = std::min(1.0, i / 120.0), mj = s * s * s * (10 - 15 * s + 6 * s * s);
    const Eigen::Vector3d x = start + mj * (above - start);
    for (Trial* t : {&table, &seen}) {
      t->t.push_back(i / 100.0);
      t->goal.push_back(2);
      t->ee_position.push_back(t == &table ? x : camera(x));
      for (const auto& o : objects) t->object_position.push_back(t == &table ? o : camera(o));
    }
  }
  FusionConfig plus_z;
  plus_z.infer_up = false;
  auto inferred = makeFusion(), fixed = makeFusion(plus_z);
  const auto in_table = finalProbabilities(*inferred, table), in_camera = finalProbabilities(*inferred, seen);
  const auto camera_plus_z = finalProbabilities(*fixed, seen);
  std::printf("held 21 cm above the goal: P(goal) %.3f in the table's axes, %.3f in the camera's, %.3f there with +z up\n",
              in_table[2], in_camera[2], camera_plus_z[2]);
  EXPECT_GT(in_table[2], 0.8);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(in_camera[static_cast<std::size_t>(k)], in_table[static_cast<std::size_t>(k)], 1e-3);
  EXPECT_LT(camera_plus_z[2], in_table[2] - 0.2);
  // In the table's axes nothing changes: +z is what the plane says.
  EXPECT_NEAR(finalProbabilities(*fixed, table)[2], in_table[2], 1e-12);
}

// A curving reach (a quadratic Bézier, minimum-jerk in time) that first heads between its goal
// and a nearer object, then bends to the goal: the bend of the path (w_curve) reads the goal
// while the accumulated progress and proximity still favour the object passed; a straight
// reach does not bend, and its probabilities are those without the cue to the digit.
TEST(Fusion, TheBendOfACurvingReachTellsItsGoalBeforeTheObjectItPasses) {
  const std::vector<Eigen::Vector3d> objects{{0.6, 0.2, 0.05}, {0.45, -0.05, 0.05}, {0.6, -0.3, 0.05}};
  const Eigen::Vector3d start(0.2, 0.0, 0.3), control(0.5, -0.12, 0.12), end = objects[0] + Eigen::Vector3d(0, 0, 0.02);
  Trial t;
  t.num_objects = 3;
  const double rate = 100.0, seconds = 2.0;
  for (int i = 0; i <= static_cast<int>(seconds * rate); ++i) {
    const double s = i / (seconds * rate), u = s * s * s * (10 - 15 * s + 6 * s * s);
    t.t.push_back(i / rate);
    t.ee_position.push_back((1 - u) * (1 - u) * start + 2 * u * (1 - u) * control + u * u * end);
    t.goal.push_back(0);
    for (const auto& o : objects) t.object_position.push_back(o);
  }
  FusionConfig with;
  ASSERT_GT(with.w_curve, 0.0);  // the default
  FusionConfig without = with;
  without.w_curve = 0.0;
  auto a = makeFusion(with), b = makeFusion(without);
  double gained = 0;
  int rows = 0;
  std::size_t leads_with = 0, leads_without = 0;  // the first row (of every tenth) where the goal leads
  for (std::size_t upto = 40; upto <= 140; upto += 10, ++rows) {
    const Trial prefix = firstRows(t, upto);
    const auto p = finalProbabilities(*a, prefix), q = finalProbabilities(*b, prefix);
    std::printf("row %zu: P(goal) %.3f -> %.3f, P(passed) %.3f -> %.3f\n", upto, q[0], p[0], q[1], p[1]);
    gained += p[0] - q[0];
    if (leads_with == 0 && p[0] > p[1]) leads_with = upto;
    if (leads_without == 0 && q[0] > q[1]) leads_without = upto;
  }
  EXPECT_GT(gained / rows, 0.1);
  EXPECT_EQ(leads_with, 90u);  // 0.2 s earlier, at the middle of the bend
  EXPECT_EQ(leads_without, 110u);
  EXPECT_GT(finalProbabilities(*a, t)[0], 0.9);
  const Trial straight = straightReach(objects, 2, 100.0, 1.5);
  const auto p = finalProbabilities(*a, straight), q = finalProbabilities(*b, straight);
  for (std::size_t k = 0; k < p.size(); ++k) EXPECT_DOUBLE_EQ(p[k], q[k]) << k;
}

// A reach's onset (FusionConfig::onset): before the first 5 mm step is complete (the trigger's
// 0.2 s low-pass, then 5 mm of path) the step under way counts already, so a clean reach names
// its goal sooner; past the onset the scores are those without it. A hand standing in 2 mm of
// noise gets none of it (the noise gate): the scores are the same to the digit, and without the
// gate they are not.
TEST(Fusion, AReachsOnsetCountsBeforeItsFirstStepIsComplete) {
  FusionConfig with;
  ASSERT_GT(with.onset, 0.0);  // the default
  FusionConfig without = with;
  without.onset = 0.0;
  auto a = makeFusion(with), b = makeFusion(without);
  const Trial reach = straightReach(kObjects, 1, 100.0, 2.0);
  double gained = 0;
  for (std::size_t rows = 10; rows <= 60; rows += 5) {
    const Trial prefix = firstRows(reach, rows);
    const auto p = finalProbabilities(*a, prefix), q = finalProbabilities(*b, prefix);
    std::printf("%.2f s, %.1f mm: P(goal) %.3f without the onset, %.3f with it\n", reach.t[rows - 1],
                1e3 * (reach.ee_position[rows - 1] - reach.ee_position[0]).norm(), q[1], p[1]);
    gained = std::max(gained, p[1] - q[1]);
  }
  EXPECT_GT(gained, 0.04);  // measured 0.053 at 0.29 s (11 mm), before the first step (0.34 s)
  const auto p = finalProbabilities(*a, reach), q = finalProbabilities(*b, reach);
  EXPECT_NEAR(p[1], q[1], 1e-3);
  Trial still;  // 3 s standing at the reach's start, 2 mm of noise at 100 Hz
  still.num_objects = static_cast<int>(kObjects.size());
  Rng rng(11);
  for (int i = 0; i <= 300; ++i) {
    still.t.push_back(i / 100.0);
    still.ee_position.push_back(reach.ee_position[0] + 0.002 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()));
    still.goal.push_back(1);
    for (const auto& o : kObjects) still.object_position.push_back(o);
  }
  const auto s = finalProbabilities(*a, still), u = finalProbabilities(*b, still);
  for (std::size_t k = 0; k < s.size(); ++k) EXPECT_DOUBLE_EQ(s[k], u[k]) << k;
  FusionConfig ungated = with;
  ungated.onset_noise = 0.0;
  auto c = makeFusion(ungated);
  const auto v = finalProbabilities(*c, still);
  double differ = 0;
  for (std::size_t k = 0; k < v.size(); ++k) differ = std::max(differ, std::abs(v[k] - u[k]));
  std::printf("standing in 2 mm of noise: the scores move by %.4f without the gate\n", differ);
  EXPECT_GT(differ, 1e-3);
}

// A clean sensor's reach: with min_step the steps shrink to a millimetre once they run the same
// way, so the goal leads from the reach's first centimetre; with the fixed 5 mm step (the
// default, and the trigger's lag) less so. Standing in noise the steps stay long (coherence).
TEST(Fusion, CoherentStepsShrinkWithMinStepSoACleanReachIsReadEarlier) {
  const Trial reach = straightReach(kObjects, 1, 100.0, 2.0);
  const auto goalAfter = [&](const FusionConfig& c, double travelled) {
    auto f = makeFusion(c);
    Trial part = reach;
    std::size_t r = 0;
    while (r + 1 < reach.rows() && (reach.ee_position[r] - reach.ee_position[0]).norm() < travelled) ++r;
    part.t.resize(r + 1);
    part.ee_position.resize(r + 1);
    part.goal.resize(r + 1);
    part.object_position.resize((r + 1) * kObjects.size());
    return finalProbabilities(*f, part)[1];
  };
  FusionConfig fixed;  // the cues read each sample, without the onset, so that the steps alone differ
  fixed.cue_path = 0.0;
  fixed.onset = 0.0;
  FusionConfig shrinking = fixed;
  shrinking.min_step = 0.001;
  for (double d : {0.005, 0.01, 0.02})
    std::printf("P(goal) after %.0f mm: min_step 1 mm %.3f, fixed step %.3f\n", 1e3 * d, goalAfter(shrinking, d),
                goalAfter(fixed, d));
  EXPECT_GT(goalAfter(shrinking, 0.01), goalAfter(fixed, 0.01) + 0.04);  // measured 0.322 against 0.268
  EXPECT_GT(goalAfter(shrinking, 0.01), 0.3);
  // 40 s of 3 mm noise at 9.4 Hz after a reach: the belief drifts about as little as with the
  // fixed step (the drift test above: 0.015 with the defaults, 0.09 with neither trigger nor coherence).
  const Trial reach_slow = straightReach(kObjects, 0, 9.4, 1.0);
  const Trial still = straightReach(kObjects, 0, 9.4, 1.0, 40.0, 0.003, 5);
  auto f = makeFusion(shrinking);
  const double before = finalProbabilities(*f, reach_slow)[0];
  const double drift = std::abs(finalProbabilities(*f, still)[0] - before);
  std::printf("belief drift over 40 s of 3 mm noise at 9.4 Hz with min_step 1 mm: %.3f\n", drift);
  EXPECT_LT(drift, 0.04);
}

// Static 4-object trials of `family` at 50 Hz with 1 mm of noise (the fingertips' files), and the
// same files with the recorded point 0.2 m back along the tool axis (a flange logged instead).
namespace {
struct TipsAndFlange {
  std::vector<Trial> tips, flange;
};
TipsAndFlange tipsAndFlange(sim::Family family, int trials, std::uint64_t seed) {
  sim::FamilyTrialOptions o = fixedSensorTrials(family);
  o.min_objects = o.max_objects = 4;
  o.sensors.rate_hz = 50.0;
  o.sensors.position_noise_m = 0.001;
  TipsAndFlange out{sim::generateFamilySuite(o, trials, seed), {}};
  out.flange = out.tips;
  for (auto& t : out.flange) offsetAlongToolAxis(t, -0.2, "test");
  return out;
}
double pooledTpr(const FusionConfig& c, const std::vector<Trial>& suite) {
  auto p = makeFusion(c);
  return evaluateMethod(*p, suite, EvaluationConfig{}).tpr_pooled;
}
}  // namespace

// A file that logs the flange 0.2 m behind the fingertips: the wrist's turns swing the recorded
// point, and plain fusion reads that swing as progress. With the hypotheses over where on the
// tool the hand aims (0, 0.1, 0.2 m along its axis), the fingertips' straight path explains the
// poses best and most of the loss comes back; on the fingertips' own file they change nothing
// that matters; position only, they are plain fusion to the bit.
TEST(Fusion, HypothesesOverTheToolPointRecoverAFlangeRecording) {
  const auto [tips, flange] = tipsAndFlange(sim::Family::Hesitant, 40, 19);
  const FusionConfig tcp;  // the shipped hypotheses: 0, 0.1, 0.2 m
  ASSERT_EQ(tcp.tcp_hypotheses, 3);
  FusionConfig one;
  one.tcp_hypotheses = 1;
  const double plain_tips = pooledTpr(one, tips), plain_flange = pooledTpr(one, flange);
  const double tcp_tips = pooledTpr(tcp, tips), tcp_flange = pooledTpr(tcp, flange);
  std::printf("hesitant reaches, fingertips / flange file: plain fusion %.3f / %.3f, over the tool point %.3f / %.3f\n",
              plain_tips, plain_flange, tcp_tips, tcp_flange);
  EXPECT_LT(plain_flange, plain_tips - 0.04) << "the flange's swing misleads plain fusion";
  EXPECT_GT(tcp_flange, plain_flange + 0.04) << "most of the loss comes back";
  EXPECT_GT(tcp_flange, plain_tips - 0.04);
  EXPECT_GT(tcp_tips, plain_tips - 0.005) << "on the fingertips' own file the recorded point wins";
  // Position only: every hypothesis reads the same point, so the scores are plain fusion's.
  auto no_axis = tips.front();
  no_axis.has_orientation = false;
  auto a = makeFusion(one), b = makeFusion(tcp);
  const auto pa = finalProbabilities(*a, no_axis), pb = finalProbabilities(*b, no_axis);
  for (std::size_t k = 0; k < pa.size(); ++k) EXPECT_NEAR(pa[k], pb[k], 1e-12) << k;
}

// The joystick's tool never turns, so every point along it moves alike and the swing that tells
// a flange from the fingertips never comes; where each point's reach ends still does (progress
// toward an object). With half the points' evidence counting before any turn (the shipped
// floor), a flange file is read better than with the recorded point alone, and the fingertips'
// own file hardly changes.
TEST(Fusion, AToolThatNeverTurnsStillLetsTheReachsEndTellTheToolPoint) {
  const auto [tips, flange] = tipsAndFlange(sim::Family::Joystick, 24, 19);
  const FusionConfig floor;  // shipped
  ASSERT_DOUBLE_EQ(floor.tcp_turn_floor, 0.5);
  FusionConfig recorded = floor;
  recorded.tcp_turn_floor = 0.0;
  const double rec_tips = pooledTpr(recorded, tips), rec_flange = pooledTpr(recorded, flange);
  const double floor_tips = pooledTpr(floor, tips), floor_flange = pooledTpr(floor, flange);
  std::printf("joystick, fingertips / flange file: recorded point until a turn %.3f / %.3f, floor 0.5 %.3f / %.3f\n", rec_tips,
              rec_flange, floor_tips, floor_flange);
  EXPECT_GT(floor_flange, rec_flange + 0.01);
  EXPECT_GT(floor_tips, rec_tips - 0.01);
}
