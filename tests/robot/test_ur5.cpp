#include <gtest/gtest.h>

#include <numbers>

#include "../support/counting_allocator.hpp"
#include "intentguide/core/rng.hpp"
#include "intentguide/robot/ur5.hpp"
#include "intentguide/robot/velocity_controller.hpp"

using namespace intentguide;
using namespace intentguide::robot;
constexpr double kPi = std::numbers::pi;

namespace {
Joints J(double a, double b, double c, double d, double e, double f) { return (Joints() << a, b, c, d, e, f).finished(); }
Joints randomJoints(Rng& rng) {
  Joints q;
  for (int i = 0; i < kJoints; ++i) q[i] = rng.uniform(-kPi, kPi);
  return q;
}
}  // namespace

// Published ur_kinematics FK vectors (base_link -> ee_link, UR5).
TEST(Ur5Fk, PublishedVectors) {
  Ur5Kinematics kin;
  EXPECT_TRUE(kin.fk(J(0, 0, 0, 0, 0, 0)).position.isApprox(Eigen::Vector3d(0.81725, 0.19145, -0.005491), 1e-6));
  EXPECT_LT((kin.fk(J(0, -kPi / 2, 0, -kPi / 2, 0, 0)).position - Eigen::Vector3d(0, 0.19145, 1.001059)).norm(), 1e-6);
  EXPECT_LT((kin.fk(J(0, -kPi / 2, kPi / 2, -kPi / 2, -kPi / 2, 0)).position - Eigen::Vector3d(0.4869, 0.10915, 0.431859)).norm(),
            1e-6);
  EXPECT_LT((kin.fkEeLink(J(0, 0, 0, 0, 0, 0)).position - Eigen::Vector3d(0.81725, 0.19145, -0.005491)).norm(), 1e-6);
}

TEST(Ur5Fk, HomePosePointsTheToolDownAndEeLinkXIsToolZ) {
  Ur5Kinematics kin;
  const Joints q = J(0, -kPi / 2, kPi / 2, -kPi / 2, -kPi / 2, 0);
  const Pose tool0 = kin.fk(q);
  EXPECT_TRUE(tool0.zAxis().isApprox(Eigen::Vector3d(0, 0, -1), 1e-9));
  Rng rng(3);
  for (int i = 0; i < 20; ++i) {
    const Joints r = randomJoints(rng);
    const Eigen::Matrix3d ee = kin.fkEeLink(r).orientation.toRotationMatrix();
    EXPECT_TRUE(ee.col(0).isApprox(kin.fk(r).zAxis(), 1e-9));
  }
}

TEST(Ur5Jacobian, MatchesFiniteDifferencesOfFk) {
  Ur5Kinematics kin;
  Rng rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Joints q = randomJoints(rng);
    const Jacobian j = kin.jacobian(q);
    const Pose p0 = kin.fk(q);
    for (int i = 0; i < kJoints; ++i) {
      Joints dq = Joints::Zero();
      dq[i] = 1e-6;
      const Pose p1 = kin.fk(q + dq);
      const Eigen::Vector3d v = (p1.position - p0.position) / 1e-6;
      const Eigen::AngleAxisd w(p1.orientation * p0.orientation.conjugate());
      EXPECT_LT((j.col(i).head<3>() - v).norm(), 1e-5);
      EXPECT_LT((j.col(i).tail<3>() - w.axis() * w.angle() / 1e-6).norm(), 1e-5);
    }
  }
}

TEST(Ur5Manipulability, VanishesAtSingularitiesAndIsPositiveElsewhere) {
  Ur5Kinematics kin;
  EXPECT_LT(kin.manipulability(J(0.3, -1.0, 0.0, -1.2, 1.0, 0.0)), 1e-6);  // elbow stretched
  EXPECT_LT(kin.manipulability(J(0.3, -1.0, 1.2, -1.2, 0.0, 0.0)), 1e-6);  // wrist: q5 = 0
  const double home = kin.manipulability(J(0, -kPi / 2, kPi / 2, -kPi / 2, -kPi / 2, 0));
  EXPECT_GT(home, 0.01);
  // Yoshikawa measure equals the product of the Jacobian's singular values.
  const Joints q = J(0.4, -1.1, 1.3, -1.7, -1.2, 0.3);
  const Eigen::MatrixXd jq = kin.jacobian(q);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(jq);
  EXPECT_NEAR(kin.manipulability(q), svd.singularValues().prod(), 1e-12);
}

