#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "intentguide/core/rng.hpp"
#include "intentguide/guidance/force_shaper.hpp"
#include "intentguide/guidance/potentials.hpp"

using namespace intentguide;
using namespace intentguide::guidance;

namespace {
const PotentialKind kAll[] = {PotentialKind::Paraboloidal, PotentialKind::Conical, PotentialKind::Exponential,
                              PotentialKind::Gaussian, PotentialKind::DualPhase};
}

TEST(Potentials, ForceIsMinusTheGradientByFiniteDifferences) {
  Rng rng(4);
  const Eigen::Vector3d g(0.6, -0.1, 0.1);
  for (PotentialKind k : kAll) {
    PotentialConfig c;
    c.kind = k;
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d x = g + Eigen::Vector3d(rng.uniform(-0.9, 0.9), rng.uniform(-0.9, 0.9), rng.uniform(-0.5, 0.5));
      const double d = (x - g).norm();
      if (d < c.goal_radius * 1.5 || std::abs(d - c.threshold) < 1e-4) continue;
      Eigen::Vector3d grad;
      for (int a = 0; a < 3; ++a) {
        Eigen::Vector3d h = Eigen::Vector3d::Zero();
        h[a] = 1e-6;
        grad[a] = (potential(c, (x + h - g).norm()) - potential(c, (x - h - g).norm())) / 2e-6;
      }
      EXPECT_LT((attractiveForce(c, x, g) + grad).norm(), 1e-5 * std::max(1.0, grad.norm())) << toString(k) << " d=" << d;
    }
  }
}

TEST(Potentials, DualPhaseIsContinuousAtTheThresholdAndMatchesTheExponential) {
  PotentialConfig c;
  const double dt = c.threshold;
  EXPECT_NEAR(forceMagnitude(c, dt - 1e-9), forceMagnitude(c, dt + 1e-9), 1e-7);
  EXPECT_NEAR(potential(c, dt - 1e-9), potential(c, dt + 1e-9), 1e-7);
  EXPECT_NEAR(forceMagnitude(c, dt), c.amplitude / c.sigma * std::exp(-dt / c.sigma), 1e-12);
  EXPECT_NEAR(forceMagnitude(c, 1.0), 1.0 / (dualPhaseKatt(c) * 1.0), 1e-12) << "1/(k_att d) beyond the threshold";
  EXPECT_NEAR(forceMagnitude(c, 2 * dt) * 2, forceMagnitude(c, dt), 1e-12);
}

TEST(Potentials, ZeroAtTheGoalBoundedAndTowardTheGoal) {
  const Eigen::Vector3d g(0.5, 0.2, 0.1);
  for (PotentialKind k : kAll) {
    PotentialConfig c;
    c.kind = k;
    EXPECT_EQ(attractiveForce(c, g, g), Eigen::Vector3d::Zero()) << toString(k);
    EXPECT_LT(forceMagnitude(c, 1e-6), 1e-3) << toString(k) << ": continuous at the goal";
    double peak = 0;
    for (double d = 1e-4; d < 2.0; d += 1e-3) peak = std::max(peak, forceMagnitude(c, d));
    EXPECT_TRUE(std::isfinite(peak));
    EXPECT_LT(peak, 50.0) << toString(k);
    const Eigen::Vector3d x(0.1, 0.0, 0.3);
    EXPECT_GT(attractiveForce(c, x, g).dot(g - x), 0.0) << toString(k) << " attracts";
  }
  EXPECT_EQ(potentialFromString("gaussian"), PotentialKind::Gaussian);
  EXPECT_THROW((void)potentialFromString("harmonic2"), std::invalid_argument);
}

TEST(Potentials, RepulsionOnlyInsideItsInfluenceAndAway) {
  RepulsionConfig r;
  r.enabled = true;
  const Eigen::Vector3d o(0.5, 0, 0.05);
  EXPECT_EQ(repulsiveForce(r, o + Eigen::Vector3d(0.2, 0, 0), o), Eigen::Vector3d::Zero());
  const Eigen::Vector3d f = repulsiveForce(r, o + Eigen::Vector3d(0.04, 0, 0), o);
  EXPECT_GT(f.x(), 0.0);
  EXPECT_LE(f.norm(), r.max_force + 1e-12);
  r.enabled = false;
  EXPECT_EQ(repulsiveForce(r, o + Eigen::Vector3d(0.04, 0, 0), o), Eigen::Vector3d::Zero());
}

TEST(ForceShaper, SaturatesAtTheDeviceMaximumAndLimitsSlew) {
  ShapingConfig c;
  c.confidence_scaling = false;
  ForceShaper s(c);
  const double dt = 1e-3;
  double last = 0;
  ShapeStatus st = ShapeStatus::Ok;
  for (int i = 0; i < 100; ++i) {
    st = s.step(Eigen::Vector3d(30, 0, 0), Eigen::Quaterniond::Identity(), 1.0, 4, true, dt);
    EXPECT_LE(s.command().norm() - last, c.slew_rate * dt + 1e-9);
    last = s.command().norm();
  }
  EXPECT_EQ(st, ShapeStatus::Saturated);
  EXPECT_NEAR(s.command().norm(), 12.0, 1e-12);
}

