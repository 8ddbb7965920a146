// The session core: inputs in, force and robot command out, its fault policy, its schedule
// and its config checks; the prediction thread; the closed loop with a plant and an operator.
#include <gtest/gtest.h>

#include "../support/oracle.hpp"

#include <chrono>
#include <numbers>
#include <thread>

#include "intentguide/session/closed_loop.hpp"
#include "intentguide/sim/trial_runner.hpp"

using namespace intentguide;
using namespace intentguide::session;

namespace {
SessionConfig quiet() {
  SessionConfig c;
  c.runtime.control.shaping.confidence_scaling = false;
  return c;
}
const std::vector<Eigen::Vector3d> kObjects{{0.6, -0.2, 0.05}, {0.6, 0.3, 0.05}, {0.4, 0.45, 0.05}};

// Drives the bridge toward object 0 for `seconds`, objects refreshed at 10 Hz until `objects_until`.
void reach(Session& b, double& t, double seconds, double objects_until = 1e9) {
  const Eigen::Vector3d start(0.25, 0.1, 0.3);
  for (const double end = t + seconds; t < end; t += 1e-3) {
    Pose ee;
    ee.position = start + (kObjects[0] - start) * std::min(0.5, 0.3 * t);
    b.setEePose(t, ee);
    if (t < objects_until && std::fmod(t, 0.1) < 1e-3) b.setObjects(t, kObjects);
    b.tick(t);
  }
}
}  // namespace

TEST(Session, PullsTowardTheGoalAndProbabilitiesSumToOne) {
  Session b(intent::makeBayes(), quiet());
  b.setClutch(true);
  double t = 0;
  reach(b, t, 1.0);
  const auto& out = b.tick(t);
  EXPECT_EQ(out.count, 3);
  EXPECT_EQ(out.control.goal, 0);
  EXPECT_GT(out.control.force.norm(), 0.5);
  double sum = 0;
  for (int i = 0; i < out.count; ++i) sum += out.probabilities[i];
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

// `tcp_m`: the force pulls the tool point, not the flange, toward the goal (tool z along
// world −y, the fingertips 0.15 m out; an object 0.2 m along +x of them: a pull along +x).
TEST(Session, TheForcePullsTheToolPoint) {
  SessionConfig c = quiet();
  c.runtime.control.agreement_gating = false;
  c.runtime.control.tcp = Eigen::Vector3d(0, 0, 0.15);
  Session b(intent::makeBayes(), c);
  b.setClutch(true);
  Pose ee;
  ee.position = Eigen::Vector3d(0.4, 0.1, 0.3);
  ee.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()));
  const std::vector<Eigen::Vector3d> object{ee.position + Eigen::Vector3d(0.2, -0.15, 0)};
  double t = 0;
  for (; t < 0.5; t += 1e-3) {
    b.setEePose(t, ee);
    if (std::fmod(t, 0.1) < 1e-3) b.setObjects(t, object);
    b.tick(t);
  }
  const auto& out = b.tick(t);
  ASSERT_GT(out.control.force.norm(), 0.1);
  EXPECT_GT(out.control.force.normalized().dot(Eigen::Vector3d::UnitX()), 0.999) << out.control.force.transpose();
}

TEST(Session, StaleObjectsRampTheForceToZero) {
  SessionConfig c = quiet();
  c.objects_timeout = 0.2;
  Session b(intent::makeBayes(), c);
  b.setClutch(true);
  double t = 0;
  reach(b, t, 1.0, 0.5);  // the object stream stops at 0.5 s
  const auto& out = b.tick(t);
  EXPECT_EQ(out.count, 0);
  EXPECT_EQ(out.control.fault, runtime::Fault::NoObjects);
  EXPECT_EQ(out.control.force.norm(), 0.0);
  // It comes back: a new scene restarts the prediction, and the force returns.
  b.setObjects(t, kObjects);
  reach(b, t, 1.0);
  EXPECT_EQ(b.tick(t).count, 3);
  EXPECT_GT(b.tick(t).control.force.norm(), 0.5);
}

