#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "intentguide/sim/batch.hpp"
#include "intentguide/sim/operator_model.hpp"
#include "intentguide/sim/scenes.hpp"
#include "intentguide/sim/trial_runner.hpp"

using namespace intentguide;
using namespace intentguide::sim;

TEST(Scenes, EveryNamedSceneBuildsWithReachableSeparatedObjects) {
  for (const auto& name : sceneNames()) {
    Rng rng(4);
    const SceneSpec s = makeScene(name, rng, 6);
    ASSERT_FALSE(s.objects.empty()) << name;
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const Object& a = s.objects[i].object;
      EXPECT_EQ(a.id, static_cast<int>(i));
      EXPECT_NEAR(a.center.z(), 0.5 * a.size.z(), 1e-12) << "rests on the table";
      EXPECT_LT(std::hypot(a.center.x(), a.center.y()), 0.75) << name << " object " << i << " within UR5 reach";
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_GT((a.center - s.objects[j].object.center).head<2>().norm(), 0.5 * (a.size.x() + s.objects[j].object.size.x()))
            << name << ": objects " << i << " and " << j << " overlap";
    }
  }
  Rng rng(1);
  EXPECT_EQ(makeScene("objects3", rng).objects.size(), 3u);
  EXPECT_EQ(makeScene("objects7", rng).objects.size(), 7u);
  EXPECT_EQ(makeScene("training", rng).objects.size(), 4u);
  EXPECT_EQ(makeScene("random", rng, 9).objects.size(), 9u);
  EXPECT_THAT([&] { (void)makeScene("kitchen", rng); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("training")));
}

TEST(Scenes, DynamicSceneMovesObjectsAlongTheirScripts) {
  Rng rng(1);
  const SceneSpec s = makeScene("dynamic", rng);
  EXPECT_TRUE(s.isDynamic());
  const auto a = s.objectsAt(0.0);
  const auto b = s.objectsAt(2.25);  // quarter period of the 9 s oscillation
  EXPECT_TRUE(a[0].center.isApprox(b[0].center)) << "static object stays";
  EXPECT_NEAR((b[1].center - a[1].center).norm(), 0.12, 1e-9);
  EXPECT_GT((b[2].center - a[2].center).norm(), 0.01);
  EXPECT_NEAR(b[2].center.z(), a[2].center.z(), 1e-12) << "objects stay on the table";
}

TEST(OperatorModel, WithZeroForceAndNoTremorTheHandleReproducesThePlan) {
  OperatorProfile p = operatorProfile("novice");
  p.tremor_amplitude = 0.0;
  teleop::ClutchMappingConfig mc;
  mc.device_to_robot = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  teleop::ClutchMapping mapping(mc);
  Rng rng(2);
  const auto objects = makeScene("training", rng).objectsAt(0.0);
  Pose ee{{0.25, 0.1, 0.4}, Eigen::Quaterniond(0, 1, 0, 0)};
  mapping.reset(ee);
  OperatorModel op(p, 99, 1, Pose{}, 0.02);
  double travelled = 0.0;
  Eigen::Vector3d last = ee.position;
  for (int i = 0; i < 4000; ++i) {
    const double t = i * 0.001;
    const OperatorCommand c = op.step(t, 0.001, objects, ee, mapping, Eigen::Vector3d::Zero());
    mapping.update(c.handle, c.clutch, ee);
    EXPECT_EQ(op.deviation(), Eigen::Vector3d::Zero());
    EXPECT_LT((mapping.target().position - op.plannedPose().position).norm(), 1e-12) << "t=" << t;
    travelled += (op.plannedPose().position - last).norm();
    last = op.plannedPose().position;
    ee = mapping.target();  // a perfect robot
  }
  EXPECT_GT(travelled, 0.2) << "the operator actually reached";
}

TEST(OperatorModel, HandleForceDeflectsTheHandleByFOverK) {
  OperatorProfile p = operatorProfile("expert");
  p.tremor_amplitude = 0.0;
  teleop::ClutchMapping mapping;
  Rng rng(2);
  const auto objects = makeScene("training", rng).objectsAt(0.0);
  const Pose ee{{0.25, 0.1, 0.4}, Eigen::Quaterniond(0, 1, 0, 0)};
  mapping.reset(ee);
  OperatorModel op(p, 5, 0, Pose{}, 0.02);
  const Eigen::Vector3d f(3.0, -1.5, 0.0);
  OperatorCommand c;
  for (int i = 0; i < 3000; ++i) {
    c = op.step(i * 0.001, 0.001, objects, ee, mapping, f);
    mapping.update(c.handle, c.clutch, ee);
  }
  EXPECT_TRUE(op.deviation().isApprox(f / p.arm_stiffness, 1e-3)) << op.deviation().transpose();
  EXPECT_LT((c.handle.position - (mapping.handleFor(op.plannedPose()).position + f / p.arm_stiffness)).norm(), 1e-5);
}

