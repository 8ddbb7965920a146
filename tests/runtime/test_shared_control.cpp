#include <gtest/gtest.h>

#include "../support/oracle.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "intentguide/runtime/shared_control.hpp"
#include "intentguide/sim/trial_runner.hpp"

using namespace intentguide;
using namespace intentguide::runtime;

namespace {

struct Fixture {
  std::vector<Eigen::Vector3d> objects{{0.6, -0.2, 0.05}, {0.6, 0.3, 0.05}, {0.4, 0.45, 0.05}};
  SharedControlConfig config() {
    SharedControlConfig c;
    c.shaping.confidence_scaling = false;
    return c;
  }
};

// Moves the EE straight at object 0 until the force is established; returns the controller.
std::unique_ptr<SharedControl> engaged(Fixture& f, double& t) {
  auto c = std::make_unique<SharedControl>(intent::makeBayes(), f.config(), 8);
  c->reset(3);
  const Eigen::Vector3d start(0.25, 0.1, 0.3);
  for (int i = 0; i < 300; ++i, t += 1e-3) {
    const Eigen::Vector3d p = start + (f.objects[0] - start) * (0.5 * i / 300.0);
    c->setEePose(t, p, Eigen::Quaterniond::Identity());
    c->step(t, 1e-3, f.objects.data(), 3, true);
  }
  return c;
}

}  // namespace

TEST(SharedControl, PullsTowardThePredictedGoal) {
  Fixture f;
  double t = 0;
  auto c = engaged(f, t);
  const auto& out = c->step(t, 1e-3, f.objects.data(), 3, true);
  EXPECT_EQ(out.goal, 0);
  EXPECT_EQ(out.fault, Fault::None);
  const Eigen::Vector3d ee = Eigen::Vector3d(0.25, 0.1, 0.3) + (f.objects[0] - Eigen::Vector3d(0.25, 0.1, 0.3)) * 0.5;
  EXPECT_GT(out.force.normalized().dot((f.objects[0] - ee).normalized()), 0.99) << "identity device mapping: toward object 0";
  EXPECT_LE(out.force.norm(), 12.0);
  EXPECT_GT(out.force.norm(), 0.1);
}

TEST(SharedControl, EveryFaultBringsTheForceToZeroWithin10msAndIsCountedOnce) {
  for (int kind = 0; kind < 4; ++kind) {
    Fixture f;
    double t = 0;
    auto c = engaged(f, t);
    const Eigen::Vector3d last_ee = Eigen::Vector3d(0.25, 0.1, 0.3) + (f.objects[0] - Eigen::Vector3d(0.25, 0.1, 0.3)) * 0.5;
    ASSERT_GT(c->step(t, 1e-3, f.objects.data(), 3, true).force.norm(), 0.1);
    double peak_after = 0;
    Fault seen = Fault::None;
    for (int i = 0; i < 80; ++i) {
      t += 1e-3;
      std::vector<Eigen::Vector3d> objs = f.objects;
      bool clutch = true;
      if (kind == 0) {
        // EE stream stops: no setEePose.
      } else {
        c->setEePose(t, last_ee, Eigen::Quaterniond::Identity());
        if (kind == 1) objs[1].x() = std::nan("");
        if (kind == 2) clutch = false;
        if (kind == 3) c->setEePose(t, Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Quaterniond::Identity());
      }
      const auto& out = c->step(t, 1e-3, objs.data(), 3, clutch);
      if (out.fault != Fault::None) seen = out.fault;
      // The EE timeout is 50 ms; from the fault's onset the force is zero within 10 ms.
      if (kind == 0 && i >= 50 + 10) peak_after = std::max(peak_after, out.force.norm());
      if (kind != 0 && i >= 10) peak_after = std::max(peak_after, out.force.norm());
    }
    EXPECT_EQ(peak_after, 0.0) << "fault kind " << kind;
    const Fault expected[] = {Fault::StaleEe, Fault::InvalidInput, Fault::ClutchReleased, Fault::InvalidInput};
    EXPECT_EQ(seen, expected[kind]);
    EXPECT_EQ(c->faultCount(expected[kind]), 1) << "logged once per onset";
  }
}

TEST(SharedControl, GuidanceShortensNoviceReachesInClosedLoop) {
  Rng rng(1);
  const sim::SceneSpec scene = sim::makeScene("training", rng);
  sim::SimConfig cfg;
  double with = 0, without = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const int goal = static_cast<int>(seed % 4);
    without += sim::runTrial(scene, sim::operatorProfile("novice"), goal, seed, cfg).duration;
    with += sim::runTrial(scene, sim::operatorProfile("novice"), goal, seed, cfg, intent::makeBayes()).duration;
  }
  EXPECT_LT(with, 0.95 * without) << "with " << with << " s, without " << without << " s";
}