TEST(Ur5Ik, RoundTripFromNearbySeedsAlwaysSucceeds) {
  Ur5Kinematics kin;
  Rng rng(5);
  int ok = 0;
  for (int i = 0; i < 300; ++i) {
    const Joints q = randomJoints(rng);
    if (kin.manipulability(q) < 1e-3) continue;
    Joints seed = q;
    for (int k = 0; k < kJoints; ++k) seed[k] += rng.uniform(-0.1, 0.1);
    Joints sol;
    const Pose target = kin.fk(q);
    ASSERT_EQ(kin.ik(target, seed, sol, 0), IkResult::Success) << "pose " << i;
    const Pose reached = kin.fk(sol);
    EXPECT_LT((reached.position - target.position).norm(), 1e-5);
    EXPECT_LT(rotationDistance(reached.orientation, target.orientation), 1e-4);
    EXPECT_LT((sol - q).cwiseAbs().maxCoeff(), 0.5) << "solution stays on the seed's branch";
    ++ok;
  }
  EXPECT_GT(ok, 250);
}

TEST(Ur5Ik, RandomSeedsWithRestartsSolveNearlyAll) {
  Ur5Kinematics kin;
  Rng rng(9);
  int ok = 0;
  constexpr int n = 200;
  for (int i = 0; i < n; ++i) {
    const Pose target = kin.fk(randomJoints(rng));
    Joints sol;
    ok += kin.ik(target, randomJoints(rng), sol) == IkResult::Success ? 1 : 0;
  }
  EXPECT_GE(ok, 196);  // DEPENDENCIES.md measured 995/1000 with 5 restarts
}

TEST(Ur5Ik, UnreachablePoseFailsCleanly) {
  Ur5Kinematics kin;
  Joints sol = Joints::Constant(7.0);
  Pose far;
  far.position = {2.0, 0.0, 0.5};
  EXPECT_EQ(kin.ik(far, Joints::Zero(), sol, 1), IkResult::NoConvergence);
  EXPECT_EQ(sol, Joints::Constant(7.0)) << "output untouched on failure";
}

TEST(VelocityController, TracksTargetWithinSpeedLimits) {
  Ur5Kinematics kin;
  VelocityController ctl(kin);
  KinematicArm arm;
  arm.q = J(0, -kPi / 2, kPi / 2, -kPi / 2, -kPi / 2, 0);
  Pose target = kin.fk(arm.q);
  target.position += Eigen::Vector3d(0.15, -0.20, -0.10);
  target.orientation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()) * target.orientation;
  const double dt = 1.0 / 125.0;
  for (int i = 0; i < 250; ++i) {
    const ControlOutput u = ctl.compute(target, arm.q);
    ASSERT_NE(u.status, ControlStatus::IkFailed);
    EXPECT_LE(u.velocity.cwiseAbs().maxCoeff(), kin.params().max_velocity.maxCoeff() + 1e-12);
    arm.step(u.velocity, dt, kin.params());
  }
  const Pose reached = kin.fk(arm.q);
  EXPECT_LT((reached.position - target.position).norm(), 1e-4);
  EXPECT_LT(rotationDistance(reached.orientation, target.orientation), 1e-3);
}

TEST(VelocityController, BigStepIsVelocityLimitedAndSingularityIsSlowedDown) {
  Ur5Kinematics kin;
  VelocityController ctl(kin, VelocityControllerConfig{.gain = 8.0, .max_joint_jump = 3.0});
  const Joints q = J(0, -kPi / 2, kPi / 2, -kPi / 2, -kPi / 2, 0);
  Joints far_q = q;
  far_q[0] += 1.5;
  const ControlOutput u = ctl.compute(kin.fk(far_q), q);
  EXPECT_EQ(u.status, ControlStatus::VelocityLimited);
  EXPECT_NEAR(u.velocity.cwiseAbs().maxCoeff(), kin.params().max_velocity[0], 1e-9);
  // Near the wrist singularity (q5 small) the same step is slowed.
  Joints near_sing = J(0.2, -1.2, 1.4, -1.6, 0.02, 0.0);
  Joints moved = near_sing;
  moved[0] += 0.01;
  const ControlOutput s = ctl.compute(kin.fk(moved), near_sing);
  EXPECT_EQ(s.status, ControlStatus::NearSingularity);
  EXPECT_LT(s.speed_scale, 0.5);
  EXPECT_LT(s.manipulability, ctl.config().singularity_slowdown);
}