TEST(Session, RobotCommandFollowsTheHandleOnlyWhileTheClutchIsPressed) {
  SessionConfig c = quiet();
  Session b(intent::makeBayes(), c);
  robot::Ur5Kinematics kin;
  const robot::Joints q = (robot::Joints() << 0.0, -1.57, 1.57, -1.57, -1.57, 0.0).finished();
  b.setJoints(0.0, q, true);  // EE from FK
  EXPECT_LT((b.ee().position - kin.fk(q).position).norm(), 1e-12);
  Pose handle;
  b.setHandle(handle);
  EXPECT_FALSE(b.commandNow(0.0).valid) << "clutch released: nothing to send";
  b.setClutch(true);
  EXPECT_TRUE(b.commandNow(0.01).valid);
  handle.position = Eigen::Vector3d(0.01, 0, 0);  // 1 cm on the handle = 5 cm for the robot
  b.setHandle(handle);
  b.setJoints(0.02, q, true);
  const RobotCommand& cmd = b.commandNow(0.02);
  ASSERT_TRUE(cmd.valid);
  EXPECT_NEAR((cmd.target.position - kin.fk(q).position).norm(), 0.05, 1e-9);
  EXPECT_GT(cmd.linear.normalized().dot((cmd.target.position - b.ee().position).normalized()), 0.999);
  EXPECT_LE(cmd.linear.norm(), c.max_twist_speed + 1e-12);
  // The joint velocities move the flange toward the target.
  const Eigen::Vector3d v = kin.jacobian(q).topRows<3>() * cmd.joint_velocity;
  EXPECT_GT(v.dot(cmd.target.position - b.ee().position), 0.0);
  // Joint state stale: still a twist (MoveIt Servo), but no joint velocities.
  EXPECT_EQ(b.commandNow(1.0).joint_velocity.norm(), 0.0);
}