// Field::Harmonic: the force bends around an object in the way; Field::Potential goes straight.
TEST(SharedControl, HarmonicFieldSteersAroundTheObjectInTheWay) {
  std::vector<Object> scene(2);
  scene[0].center = Eigen::Vector3d(0.7, 0.0, 0.05);  // the goal
  scene[1].center = Eigen::Vector3d(0.5, 0.0, 0.15);  // right in the way
  scene[1].size = Eigen::Vector3d(0.08, 0.08, 0.3);
  const std::vector<Eigen::Vector3d> centres{scene[0].center, scene[1].center};
  const Eigen::Vector3d ee(0.3, 0.0, 0.15);
  auto force = [&](Field field) {
    SharedControlConfig c;
    c.shaping.confidence_scaling = false;
    c.agreement_gating = false;  // the EE stands: the field's direction is under test
    c.field = field;
    c.harmonic.resolution = 0.025;
    SharedControl ctl(std::make_unique<testing_support::Oracle>(0), c, 2);
    ctl.reset(2);
    ctl.setScene(scene);
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    double t = 0;
    for (int i = 0; i < 300; ++i, t += 1e-3) {
      ctl.setEePose(t, ee, Eigen::Quaterniond::Identity());
      f = ctl.step(t, 1e-3, centres.data(), 2, true).force;
    }
    return f;
  };
  const Eigen::Vector3d straight = force(Field::Potential), around = force(Field::Harmonic);
  ASSERT_GT(straight.norm(), 0.1);
  ASSERT_GT(around.norm(), 0.1);
  const Eigen::Vector3d to_goal = (scene[0].center - ee).normalized();
  EXPECT_GT(straight.normalized().dot(to_goal), 0.999) << straight.transpose();
  EXPECT_GT(around.x(), 0.0) << around.transpose();                         // still toward the goal's side
  EXPECT_LT(around.normalized().dot(to_goal), 0.95) << around.transpose();  // but not through the obstacle
}

// Agreement gating: a prediction of object 0 pulls an operator heading there, not one who
// turns away toward object 1, nor (agreement_speed 0, the default) one who stands; with
// agreement_speed > 0 a standing operator is pulled as without gating. With the
// predicted goal's pull alone (blend_goals off) the one heading elsewhere gets none; blended
// (the default), each object's share is gated by its own agreement, so the predicted goal's
// share (0.8) goes and what is left is the small pull of the objects the operator heads to.
TEST(SharedControl, AgreementGatingPullsOnlyAnOperatorHeadingToTheGoal) {
  Fixture f;
  InputSnapshot in;
  in.count = 3;
  std::copy(f.objects.begin(), f.objects.end(), in.objects);
  in.clutch = true;
  PredictionResult p;
  p.count = 3;
  p.goal = 0;
  p.probabilities[0] = 0.8;
  p.probabilities[1] = p.probabilities[2] = 0.1;
  auto drive = [&](const SharedControlConfig& config, const Eigen::Vector3d& from, const Eigen::Vector3d& velocity,
                   double seconds) {
    GuidanceStage g(config);
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    for (double t = 0; t < seconds; t += 1e-3) {
      in.ee_position = from + velocity * t;
      in.ee_stamp = p.stamp = t;
      force = g.guide(t, 1e-3, in, p).force;
    }
    return force;
  };
  const Eigen::Vector3d start(0.3, 0.05, 0.2);
  const Eigen::Vector3d to0 = 0.1 * (f.objects[0] - start).normalized(), to1 = 0.1 * (f.objects[1] - start).normalized();
  SharedControlConfig single = f.config();
  single.blend_goals = false;
  const double toward = drive(single, start, to0, 0.3).norm();
  EXPECT_GT(toward, 0.5);
  EXPECT_LT(drive(single, start, to1, 0.3).norm(), 1e-9);
  EXPECT_LT(drive(single, start, Eigen::Vector3d::Zero(), 0.3).norm(), 1e-9);
  SharedControlConfig rest = single;
  rest.agreement_speed = 0.02;
  EXPECT_GT(drive(rest, start, Eigen::Vector3d::Zero(), 0.3).norm(), 0.5);
  EXPECT_LT(drive(rest, start, to1, 0.3).norm(), 1e-9);
  SharedControlConfig off = single;
  off.agreement_gating = false;
  EXPECT_GT(drive(off, start, to1, 0.3).norm(), 0.5);
  const Eigen::Vector3d blended = drive(f.config(), start, to1, 0.3);
  EXPECT_GT(drive(f.config(), start, to0, 0.3).norm(), 0.5);
  ASSERT_GT(blended.norm(), 1e-3);
  EXPECT_LT(blended.norm(), 0.25 * toward);
  EXPECT_GT(blended.normalized().dot(to1.normalized()), blended.normalized().dot(to0.normalized()) + 0.3);
}

