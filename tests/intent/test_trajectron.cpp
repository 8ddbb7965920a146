// The Robot Trajectron-style baseline around its network: its input features, the goal
// density read from the endpoint mixture, the predictor's history and its refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "intentguide/core/trial.hpp"
#include "intentguide/intent/trajectron.hpp"
#include "trajectron_network.hpp"

using namespace intentguide;
using namespace intentguide::intent;

// Constant acceleration along x from a speed: their backward differences give the speed at the
// end of each interval and the acceleration exactly.
TEST(Trajectron, FeaturesAreTheirFiniteDifferencesStandardised) {
  const TrajectronConfig c;
  const double a = 0.3, v0 = 0.05, dt = c.dt;
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(trajectronPositions(c)));
  ASSERT_EQ(p.size(), 10u);
  for (std::size_t j = 0; j < p.size(); ++j) {
    const double t = dt * static_cast<double>(j);
    p[j] = Eigen::Vector3d(0.4 + v0 * t + 0.5 * a * t * t, -0.1, 0.2 + 0.01 * static_cast<double>(j));
  }
  std::vector<float> f(static_cast<std::size_t>(c.history) * kTrajectronStateFeatures);
  trajectronFeatures(p.data(), c, f.data());
  for (int s = 0; s < c.history; ++s) {
    const std::size_t i = static_cast<std::size_t>(s) + 2;
    const float* o = f.data() + static_cast<std::ptrdiff_t>(s) * kTrajectronStateFeatures;
    const double t_end = dt * static_cast<double>(i);
    EXPECT_NEAR(o[0], (p[i].x() - p[9].x()) / 0.2, 1e-5) << s;
    EXPECT_NEAR(o[1], 0.0, 1e-6) << s;
    EXPECT_NEAR(o[2], 0.01 * (static_cast<double>(i) - 9) / 0.2, 1e-5) << s;
    // (p_i − p_{i−1}) / dt = v0 + a (t_i − dt/2), over 2/15 m/s
    EXPECT_NEAR(o[3], (v0 + a * (t_end - dt / 2)) * 7.5, 1e-4) << s;
    EXPECT_NEAR(o[5], 0.1 * 7.5, 1e-4) << s;  // 1 cm per 0.1 s upward
    EXPECT_NEAR(o[6], a * 15, 1e-3) << s;     // over 1/15 m/s²
    EXPECT_NEAR(o[8], 0.0, 1e-3) << s;
  }
}

// The closed form Σ π N(u; μ, σ² + w²) against a numerical integral of the mixture's density
// times the window's Gaussian around each goal.
TEST(Trajectron, GoalDensityIsTheMixtureSeenThroughTheWindow) {
  TrajectronConfig c;
  c.components = 2;
  const std::vector<float> head = {0.4f,  0.5f,  0.0f, 0.1f, -1.0f, -1.5f, -1.2f,  //
                                   -0.3f, -0.4f, 0.3f, 0.0f, -0.8f, -1.0f, -1.6f};
  const Eigen::Vector3d now(0.3, 0.0, 0.2);
  const std::vector<Eigen::Vector3d> goals = {now + 0.2 * Eigen::Vector3d(0.45, 0.05, 0.1),
                                              now + 0.2 * Eigen::Vector3d(-0.3, 0.25, 0.0),
                                              now + 0.2 * Eigen::Vector3d(0.0, -0.6, 0.3)};
  std::vector<double> closed(goals.size());
  trajectronGoalLogDensity(head.data(), c, now, goals.data(), static_cast<int>(goals.size()), closed.data());
  const double w = c.goal_window / c.endpoint_scale;
  const double pi0 = std::exp(0.4) / (std::exp(0.4) + std::exp(-0.3));
  const auto gauss = [](double x, double m, double s) {
    return std::exp(-0.5 * (x - m) * (x - m) / (s * s)) / (s * std::sqrt(2 * M_PI));
  };
  std::vector<double> numeric(goals.size(), 0.0);
  const int n = 90;
  const double lo = -1.6, hi = 1.6, h = (hi - lo) / n;
  for (std::size_t g = 0; g < goals.size(); ++g) {
    const Eigen::Vector3d u = (goals[g] - now) / c.endpoint_scale;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const double x[3] = {lo + (i + 0.5) * h, lo + (j + 0.5) * h, lo + (k + 0.5) * h};
          double mix = 0;
          for (int m = 0; m < 2; ++m) {
            const float* hm = head.data() + m * 7;
            double d = m == 0 ? pi0 : 1 - pi0;
            for (int a = 0; a < 3; ++a) d *= gauss(x[a], hm[1 + a], std::exp(hm[4 + a]));
            mix += d;
          }
          numeric[g] += mix * gauss(x[0], u[0], w) * gauss(x[1], u[1], w) * gauss(x[2], u[2], w) * h * h * h;
        }
  }
  for (std::size_t g = 1; g < goals.size(); ++g)
    EXPECT_NEAR(closed[g] - closed[0], std::log(numeric[g]) - std::log(numeric[0]), 2e-3) << g;
  EXPECT_GT(closed[0], closed[1]);  // the first goal sits on the heavier component
}