TEST(ForceShaper, FaultRampsToZeroWithin10msWithoutJumps) {
  ShapingConfig c;
  c.confidence_scaling = false;
  ForceShaper s(c);
  for (int i = 0; i < 100; ++i) s.step(Eigen::Vector3d(0, 12, 0), Eigen::Quaterniond::Identity(), 1.0, 4, true, 1e-3);
  ASSERT_NEAR(s.command().norm(), 12.0, 1e-9);
  double last = s.command().norm();
  int steps = 0;
  while (s.command().norm() > 0.0 && steps < 100) {
    s.step(Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Quaterniond::Identity(), 1.0, 4, true, 1e-3);  // NaN input
    EXPECT_LE(last - s.command().norm(), c.slew_rate * 1e-3 + 1e-9) << "never a jump above the slew limit";
    last = s.command().norm();
    ++steps;
  }
  EXPECT_LE(steps, 10) << "zero within 10 ms at 1 kHz";
  EXPECT_EQ(s.step(Eigen::Vector3d(0, 12, 0), Eigen::Quaterniond::Identity(), 1.0, 4, false, 1e-3), ShapeStatus::Off);
}

TEST(ForceShaper, ConfidenceScalingAndFrames) {
  EXPECT_DOUBLE_EQ(confidenceScale(0.25, 4), 0.0);
  EXPECT_DOUBLE_EQ(confidenceScale(1.0, 4), 1.0);
  EXPECT_NEAR(confidenceScale(0.625, 4), 0.5, 1e-12);
  ShapingConfig c;
  c.slew_rate = 1e9;
  c.device_to_robot = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ForceShaper a(c);
  a.step(Eigen::Vector3d(2, 0, 0), Eigen::Quaterniond::Identity(), 1.0, 3, true, 1e-3);
  EXPECT_TRUE(a.command().isApprox(Eigen::Vector3d(-2, 0, 0), 1e-12)) << "device frame = R_drᵀ world";
  a.step(Eigen::Vector3d(2, 0, 0), Eigen::Quaterniond::Identity(), 1.0 / 3.0, 3, true, 1e-3);
  EXPECT_LT(a.command().norm(), 1e-12) << "an undecided prediction does not push";
  c.frame = ForceFrame::EeThenFixed;
  ForceShaper b(c);
  const Eigen::Quaterniond down(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()));
  b.step(Eigen::Vector3d(0, 1, 1), down, 1.0, 3, true, 1e-3);
  EXPECT_TRUE(b.command().isApprox(Eigen::Vector3d(0, -1, -1), 1e-12)) << "thesis: G' = R⁻¹ G";
  b.setGain(10.0);
  EXPECT_DOUBLE_EQ(b.config().gain, c.max_gain);
}

#include "intentguide/guidance/harmonic.hpp"

TEST(Harmonic, NoLocalMinimaDescentReachesTheGoalAroundAnObstacle) {
  // Goal behind an obstacle as seen from the start: straight-line attraction would push into it.
  const Object goal{0, "goal", Shape::Box, {0.06, 0.06, 0.10}, {0.70, 0.0, 0.05}};
  const Object wall{1, "wall", Shape::Box, {0.06, 0.30, 0.30}, {0.50, 0.0, 0.15}};
  HarmonicConfig c;
  c.resolution = 0.025;
  HarmonicField f(c, goal, {wall});
  EXPECT_LT(f.residual(), 1e-6) << f.iterations() << " iterations";
  EXPECT_NEAR(f.value(goal.center), 0.0, 1e-9);
  for (const Eigen::Vector3d& start :
       {Eigen::Vector3d(0.25, 0.0, 0.12), Eigen::Vector3d(0.3, 0.4, 0.3), Eigen::Vector3d(0.2, -0.5, 0.5)}) {
    Eigen::Vector3d x = start;
    double closest_to_wall = 1.0;
    int steps = 0;
    for (; steps < 4000 && distanceToObject(goal, x) > 0.02; ++steps) {
      const Eigen::Vector3d d = f.direction(x);
      ASSERT_GT(d.norm(), 0.5) << "stuck (a local minimum) at " << x.transpose();
      x += 0.004 * d;
      closest_to_wall = std::min(closest_to_wall, distanceToObject(wall, x));
    }
    EXPECT_LE(distanceToObject(goal, x), 0.02) << "from " << start.transpose();
    EXPECT_GT(closest_to_wall, 0.0) << "never inside the obstacle";
  }
  // Values obey the maximum principle.
  for (double y = -0.6; y <= 0.6; y += 0.1) {
    const double v = f.value({0.4, y, 0.2});
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  PotentialConfig law;
  EXPECT_NEAR(f.force(law, {0.3, 0.3, 0.3}).norm(), forceMagnitude(law, (Eigen::Vector3d(0.3, 0.3, 0.3) - goal.center).norm()),
              1e-9);
}