TEST(Session, ConfigChecksNameTheFieldThatDisagrees) {
  auto message = [](const SessionConfig& c) {
    try {
      Session s(nullptr, c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SessionConfig c;
  EXPECT_EQ(message(c), "");
  c.robot_rate = 2000.0;  // above the 1 kHz device rate
  EXPECT_NE(message(c).find("robot_rate"), std::string::npos) << message(c);
  c = {};
  c.runtime.control.prediction_timeout = c.runtime.control.prediction_period;  // every prediction stale
  EXPECT_NE(message(c).find("prediction_timeout"), std::string::npos) << message(c);
  c = {};
  c.runtime.control.ee_timeout = 0.001;  // shorter than the 8 ms robot period the EE pose comes at
  EXPECT_NE(message(c).find("ee_timeout"), std::string::npos) << message(c);
  c = {};
  c.runtime.control.shaping.device_to_robot(0, 0) = 2.0;
  EXPECT_NE(message(c).find("device_to_robot"), std::string::npos) << message(c);
}

TEST(Session, AModelsRateIsComparedWithItsInputsNeverSilently) {
  EXPECT_EQ(checkPredictionRate(0.0, 30.0, 0.01), "");                                   // rate-free method (fusion)
  EXPECT_EQ(checkPredictionRate(100.0, 100.0, 0.01), "");                                // as trained
  EXPECT_NE(checkPredictionRate(100.0, 500.0, 0.01).find("500 Hz"), std::string::npos);  // newest pose each period: said
  try {
    (void)checkPredictionRate(100.0, 30.0, 0.01);
    ADD_FAILURE() << "30 Hz input accepted by a 100 Hz model";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("30 Hz"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)checkPredictionRate(100.0, 100.0, 0.06), std::invalid_argument);  // fed at 16.7 Hz
}

TEST(Session, TheDeviceFrameIsStatedOnceAndTheScheduleFollowsTheRates) {
  SessionConfig c;
  c.runtime.control.shaping.device_to_robot = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.mapping.device_to_robot = Eigen::Matrix3d::Identity();  // a stale copy: overwritten
  c.robot_rate = 125.0;
  Session s(intent::makeBayes(), c);
  EXPECT_LT((s.mapping().config().device_to_robot - c.runtime.control.shaping.device_to_robot).norm(), 1e-12);
  const robot::Joints q = (robot::Joints() << 0.0, -1.57, 1.57, -1.57, -1.57, 0.0).finished();
  s.setObjects(0.0, kObjects);
  int robot_periods = 0;
  for (int i = 0; i < 1000; ++i) {
    s.setJoints(i * 1e-3, q, true);
    robot_periods += s.tick(i * 1e-3).robot_period ? 1 : 0;
  }
  EXPECT_EQ(robot_periods, 125);
  EXPECT_EQ(s.stats().tick.count(), 1000u);
  EXPECT_EQ(s.stats().prediction.count(), 100u);  // every 10 ms
}

namespace {
// Certain of object 0, and now and then far too slow (a predictor that stalls).
class Stalling final : public intent::Predictor {
 public:
  [[nodiscard]] std::string name() const override { return "stalling"; }
  void reset(int n) override { n_ = n; }
  bool update(const intent::Sample&, double* probs) noexcept override {
    if (++calls_ % 10 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(150));
    for (int k = 0; k < n_; ++k) probs[k] = k == 0 ? 1.0 : 0.0;
    return true;
  }

 private:
  int n_{1};
  int calls_{0};
};
}  // namespace

// PredictionMode::Thread: the force loop never waits for the predictor; a stalled predictor
// is a stale prediction, and the force ramps to zero instead of freezing the loop.
TEST(Session, APredictionThreadNeverDelaysTheForceAndAStallIsAFault) {
  SessionConfig c = quiet();
  c.prediction_mode = PredictionMode::Thread;
  c.runtime.control.agreement_gating = false;  // the EE stands: the force, not the gate, is under test
  Session s(std::make_unique<Stalling>(), c);
  s.setClutch(true);
  const auto start = std::chrono::steady_clock::now();
  double max_tick_us = 0, max_force = 0;
  bool stale_seen = false;
  for (int i = 0; i < 1500; ++i) {  // 1.5 s paced at 1 kHz
    const double t = i * 1e-3;
    std::this_thread::sleep_until(start + std::chrono::microseconds(1000 * i));
    Pose ee;
    ee.position = Eigen::Vector3d(0.3, 0.0, 0.3);
    s.setEePose(t, ee);
    if (i % 10 == 0) s.setObjects(t, kObjects);
    const auto t0 = std::chrono::steady_clock::now();
    const TickOutput& out = s.tick(t);
    max_tick_us = std::max(max_tick_us, std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    max_force = std::max(max_force, out.control.force.norm());
    stale_seen = stale_seen || out.control.fault == runtime::Fault::StalePrediction;
  }
  // Waiting for the predictor would take 150 ms; the bound leaves room for the OS preempting a tick.
  EXPECT_LT(max_tick_us, 100000.0) << "tick() waited for the predictor (it sleeps 150 ms every 10th call)";
  EXPECT_GT(max_force, 0.5) << "the predictions arrived and guided";
  EXPECT_TRUE(stale_seen) << "a 150 ms stall is longer than the 50 ms prediction timeout";
  EXPECT_GE(s.faultCount(runtime::Fault::StalePrediction), 1);
}

// The simulator's trial runner drives the session: without a predictor the handle feels
// nothing; with one certain of the goal the reach is shorter, and the force recorded in the
// trial is the force the session produced.
TEST(ClosedLoop, TheTrialRunnerDrivesTheSessionAndGuidanceShortensTheReach) {
  Rng rng(1);
  const sim::SceneSpec scene = sim::makeScene("training", rng);
  const sim::SimConfig cfg;
  double with = 0, without = 0, max_recorded = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const int goal = static_cast<int>(seed % 4);
    const auto plain = sim::runTrial(scene, sim::operatorProfile("novice"), goal, seed, cfg);
    without += plain.duration;
    const std::size_t fx = 4, stride = plain.trial.extra_names.size();
    ASSERT_EQ(plain.trial.extra_names[fx], "force_x");
    for (std::size_t r = 0; r < plain.trial.rows(); ++r)
      for (std::size_t j = 0; j < 3; ++j) ASSERT_EQ(plain.trial.extra[r * stride + fx + j], 0.0);
    int ticks = 0;
    const auto guided =
        sim::runTrial(scene, sim::operatorProfile("novice"), goal, seed, cfg, std::make_unique<testing_support::Oracle>(goal),
                      [&](const LoopEvent& e) {
                        ++ticks;
                        EXPECT_LE(e.out.control.force.norm(), cfg.session.runtime.control.shaping.max_force + 1e-9);
                        return true;
                      });
    with += guided.duration;
    EXPECT_NEAR(ticks, guided.duration * 1000.0, 1.5);  // every device period observed
    for (std::size_t r = 0; r < guided.trial.rows(); ++r)
      max_recorded =
          std::max(max_recorded, Eigen::Vector3d(guided.trial.extra[r * stride + fx], guided.trial.extra[r * stride + fx + 1],
                                                 guided.trial.extra[r * stride + fx + 2])
                                     .norm());
  }
  EXPECT_LT(with, 0.9 * without) << "with " << with << " s, without " << without << " s";
  EXPECT_GT(max_recorded, 1.0) << "the guided trials recorded the force";
}