// A target whose IK solution turns the base 1 rad (more than max_joint_jump 0.6): the arm used
// to hold still there for good (a fast guided reach left the target 8 cm ahead and the
// simulated operator stuck for the rest of the trial); it now steps toward it and gets there.
TEST(VelocityController, FollowsATargetTooFarForOneStepThroughPosesPartWay) {
  Ur5Kinematics kin;
  VelocityController ctl(kin);
  KinematicArm arm;
  arm.q = J(0, -kPi / 2, kPi / 2, -kPi / 2, -kPi / 2, 0);
  Joints far_q = arm.q;
  far_q[0] += 1.0;
  const Pose target = kin.fk(far_q);
  Joints direct;
  ASSERT_EQ(kin.ik(target, arm.q, direct, 0), IkResult::Success);
  ASSERT_GT((direct - arm.q).cwiseAbs().maxCoeff(), ctl.config().max_joint_jump);
  const long before = testing_support::allocations();
  const ControlOutput first = ctl.compute(target, arm.q);
  EXPECT_EQ(testing_support::allocations() - before, 0) << "the controller runs in the robot loop";
  EXPECT_EQ(first.status, ControlStatus::TargetFar);
  EXPECT_GT(first.velocity.norm(), 0.0);
  EXPECT_STREQ(toString(first.status), "target far: stepping toward it");
  const double dt = 1.0 / 125.0;
  for (int i = 0; i < 375; ++i) {
    const ControlOutput u = ctl.compute(target, arm.q);
    ASSERT_NE(u.status, ControlStatus::IkFailed) << "step " << i;
    EXPECT_LE(u.velocity.cwiseAbs().maxCoeff(), kin.params().max_velocity.maxCoeff() + 1e-12);
    arm.step(u.velocity, dt, kin.params());
  }
  const Pose reached = kin.fk(arm.q);
  EXPECT_LT((reached.position - target.position).norm(), 1e-4);
  EXPECT_LT(rotationDistance(reached.orientation, target.orientation), 1e-3);
  EXPECT_EQ(ctl.compute(target, arm.q).status, ControlStatus::Ok);
  // Out of reach (2 m away): the arm goes as far toward it as it can, then holds still.
  Pose beyond = target;
  beyond.position = {2.0, 0.0, 0.4};
  const double start = (kin.fk(arm.q).position - beyond.position).norm();
  ControlOutput last;
  for (int i = 0; i < 1000; ++i) {
    last = ctl.compute(beyond, arm.q);
    arm.step(last.velocity, dt, kin.params());
  }
  EXPECT_EQ(last.status, ControlStatus::IkFailed);
  EXPECT_EQ(last.velocity.norm(), 0.0);
  EXPECT_LT((kin.fk(arm.q).position - beyond.position).norm(), start - 0.1);
}

TEST(Ur5Frames, LastJointFrameIsTool0AndFirstIsTheDhBase) {
  Ur5Kinematics kin;
  Rng rng(11);
  for (int i = 0; i < 20; ++i) {
    const Joints q = randomJoints(rng);
    const auto f = kin.jointFrames(q);
    EXPECT_LT((f[6].position - kin.fk(q).position).norm(), 1e-12);
    EXPECT_LT(f[6].orientation.angularDistance(kin.fk(q).orientation), 1e-12);
    EXPECT_LT(f[0].position.norm(), 1e-12);
    EXPECT_NEAR(f[1].position.z(), kin.params().d1, 1e-12);  // shoulder joint height
  }
}

// At q = 0 the UR5 lies stretched along +x of base_link: ur_description puts the upper arm
// tube 0.13585 m along +y at the shoulder height, the forearm 0.01615 m along +y.
TEST(Ur5Capsules, FollowTheLinkGeometryAtZero) {
  Ur5Kinematics kin;
  const auto caps = ur5LinkCapsules(kin, Joints::Zero(), 0.0);
  const double d1 = kin.params().d1;
  const Eigen::Vector3d upper_mid(0.2125, 0.13585, d1), fore_mid(0.425 + 0.196125, 0.01615, d1);
  auto inside = [&](const Eigen::Vector3d& p) {
    int n = 0;
    for (const auto& c : caps) n += c.axisDistance(p) <= c.radius ? 1 : 0;
    return n;
  };
  EXPECT_LT(caps[2].axisDistance(upper_mid), 1e-9);
  EXPECT_LT(caps[4].axisDistance(fore_mid), 1e-9);
  EXPECT_GE(inside(kin.fk(Joints::Zero()).position), 1);              // the flange
  EXPECT_GE(inside(Eigen::Vector3d(0, 0, 0.02)), 1);                  // the base
  EXPECT_EQ(inside(Eigen::Vector3d(0.3, -0.3, d1)), 0);               // beside the arm
  EXPECT_EQ(inside(Eigen::Vector3d(0.2125, 0.13585, d1 + 0.07)), 0);  // just above the upper arm
  const auto padded = ur5LinkCapsules(kin, Joints::Zero(), 0.02);
  EXPECT_NEAR(padded[2].radius - caps[2].radius, 0.02, 1e-12);
}
