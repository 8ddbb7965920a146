// TeleopBridge: what the ROS node does besides converting messages.
#include <gtest/gtest.h>

#include "intentguide/runtime/teleop_bridge.hpp"

using namespace intentguide;
using namespace intentguide::runtime;

namespace {
BridgeConfig quiet() {
  BridgeConfig c;
  c.runtime.control.shaping.confidence_scaling = false;
  return c;
}
const std::vector<Eigen::Vector3d> kObjects{{0.6, -0.2, 0.05}, {0.6, 0.3, 0.05}, {0.4, 0.45, 0.05}};

// Drives the bridge toward object 0 for `seconds`, objects refreshed at 10 Hz until `objects_until`.
void reach(TeleopBridge& b, double& t, double seconds, double objects_until = 1e9) {
  const Eigen::Vector3d start(0.25, 0.1, 0.3);
  for (const double end = t + seconds; t < end; t += 1e-3) {
    Pose ee;
    ee.position = start + (kObjects[0] - start) * std::min(0.5, 0.3 * t);
    b.setEePose(t, ee);
    if (t < objects_until && std::fmod(t, 0.1) < 1e-3) b.setObjects(t, kObjects);
    b.step(t, 1e-3);
  }
}
}  // namespace

TEST(TeleopBridge, PullsTowardTheGoalAndProbabilitiesSumToOne) {
  TeleopBridge b(intent::makeBayes(), quiet());
  b.setClutch(true);
  double t = 0;
  reach(b, t, 1.0);
  const auto& out = b.step(t, 1e-3);
  EXPECT_EQ(out.count, 3);
  EXPECT_EQ(out.control.goal, 0);
  EXPECT_GT(out.control.force.norm(), 0.5);
  double sum = 0;
  for (int i = 0; i < out.count; ++i) sum += out.probabilities[i];
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

TEST(TeleopBridge, StaleObjectsRampTheForceToZero) {
  BridgeConfig c = quiet();
  c.objects_timeout = 0.2;
  TeleopBridge b(intent::makeBayes(), c);
  b.setClutch(true);
  double t = 0;
  reach(b, t, 1.0, 0.5);  // the object stream stops at 0.5 s
  const auto& out = b.step(t, 1e-3);
  EXPECT_EQ(out.count, 0);
  EXPECT_EQ(out.control.fault, Fault::NoObjects);
  EXPECT_EQ(out.control.force.norm(), 0.0);
  // It comes back: a new scene restarts the prediction, and the force returns.
  b.setObjects(t, kObjects);
  reach(b, t, 1.0);
  EXPECT_EQ(b.step(t, 1e-3).count, 3);
  EXPECT_GT(b.step(t, 1e-3).control.force.norm(), 0.5);
}

TEST(TeleopBridge, RobotCommandFollowsTheHandleOnlyWhileTheClutchIsPressed) {
  BridgeConfig c = quiet();
  TeleopBridge b(intent::makeBayes(), c);
  robot::Ur5Kinematics kin;
  const robot::Joints q = (robot::Joints() << 0.0, -1.57, 1.57, -1.57, -1.57, 0.0).finished();
  b.setJoints(0.0, q, true);  // EE from FK
  EXPECT_LT((b.ee().position - kin.fk(q).position).norm(), 1e-12);
  Pose handle;
  b.setHandle(handle);
  EXPECT_FALSE(b.command(0.0).valid) << "clutch released: nothing to send";
  b.setClutch(true);
  EXPECT_TRUE(b.command(0.01).valid);
  handle.position = Eigen::Vector3d(0.01, 0, 0);  // 1 cm on the handle = 5 cm for the robot
  b.setHandle(handle);
  b.setJoints(0.02, q, true);
  const RobotCommand& cmd = b.command(0.02);
  ASSERT_TRUE(cmd.valid);
  EXPECT_NEAR((cmd.target.position - kin.fk(q).position).norm(), 0.05, 1e-9);
  EXPECT_GT(cmd.linear.normalized().dot((cmd.target.position - b.ee().position).normalized()), 0.999);
  EXPECT_LE(cmd.linear.norm(), c.max_twist_speed + 1e-12);
  // The joint velocities move the flange toward the target.
  const Eigen::Vector3d v = kin.jacobian(q).topRows<3>() * cmd.joint_velocity;
  EXPECT_GT(v.dot(cmd.target.position - b.ee().position), 0.0);
  // Joint state stale: still a twist (MoveIt Servo), but no joint velocities.
  EXPECT_EQ(b.command(1.0).joint_velocity.norm(), 0.0);
}
