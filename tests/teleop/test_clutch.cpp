#include <gtest/gtest.h>

#include <numbers>

#include "intentguide/teleop/clutch_mapping.hpp"

using namespace intentguide;
using namespace intentguide::teleop;

namespace {
ClutchMappingConfig rotatedConfig() {
  ClutchMappingConfig c;
  c.device_to_robot = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.position_scale = 3.0;
  return c;
}
Pose at(double x, double y, double z) { return Pose{{x, y, z}, Eigen::Quaterniond::Identity()}; }
}  // namespace

TEST(ClutchMapping, PressAnchorsThenMapsScaledRotatedDisplacement) {
  ClutchMapping m(rotatedConfig());
  const Pose robot = at(0.4, 0.1, 0.3);
  m.reset(robot);
  EXPECT_EQ(m.update(at(0.01, 0.02, 0.0), true, robot), MappingStatus::Engaged);
  EXPECT_TRUE(m.target().position.isApprox(robot.position)) << "no jump on press";
  m.update(at(0.03, 0.02, 0.01), true, robot);  // handle +2 cm x, +1 cm z
  // Rz(90°) maps device x to robot y; scale 3.
  EXPECT_TRUE(m.target().position.isApprox(Eigen::Vector3d(0.4, 0.1 + 0.06, 0.33), 1e-12));
}

TEST(ClutchMapping, OrientationDeltaIsConjugatedByTheDeviceRotation) {
  ClutchMapping m(rotatedConfig());
  Pose robot = at(0.4, 0.1, 0.3);
  robot.orientation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY());
  m.reset(robot);
  Pose h = at(0, 0, 0);
  m.update(h, true, robot);
  h.orientation = Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitX());  // roll the handle about device x
  m.update(h, true, robot);
  // Device x is robot y: the robot rotates 0.25 rad about world y, applied before s_R(t0).
  const Eigen::Quaterniond expected = Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitY()) * robot.orientation;
  EXPECT_LT(rotationDistance(m.target().orientation, expected), 1e-12);
}

TEST(ClutchMapping, ReleaseFreezesAndRepressReanchors) {
  ClutchMapping m(rotatedConfig());
  const Pose robot = at(0.4, 0.1, 0.3);
  m.reset(robot);
  m.update(at(0, 0, 0), true, robot);
  m.update(at(0.02, 0, 0), true, robot);
  const Eigen::Vector3d held = m.target().position;
  EXPECT_EQ(m.update(at(0.05, 0.05, 0.05), false, robot), MappingStatus::Frozen);
  EXPECT_TRUE(m.target().position.isApprox(held));
  EXPECT_FALSE(m.engaged());
  // Re-press somewhere else: anchor is the robot's pose now; no jump.
  const Pose robot_now = at(0.45, 0.12, 0.3);
  m.update(at(0.05, 0.05, 0.05), true, robot_now);
  EXPECT_TRUE(m.target().position.isApprox(robot_now.position));
  m.update(at(0.05, 0.04, 0.05), true, robot_now);  // device -1 cm y -> robot +3 cm x (Rz90: y -> -x)
  EXPECT_TRUE(m.target().position.isApprox(robot_now.position + Eigen::Vector3d(0.03, 0, 0), 1e-12));
}

TEST(ClutchMapping, WorkspaceClampsTableHeightAndReach) {
  ClutchMappingConfig c;
  c.position_scale = 10.0;
  ClutchMapping m(c);
  const Pose robot = at(0.4, 0.0, 0.1);
  m.reset(robot);
  m.update(at(0, 0, 0), true, robot);
  EXPECT_EQ(m.update(at(0, 0, -0.05), true, robot), MappingStatus::Clamped);
  EXPECT_NEAR(m.target().position.z(), c.workspace.table_z + c.workspace.min_height, 1e-12);
  m.update(at(0.2, 0, 0), true, robot);
  EXPECT_NEAR((m.target().position - c.workspace.shoulder).norm(), c.workspace.max_reach, 1e-9);
  m.update(at(-0.04, 0, 0), true, robot);  // x = 0: into the base column
  EXPECT_GE(std::hypot(m.target().position.x(), m.target().position.y()), c.workspace.min_reach - 1e-12);
}

TEST(ClutchMapping, HandleForInvertsTheMapping) {
  ClutchMapping m(rotatedConfig());
  Pose robot = at(0.4, 0.1, 0.3);
  robot.orientation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY());
  m.reset(robot);
  m.update(at(0.01, -0.02, 0.03), true, robot);
  Pose desired;
  desired.position = {0.5, -0.05, 0.25};
  desired.orientation = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()) * robot.orientation;
  const Pose h = m.handleFor(desired);
  m.update(h, true, robot);
  EXPECT_TRUE(m.target().position.isApprox(desired.position, 1e-12));
  EXPECT_LT(rotationDistance(m.target().orientation, desired.orientation), 1e-9);
}