namespace {
// Records the EE point each prediction reads; scores uniform.
class Recorder final : public intent::Predictor {
 public:
  explicit Recorder(Eigen::Vector3d* last) : last_(last) {}
  std::string name() const override { return "recorder"; }
  void reset(int n) override { n_ = n; }
  bool update(const intent::Sample& s, double* p) noexcept override {
    *last_ = s.ee;
    for (int k = 0; k < n_; ++k) p[k] = 1.0 / n_;
    return true;
  }

 private:
  Eigen::Vector3d* last_;
  int n_{0};
};
}  // namespace

// The tool point: with `tcp` 0.15 m along tool z and the tool turned 90° about world x (its z
// along world −y), the predictor reads the EE position 0.15 m toward −y, and the goal's pull
// starts from that point (an object 0.2 m along +x of the fingertips pulls along +x; from the
// flange it would pull 37° off it).
TEST(SharedControl, PredictionAndGuidanceReadTheToolPoint) {
  Eigen::Vector3d seen = Eigen::Vector3d::Constant(std::nan(""));
  SharedControlConfig config;
  config.shaping.confidence_scaling = false;
  config.agreement_gating = false;
  config.tcp = Eigen::Vector3d(0, 0, 0.15);
  SharedControl c(std::make_unique<Recorder>(&seen), config, 4);
  c.reset(1);
  const Eigen::Vector3d flange(0.4, 0.1, 0.3);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d tip = flange + Eigen::Vector3d(0, -0.15, 0);
  const std::vector<Eigen::Vector3d> object{tip + Eigen::Vector3d(0.2, 0, 0)};
  ControlOutput out;
  for (int i = 0; i < 200; ++i) {
    c.setEePose(i * 1e-3, flange, q);
    out = c.step(i * 1e-3, 1e-3, object.data(), 1, true);
  }
  EXPECT_NEAR((seen - tip).norm(), 0.0, 1e-12) << seen.transpose();
  EXPECT_EQ(out.goal, 0);
  ASSERT_GT(out.force.norm(), 0.1);
  EXPECT_GT(out.force.normalized().dot(Eigen::Vector3d::UnitX()), 0.999) << out.force.transpose();
}

// blend_goals: the pull is each object's force weighted by its probability. Two equally
// likely goals pull the hand toward their midpoint (off either one by the same angle), not
// toward the one the estimator names; a certain goal gets exactly the plain pull.
TEST(SharedControl, BlendedGuidancePullsAlongWhatTheLikelyGoalsShare) {
  const std::vector<Eigen::Vector3d> objects{{0.6, -0.15, 0.05}, {0.6, 0.15, 0.05}};
  InputSnapshot in;
  in.count = 2;
  std::copy(objects.begin(), objects.end(), in.objects);
  in.clutch = true;
  in.ee_position = Eigen::Vector3d(0.3, 0.0, 0.05);
  PredictionResult p;
  p.count = 2;
  p.goal = 0;
  auto pull = [&](bool blend, double p0) {
    SharedControlConfig config;
    config.shaping.confidence_scaling = false;
    config.agreement_gating = false;
    config.blend_goals = blend;
    p.probabilities[0] = p0;
    p.probabilities[1] = 1.0 - p0;
    GuidanceStage g(config);
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (double t = 0; t < 0.1; t += 1e-3) {
      in.ee_stamp = p.stamp = t;
      f = g.guide(t, 1e-3, in, p).force;
    }
    return f;
  };
  const Eigen::Vector3d to0 = (objects[0] - in.ee_position).normalized();
  const Eigen::Vector3d to_mid = (0.5 * (objects[0] + objects[1]) - in.ee_position).normalized();
  const Eigen::Vector3d plain = pull(false, 0.5), blended = pull(true, 0.5);
  ASSERT_GT(plain.norm(), 0.1);
  ASSERT_GT(blended.norm(), 0.1);
  EXPECT_GT(plain.normalized().dot(to0), 0.9999) << plain.transpose();
  EXPECT_GT(blended.normalized().dot(to_mid), 0.9999) << blended.transpose();
  EXPECT_LT(blended.norm(), plain.norm()) << "the two pulls partly cancel";
  EXPECT_NEAR((pull(true, 1.0) - pull(false, 1.0)).norm(), 0.0, 1e-12);
}