TEST(OperatorModel, TremorPowerPeaksBetween8And12Hz) {
  OperatorProfile p = operatorProfile("novice");
  teleop::ClutchMapping mapping;
  Rng rng(2);
  const auto objects = makeScene("training", rng).objectsAt(0.0);
  const Pose ee{{0.25, 0.1, 0.4}, Eigen::Quaterniond(0, 1, 0, 0)};
  mapping.reset(ee);
  OperatorModel op(p, 17, 0, Pose{}, 0.02);
  std::vector<double> x;
  for (int i = 0; i < 4000; ++i) {
    const OperatorCommand c = op.step(i * 0.001, 0.001, objects, ee, mapping, Eigen::Vector3d::Zero());
    mapping.update(c.handle, c.clutch, ee);
    if (i >= 1000) x.push_back(c.handle.position.x() - mapping.handleFor(op.plannedPose()).position.x());
  }
  auto power = [&](double hz) {
    std::complex<double> acc = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      acc += x[i] * std::polar(1.0, -2.0 * std::numbers::pi * hz * static_cast<double>(i) * 0.001);
    return std::norm(acc);
  };
  double in_band = 0, out_band = 0;
  for (double hz = 1; hz <= 30; hz += 0.5) (hz >= 7.5 && hz <= 12.5 ? in_band : out_band) += power(hz);
  EXPECT_GT(in_band, 5.0 * out_band);
  double rms = 0;
  for (double v : x) rms += v * v;
  rms = std::sqrt(rms / static_cast<double>(x.size()));
  EXPECT_GT(rms, 1e-4);
  EXPECT_LT(rms, 2e-3) << "physiological tremor is sub-millimetre to millimetre";
}

TEST(TrialRunner, SameSeedSameBytesDifferentSeedDifferentTrial) {
  Rng rng(1);
  const SceneSpec scene = makeScene("training", rng);
  const auto a = runTrial(scene, operatorProfile("expert"), 2, 1234);
  const auto b = runTrial(scene, operatorProfile("expert"), 2, 1234);
  const auto c = runTrial(scene, operatorProfile("expert"), 2, 1235);
  EXPECT_EQ(formatTrialCsv(a.trial), formatTrialCsv(b.trial));
  EXPECT_NE(formatTrialCsv(a.trial), formatTrialCsv(c.trial));
}

TEST(TrialRunner, TrialFileFollowsTheContractAndEndsTouchingTheGoal) {
  Rng rng(1);
  const SceneSpec scene = makeScene("training", rng);
  SimConfig cfg;
  const auto r = runTrial(scene, operatorProfile("expert"), 0, 77, cfg);
  ASSERT_EQ(r.outcome, TrialOutcome::Reached);
  const Trial back = parseTrialCsv(formatTrialCsv(r.trial), "sim.csv");
  EXPECT_EQ(back.num_objects, 4);
  EXPECT_TRUE(back.has_orientation);
  EXPECT_NEAR(back.t[1] - back.t[0], 1.0 / cfg.session.robot_rate, 1e-9);
  const std::size_t last = back.rows() - 1;
  const Object goal = scene.objectsAt(back.t[last])[static_cast<std::size_t>(back.goal[last])];
  EXPECT_LE(distanceToObject(goal, back.ee_position[last]), cfg.contact_distance + 1e-6);
  EXPECT_EQ(r.ik_failures, 0);
  EXPECT_EQ(back.meta("outcome").value_or(""), "reached");
}

TEST(TrialRunner, ExpertsAreFasterThanNovicesAndMostTrialsSucceed) {
  BatchOptions o;
  o.trials = 16;
  o.seed = 3;
  o.progress = false;
  o.operator_profile = "expert";
  const auto expert = runBatch(o);
  o.operator_profile = "novice";
  const auto novice = runBatch(o);
  auto stats = [](const std::vector<TrialSummary>& s) {
    double t = 0;
    int ok = 0;
    for (const auto& x : s) {
      t += x.duration;
      ok += x.outcome == TrialOutcome::Reached;
    }
    return std::pair{t / static_cast<double>(s.size()), ok};
  };
  const auto [te, oke] = stats(expert);
  const auto [tn, okn] = stats(novice);
  EXPECT_GE(oke, 15);
  EXPECT_GE(okn, 13);
  EXPECT_LT(te, tn);
  EXPECT_GT(te, 1.0);
  EXPECT_LT(tn, 20.0);
}

TEST(TrialRunner, GoalChangeShowsInTheGoalColumn) {
  BatchOptions o;
  o.trials = 30;
  o.seed = 11;
  o.progress = false;
  o.operator_profile = "novice";
  std::vector<TrialResult> trials;
  const auto s = runBatch(o, &trials);
  int changed = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i].goal_changes == 0) {
      EXPECT_EQ(trials[i].trial.goal.front(), trials[i].trial.goal.back());
      continue;
    }
    ++changed;
    EXPECT_EQ(trials[i].trial.goal.front(), s[i].initial_goal);
    EXPECT_EQ(trials[i].trial.goal.back(), s[i].final_goal);
    EXPECT_NE(s[i].initial_goal, s[i].final_goal);
  }
  EXPECT_GE(changed, 2) << "novices change their mind now and then";
  EXPECT_LE(changed, 15);
}
