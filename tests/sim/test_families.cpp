// The operator families of the generalization harness: reproducible, within the trial
// contract, and each showing the behaviour it is named for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "intentguide/core/trial.hpp"
#include "intentguide/sim/families.hpp"

using namespace intentguide;
using namespace intentguide::sim;

namespace {

FamilyTrialOptions clean(Family f) {
  FamilyTrialOptions o;
  o.family = f;
  o.random_sensors = false;  // exact 100 Hz, no noise
  o.change_of_mind_probability = 0.0;
  o.moving_probability = 0.0;
  return o;
}

double finalDistanceToGoal(const Trial& t) {
  const std::size_t r = t.rows() - 1;
  return (t.ee_position[r] - t.object(r, t.goal[r])).norm();
}

}  // namespace

TEST(Families, SameSeedSameTrialBytesAndOtherSeedOtherTrial) {
  for (Family f : allFamilies()) {
    FamilyTrialOptions o;
    o.family = f;
    const std::string a = formatTrialCsv(generateFamilyTrial(o, 42));
    EXPECT_EQ(a, formatTrialCsv(generateFamilyTrial(o, 42))) << toString(f);
    EXPECT_NE(a, formatTrialCsv(generateFamilyTrial(o, 43))) << toString(f);
    // Written trials pass the contract reader.
    const Trial back = parseTrialCsv(a, "family.csv");
    EXPECT_GT(back.rows(), 20u);
    EXPECT_EQ(back.meta("family").value_or(""), toString(f));
  }
}

TEST(Families, EveryFamilyEndsAtItsGoal) {
  for (Family f : allFamilies()) {
    const auto suite = generateFamilySuite(clean(f), 12, 5);
    for (const auto& t : suite) {
      // The hand ends at the approach point: at most 6 cm above the object, plus a residual.
      EXPECT_LT(finalDistanceToGoal(t), 0.09) << toString(f) << " " << t.source;
      EXPECT_GE(t.num_objects, 3);
      EXPECT_LE(t.num_objects, 7);
    }
  }
}

TEST(Families, TeleopIsSlowWithPausesAndOthersAreReaches) {
  const auto teleop = generateFamilySuite(clean(Family::Teleop), 10, 3);
  for (const auto& t : teleop) {
    const double duration = t.t.back() - t.t.front();
    EXPECT_GE(duration, 4.0) << t.source;
    EXPECT_LE(duration, 100.0) << t.source;  // 60 s of strokes, then one last stroke
    // The hand stands still (no sensor noise here) for at least 1 s before the first stroke.
    std::size_t still = 0;
    while (still + 1 < t.rows() && (t.ee_position[still + 1] - t.ee_position[0]).norm() < 1e-9) ++still;
    EXPECT_GE(t.t[still] - t.t[0], 0.99) << t.source;
  }
  for (Family f : {Family::MinJerk, Family::Ofc, Family::ViaPoint}) {
    for (const auto& t : generateFamilySuite(clean(f), 10, 4)) EXPECT_LT(t.t.back() - t.t.front(), 12.0) << toString(f);
  }
}

// Moving objects stay on the table however long the trial (they bounce off its edges), and
// a slow teleoperation trial that chases one still ends within about a minute.
TEST(Families, MovingObjectsStayOnTheTableAndTeleopTrialsEnd) {
  FamilyTrialOptions o = clean(Family::Teleop);
  o.moving_probability = 1.0;
  double longest = 0.0;
  bool moved = false;
  for (const auto& t : generateFamilySuite(o, 12, 8)) {
    longest = std::max(longest, t.t.back() - t.t.front());
    for (std::size_t r = 0; r < t.rows(); ++r)
      for (int k = 0; k < t.num_objects; ++k) {
        const Eigen::Vector3d& p = t.object(r, k);
        ASSERT_GE(p.x(), 0.25 - 1e-9) << t.source;
        ASSERT_LE(p.x(), 0.85 + 1e-9) << t.source;
        ASSERT_LE(std::abs(p.y()), 0.45 + 1e-9) << t.source;
        moved = moved || (p - t.object(0, k)).norm() > 0.3;
      }
    EXPECT_LT(finalDistanceToGoal(t), 0.15) << t.source;
  }
  EXPECT_TRUE(moved);        // long enough for objects to travel (and bounce)
  EXPECT_LE(longest, 80.0);  // ≤ 8 s still, strokes until 60 s, then one last stroke of ≤ 4 s
}

TEST(Families, ViaPointDetoursAndHesitantHovers) {
  // Via-point paths are longer than the straight line by more than a minimum-jerk reach's bow.
  double ratio_via = 0, ratio_mj = 0;
  for (Family f : {Family::ViaPoint, Family::MinJerk}) {
    const auto suite = generateFamilySuite(clean(f), 20, 8);
    double sum = 0;
    for (const auto& t : suite) {
      double path = 0;
      for (std::size_t r = 1; r < t.rows(); ++r) path += (t.ee_position[r] - t.ee_position[r - 1]).norm();
      sum += path / (t.ee_position.back() - t.ee_position.front()).norm();
    }
    (f == Family::ViaPoint ? ratio_via : ratio_mj) = sum / static_cast<double>(suite.size());
  }
  EXPECT_GT(ratio_via, ratio_mj + 0.05);
  // Hesitant reaches hover: the hand stays within 3 cm of one point for 0.4 s or more, at
  // least 8 cm from the goal; plain minimum-jerk reaches do not.
  auto hovers = [](const Trial& t) {
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if ((t.ee_position[r] - t.object(r, t.goal[r])).norm() < 0.08 || (t.ee_position[r] - t.ee_position[0]).norm() < 0.08)
        continue;
      std::size_t e = r;
      while (e + 1 < t.rows() && (t.ee_position[e + 1] - t.ee_position[r]).norm() < 0.03) ++e;
      if (t.t[e] - t.t[r] >= 0.4) return true;
    }
    return false;
  };
  int hesitant = 0, plain = 0;
  for (const auto& t : generateFamilySuite(clean(Family::Hesitant), 10, 9)) hesitant += hovers(t) ? 1 : 0;
  for (const auto& t : generateFamilySuite(clean(Family::MinJerk), 10, 9)) plain += hovers(t) ? 1 : 0;
  EXPECT_GE(hesitant, 8);
  EXPECT_LE(plain, 2);
}

