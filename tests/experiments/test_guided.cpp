// guideTrial: a trial replayed with the shared control's force, the hand deflected through the
// arm's impedance (experiments.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "../support/oracle.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/experiments/experiments.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/runtime/shared_control.hpp"

namespace intentguide::experiments {
namespace {

const Eigen::Vector3d kStart(0.3, 0.0, 0.2), kGoal(0.6, 0.1, 0.05), kOther(0.45, -0.25, 0.05);

// A straight minimum-jerk reach from kStart to kGoal in 1.5 s, then 0.5 s at rest, at 100 Hz.
Trial reach() {
  Trial t;
  t.num_objects = 2;
  for (int i = 0; i <= 200; ++i) {
    const double time = i * 0.01, s = std::min(time / 1.5, 1.0);
    const double m = s * s * s * (10 - 15 * s + 6 * s * s);
    t.t.push_back(time);
    t.ee_position.push_back(kStart + m * (kGoal - kStart));
    t.goal.push_back(0);
    t.object_position.push_back(kGoal);
    t.object_position.push_back(kOther);
  }
  return t;
}

GuidedTrial guided(double gain, double yield_tau) {
  runtime::SharedControlConfig c;
  c.shaping.gain = gain;
  runtime::SharedControl control(std::make_unique<testing_support::Oracle>(0), c, 4);
  ArmImpedance arm;
  arm.yield_tau = yield_tau;
  return guideTrial(reach(), control, arm);
}

// How much nearer the goal the guided hand is than the plan, averaged over the rows (m).
double meanGain(const Trial& plan, const Trial& g) {
  double s = 0;
  for (std::size_t r = 0; r < plan.rows(); ++r) s += (plan.ee_position[r] - kGoal).norm() - (g.ee_position[r] - kGoal).norm();
  return s / static_cast<double>(plan.rows());
}

TEST(GuideTrial, WithoutAForceTheTrialIsThePlan) {
  const Trial plan = reach();
  const GuidedTrial g = guided(0.0, 0.3);
  ASSERT_EQ(g.trial.rows(), plan.rows());
  for (std::size_t r = 0; r < plan.rows(); ++r) EXPECT_EQ(g.trial.ee_position[r], plan.ee_position[r]) << r;
  EXPECT_EQ(g.max_deflection_m, 0.0);
  EXPECT_EQ(g.mean_force_n, 0.0);
}

// A stiff arm: the pull toward the goal the hand heads to moves it nearer the goal, by at
// most the saturated force over the stiffness (12 N / 350 N/m = 3.4 cm), and once the hand
// stands (the agreement gate shuts) it springs back onto the plan's end. Yielding, the hand is
// moved farther, and what the operator took over fades by the plan's end.
TEST(GuideTrial, TheForceDeflectsTheHandTowardTheGoalItPulls) {
  const Trial plan = reach();
  const GuidedTrial stiff = guided(1.0, 0.0), yielding = guided(1.0, 0.3);
  EXPECT_GT(stiff.mean_force_n, 0.3);
  EXPECT_GT(stiff.max_deflection_m, 0.005);
  EXPECT_LT(stiff.max_deflection_m, 12.0 / 350.0 + 1e-3);
  EXPECT_GT(meanGain(plan, stiff.trial), 0.004);
  EXPECT_LT((stiff.trial.ee_position.back() - plan.ee_position.back()).norm(), 0.002);
  EXPECT_GT(yielding.max_deflection_m, stiff.max_deflection_m);
  EXPECT_GT(meanGain(plan, yielding.trial), meanGain(plan, stiff.trial) + 0.001);
  EXPECT_LT((yielding.trial.ee_position.back() - plan.ee_position.back()).norm(), 0.003);
  for (std::size_t r = 0; r < plan.rows(); ++r) {  // all else is the plan's
    EXPECT_EQ(yielding.trial.t[r], plan.t[r]);
    EXPECT_EQ(yielding.trial.goal[r], plan.goal[r]);
  }
}

TEST(GuideTrial, RefusesATrialWithoutSamples) {
  Trial empty;
  empty.num_objects = 2;
  empty.source = "empty.csv";
  runtime::SharedControl control(std::make_unique<testing_support::Oracle>(0), runtime::SharedControlConfig{}, 4);
  try {
    (void)guideTrial(empty, control);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("empty.csv"), std::string::npos) << e.what();
  }
  ArmImpedance frozen;
  frozen.dt = 0.0;  // would never advance
  EXPECT_THROW((void)guideTrial(reach(), control, frozen), std::invalid_argument);
}

// The suites' and the demo's method list: every model-free method of the registry in its
// order, the LSTM first when given, the Robot Trajectron-style baseline last when its model is.
TEST(IntentMethods, EveryRegisteredMethodTheModelsGivenAllow) {
  const auto names = [](const std::vector<std::unique_ptr<intent::Predictor>>& v) {
    std::vector<std::string> out;
    out.reserve(v.size());
    for (const auto& p : v) out.push_back(p->name());
    return out;
  };
  const std::vector<std::string> model_free{"fusion", "bayes", "javdani", "hmm", "closing", "nearest", "heading", "angle"};
  EXPECT_EQ(names(intentMethods(nullptr, 4)), model_free);
  const intent::TrajectronModel tj = intent::loadTrajectron(intent::shippedTrajectronModel());
  std::vector<std::string> with_tj = model_free;
  with_tj.emplace_back("trajectron");
  EXPECT_EQ(names(intentMethods(nullptr, 4, {}, &tj)), with_tj);
}

}  // namespace
}  // namespace intentguide::experiments