TEST(Trajectron, PredictorPicksTheGoalWhereTheMixtureEndsAfterItsHistory) {
  // Every endpoint 10 cm along +x from wherever the hand is.
  const TrajectronModel model = testing_support::constantTrajectron(Eigen::Vector3d(0.5, 0.0, 0.0));
  auto p = makeTrajectron(model, 4);
  EXPECT_EQ(p->name(), "trajectron");
  p->reset(3);
  std::vector<Eigen::Vector3d> objects = {{0.5, 0.0, 0.1}, {0.3, 0.1, 0.1}, {0.2, -0.1, 0.1}};
  double probs[3];
  Sample s;
  s.objects = objects.data();
  s.count = 3;
  int first_ready = -1;
  for (int i = 0; i < 60; ++i) {
    s.t = 0.01 * i;
    s.ee = Eigen::Vector3d(0.4, 0.0, 0.1);
    const bool ok = p->update(s, probs);
    if (ok && first_ready < 0) first_ready = i;
    EXPECT_NEAR(probs[0] + probs[1] + probs[2], 1.0, 1e-9);
  }
  EXPECT_EQ(first_ready, 30);  // min_history 0.3 s at 100 Hz
  EXPECT_GT(probs[0], 0.95);
  s.t = 0.59;  // time that does not advance
  EXPECT_FALSE(p->update(s, probs));
  s.t = 0.61;
  s.ee.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(p->update(s, probs));
  EXPECT_DOUBLE_EQ(probs[1], 1.0 / 3);
  s.ee.x() = 0.4;
  s.count = 2;  // not what reset said
  EXPECT_FALSE(p->update(s, probs));
  EXPECT_THROW(p->reset(5), std::invalid_argument);
  TrajectronConfig other;
  other.components = 3;  // the network's head holds 5
  EXPECT_THROW((void)makeTrajectron({model.network, other, {}}), std::invalid_argument);
  EXPECT_THROW((void)makeTrajectron({nullptr, {}, {}}), std::invalid_argument);
}

// Examples: one per stride from min_history on, at labelled rows; the target is where that
// goal's run of rows ends, relative to now.
TEST(Trajectron, ExamplesTargetTheEndOfEachLabelledRun) {
  Trial t;
  t.num_objects = 2;
  for (int i = 0; i <= 200; ++i) {  // 2 s at 100 Hz: goal 0 for 1 s, then unknown, then goal 1
    t.t.push_back(0.01 * i);
    t.ee_position.emplace_back(0.001 * i, 0.0, 0.1);
    t.goal.push_back(i < 100 ? 0 : i < 120 ? -1 : 1);
    t.object_position.emplace_back(0.2, 0.0, 0.1);
    t.object_position.emplace_back(0.0, 0.2, 0.1);
  }
  const TrajectronConfig c;
  std::vector<float> x, y;
  trajectronExamples(t, c, 0.1, x, y);
  // Rows 30, 40, …, 200 (18), less 100 and 110 (unlabelled): 16 examples.
  ASSERT_EQ(y.size(), 16u * 3);
  ASSERT_EQ(x.size(), 16u * static_cast<std::size_t>(c.history) * kTrajectronStateFeatures);
  EXPECT_NEAR(y[0], (0.099 - 0.030) / 0.2, 1e-6);          // row 30: goal 0's run ends at row 99
  EXPECT_NEAR(y[3 * 6], (0.099 - 0.090) / 0.2, 1e-6);      // row 90
  EXPECT_NEAR(y[3 * 7 + 0], (0.200 - 0.120) / 0.2, 1e-6);  // row 120: goal 1's run ends at the last row
  // History before the first row is the first position: at row 30 the oldest states stand still.
  EXPECT_NEAR(x[3], 0.0, 1e-6);
}