// Joystick teleoperation moves in one mode at a time: while the hand moves, its velocity is
// level (the x-y mode) or vertical (z), seldom anything between; it stands still at first, and
// the tool never turns (its modes are left out). A minimum-jerk reach moves every way at once.
TEST(Families, JoystickMovesInOneModeAtATime) {
  const auto share_in_one_mode = [](const std::vector<Trial>& suite) {
    int moving = 0, in_mode = 0;
    for (const auto& t : suite)
      for (std::size_t r = 1; r < t.rows(); ++r) {
        const Eigen::Vector3d v = (t.ee_position[r] - t.ee_position[r - 1]) / (t.t[r] - t.t[r - 1]);
        if (v.norm() < 0.01) continue;
        ++moving;
        in_mode += std::abs(v.z()) < 0.15 * v.norm() || v.head<2>().norm() < 0.15 * v.norm() ? 1 : 0;
      }
    return static_cast<double>(in_mode) / std::max(moving, 1);
  };
  const auto joystick = generateFamilySuite(clean(Family::Joystick), 12, 6);
  EXPECT_GT(share_in_one_mode(joystick), 0.9);
  EXPECT_LT(share_in_one_mode(generateFamilySuite(clean(Family::MinJerk), 12, 6)), 0.6);
  for (const auto& t : joystick) {
    EXPECT_EQ(t.meta("wrist").value_or(""), "fixed") << t.source;
    for (std::size_t r = 1; r < t.rows(); ++r) ASSERT_LT(t.ee_orientation[r].angularDistance(t.ee_orientation[0]), 1e-9);
    std::size_t still = 0;
    while (still + 1 < t.rows() && (t.ee_position[still + 1] - t.ee_position[0]).norm() < 1e-6) ++still;
    EXPECT_GE(t.t[still] - t.t[0], 0.9) << t.source;
    EXPECT_LE(t.t.back() - t.t.front(), 100.0) << t.source;
  }
}

TEST(Families, ChangesOfMindAreLabelledAndFollowed) {
  FamilyTrialOptions o = clean(Family::Ofc);
  o.change_of_mind_probability = 1.0;
  for (Family f : allFamilies()) {
    o.family = f;
    for (const auto& t : generateFamilySuite(o, 6, 11)) {
      std::set<int> goals(t.goal.begin(), t.goal.end());
      EXPECT_EQ(goals.size(), 2u) << toString(f) << " " << t.source;
      EXPECT_EQ(t.meta("goal_changes").value_or(""), "1");
      EXPECT_LT(finalDistanceToGoal(t), 0.09) << toString(f) << " " << t.source << " " << t.t.back();  // reached the new goal
    }
  }
}

TEST(Families, SensorConditionsAreApplied) {
  FamilyTrialOptions o = clean(Family::MinJerk);
  o.sensors.rate_hz = 30.0;
  o.sensors.position_only = true;
  o.sensors.drop_probability = 0.2;
  const Trial t = generateFamilyTrial(o, 7);
  EXPECT_FALSE(t.has_orientation);
  const double mean_dt = (t.t.back() - t.t.front()) / static_cast<double>(t.rows() - 1);
  EXPECT_NEAR(mean_dt, 1.0 / (30.0 * 0.8), 0.012);  // 30 Hz less 20 % dropped
  // Position noise: jitter of a still hand's samples is the configured sigma.
  o.sensors = {};
  o.sensors.position_noise_m = 0.002;
  o.family = Family::Teleop;  // long still start
  const Trial n = generateFamilyTrial(o, 8);
  std::vector<double> x;
  for (std::size_t r = 0; r < 80; ++r) x.push_back(n.ee_position[r].x());
  double m = 0, v = 0;
  for (double xi : x) m += xi / static_cast<double>(x.size());
  for (double xi : x) v += (xi - m) * (xi - m) / static_cast<double>(x.size() - 1);
  EXPECT_NEAR(std::sqrt(v), 0.002, 0.0006);
  // Randomised conditions stay within the documented ranges.
  Rng rng(1);
  for (int i = 0; i < 200; ++i) {
    const SensorConditions s = randomSensorConditions(rng);
    EXPECT_GE(s.rate_hz, 20.0);
    EXPECT_LE(s.rate_hz, 200.0);
    EXPECT_GE(s.position_noise_m, 0.0005);
    EXPECT_LE(s.position_noise_m, 0.003);
  }
  EXPECT_THROW((void)familyFromString("robot"), std::invalid_argument);
  EXPECT_EQ(familyFromString("viapoint"), Family::ViaPoint);
}
