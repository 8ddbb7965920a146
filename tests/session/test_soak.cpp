// The closed loop over long simulated runs with the shipped LSTM model:
//  - 10 s of steady state allocate nothing (counting allocator);
//  - a 10-minute soak of the simulated closed loop (random scenes, operators, goals) with
//    injected faults (stale EE stream, NaN poses, objects appearing and vanishing, clutch
//    toggling): the force always within the saturation and the slew limit, zero within its
//    timeout + 10 ms of every fault, every fault episode counted exactly once, and no
//    allocation outside changes of the object count.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>

#include "../support/counting_allocator.hpp"
#include "intentguide/core/rng.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/runtime/settings.hpp"
#include "intentguide/session/closed_loop.hpp"
#include "intentguide/sim/operator_model.hpp"
#include "intentguide/sim/scenes.hpp"
#include "intentguide/sim/trial_runner.hpp"

using namespace intentguide;
using namespace intentguide::runtime;

namespace {

const intent::IntentModel& model() {
  static const intent::IntentModel m = intent::loadModel(std::string(INTENTGUIDE_SOURCE_DIR) + "/models/intent_ee_axis.igm");
  return m;
}

std::vector<Eigen::Vector3d> randomScene(Rng& rng, int n) {
  std::vector<Eigen::Vector3d> o;
  o.reserve(kMaxObjects);
  for (int k = 0; k < n; ++k) o.emplace_back(rng.uniform(0.3, 0.8), rng.uniform(-0.45, 0.45), 0.05);
  return o;
}

// A smooth wandering EE above the table, its tool axis toward where it is heading.
struct Wander {
  double phase[3];
  explicit Wander(Rng& rng) {
    for (double& p : phase) p = rng.uniform(0.0, 6.28);
  }
  Pose at(double t) const {
    Pose p;
    p.position = Eigen::Vector3d(0.5 + 0.2 * std::sin(0.31 * t + phase[0]), 0.3 * std::sin(0.23 * t + phase[1]),
                                 0.25 + 0.1 * std::sin(0.17 * t + phase[2]));
    const Eigen::Vector3d v(0.062 * std::cos(0.31 * t + phase[0]), 0.069 * std::cos(0.23 * t + phase[1]),
                            0.017 * std::cos(0.17 * t + phase[2]) - 0.05);
    p.orientation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), v.normalized());
    return p;
  }
};

}  // namespace

// Every method the runtime runs (intent.method), built as the drivers build it.
class SoakMethods : public ::testing::TestWithParam<IntentMethod> {};
INSTANTIATE_TEST_SUITE_P(Soak, SoakMethods, ::testing::ValuesIn(intentMethods()),
                         [](const ::testing::TestParamInfo<IntentMethod>& p) {
                           std::string name;
                           for (const char ch : std::string(toString(p.param)))
                             if (std::isalnum(static_cast<unsigned char>(ch)) != 0) name += ch;
                           return name;
                         });

TEST_P(SoakMethods, TenSecondsOfSteadyStateAllocateNothing) {
  session::SessionConfig c;
  c.runtime.intent.method = GetParam();
  const auto m = loadIntentModel(c.runtime.intent, std::string(INTENTGUIDE_SOURCE_DIR) + "/models/intent_ee_axis.igm", "model");
  ASSERT_EQ(m != nullptr, needsModel(GetParam()));
  const auto tj = loadTrajectronModel(c.runtime.intent, "", "model");  // the shipped one
  ASSERT_EQ(tj != nullptr, needsTrajectronModel(GetParam()));
  auto predictor = makeIntentPredictor(c.runtime.intent, m.get(), kMaxObjects, tj.get());
  EXPECT_EQ(predictor->name(), toString(GetParam()));
  session::Session ses(std::move(predictor), c);
  Rng rng(5);
  const auto objects = randomScene(rng, 7);
  const Wander w(rng);
  ses.setClutch(true);
  ses.setObjects(0.0, objects);
  double t = 0;
  auto step = [&] {
    ses.setEePose(t, w.at(t));
    if (std::fmod(t, 0.1) < 5e-4) ses.setObjects(t, objects);
    const auto& out = ses.tick(t);
    t += 1e-3;
    return out.control.force.norm();
  };
  for (int i = 0; i < 1000; ++i) step();  // warm-up: the first window fills
  const long before = testing_support::allocations();
  double max_force = 0;
  for (int i = 0; i < 10000; ++i) max_force = std::max(max_force, step());
  EXPECT_EQ(testing_support::allocations() - before, 0) << "allocations in 10 s of steady state";
  EXPECT_GT(max_force, 0.01) << "the loop was guiding: " << max_force;  // N; a baseline unsure of a wandering hand pulls little
}

namespace {
enum class Kind { StaleEe, NanPose, Vanish, Clutch, Count };
Fault faultOf(Kind k) {
  return k == Kind::StaleEe   ? Fault::StaleEe
         : k == Kind::NanPose ? Fault::InvalidInput
         : k == Kind::Vanish  ? Fault::NoObjects
                              : Fault::ClutchReleased;
}
struct Episode {
  Kind kind;
  double start, length;
  bool disturbed{false};  // a change of object count near it (the prediction restarts); a vanish causes its own
  long count_before{0};
  bool seen{false};
  bool started{false};
};

// The faults sit where a real setup has them: between the arm and the session (a silent
// joint-state stream, NaN joints), in the perception (no object list), at the handle (clutch).
struct FaultyPlant final : session::Plant {
  session::KinematicUr5 real;
  const Episode* const* active;
  robot::Joints nan_q;
  FaultyPlant(const robot::Joints& q0, const Episode* const* a) : real(q0), active(a) { nan_q.setConstant(std::nan("")); }
  void apply(const session::RobotCommand& c, double dt) override { real.apply(c, dt); }
  [[nodiscard]] const robot::Joints& joints() const override {
    return *active && (*active)->kind == Kind::NanPose ? nan_q : real.joints();
  }
  [[nodiscard]] bool hasNewState() const override { return !(*active && (*active)->kind == Kind::StaleEe); }
};
struct FaultyOperator final : session::Operator {
  sim::SimulatedOperator real;
  const Episode* const* active;
  long allocations_after{0};
  FaultyOperator(sim::SimulatedOperator op, const Episode* const* a) : real(std::move(op)), active(a) {}
  session::HandleCommand step(const session::OperatorView& v) override {
    session::HandleCommand c = real.step(v);
    if (*active && (*active)->kind == Kind::Clutch) c.clutch = false;
    allocations_after = testing_support::allocations();  // what follows, up to the observer, is tick()
    return c;
  }
};
}  // namespace

// The simulated closed loop (operator model -> handle -> clutch mapping -> UR5, the handle
// force fed back through the operator's arm) over back-to-back trials of random scenes,
// operators and goals for 10 minutes of simulated time, one session throughout, with faults
// injected at the plant, the perception and the handle.
TEST(Soak, TenMinutesClosedLoopWithFaultsStaysWithinLimitsAndCountsEveryFaultOnce) {
  session::SessionConfig c = sim::simSessionConfig();
  const auto& shaping = c.runtime.control.shaping;
  session::Session ses(std::make_unique<intent::LstmPredictor>(model()), c);
  Rng rng(2024);
  std::vector<Episode> episodes;  // every 4-7 s, never overlapping
  for (double t = 3.0; t < 590.0;) {
    const Kind k = static_cast<Kind>(rng.index(static_cast<int>(Kind::Count)));
    const double len = k == Kind::StaleEe   ? rng.uniform(0.1, 0.4)
                       : k == Kind::NanPose ? rng.uniform(0.01, 0.1)
                       : k == Kind::Vanish  ? rng.uniform(1.2, 2.0)
                                            : rng.uniform(0.1, 0.6);
    episodes.push_back({k, t, len});
    t += len + rng.uniform(4.0, 7.0);
  }
  const double dt = ses.devicePeriod(), ee_timeout = c.runtime.control.ee_timeout, ramp = shaping.fault_ramp_time;
  std::size_t e = 0;
  long allocations = 0, counted_steps = 0, steps = 0;
  int last_count = -1, trials = 0, reached = 0;
  double max_force = 0, max_slew = 0, max_slew_at = 0, offset = 0;
  std::vector<double> count_changes;
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  bool failed = false;
  const Episode* active = nullptr;
  const std::vector<std::string> scenes{"training", "random", "objects3", "objects7", "dynamic"};
  robot::Ur5Kinematics kin;
  while (offset < 600.0 && !failed) {
    Rng trial_rng(splitmix64(static_cast<std::uint64_t>(trials) + 77));
    const sim::SceneSpec scene = sim::makeScene(scenes[static_cast<std::size_t>(trial_rng.index(5))], trial_rng);
    const auto profile = sim::operatorProfile(trial_rng.bernoulli(0.5) ? "expert" : "novice");
    const int goal = trial_rng.index(static_cast<int>(scene.objects.size()));
    FaultyPlant plant(sim::startJoints(sim::SimConfig{}, trial_rng), &active);
    FaultyOperator op(sim::SimulatedOperator(profile, splitmix64(static_cast<std::uint64_t>(trials)), goal, Pose{}, 0.02),
                      &active);
    const session::SceneSource camera = [&](double tt, std::vector<Object>& out) {
      scene.objectsAt(tt, out);
      return !(active && active->kind == Kind::Vanish) && steps % 67 == 0;  // a 15 Hz camera
    };
    double last_t = 0;
    bool hit = false;
    const session::LoopObserver check = [&](const session::LoopEvent& ev) {
      const long a = testing_support::allocations() - op.allocations_after;
      const double t = offset + ev.t;
      last_t = ev.t;
      ++steps;
      const session::TickOutput& out = ev.out;
      Episode* ep = e < episodes.size() && t >= episodes[e].start ? &episodes[e] : nullptr;
      if (ep && t >= ep->start + ep->length) {  // the episode just ended: counted exactly once
        if (!ep->disturbed) {
          EXPECT_TRUE(ep->seen) << "fault " << toString(faultOf(ep->kind)) << " at t = " << ep->start << " never reported";
          EXPECT_EQ(ses.faultCount(faultOf(ep->kind)) - ep->count_before, 1)
              << toString(faultOf(ep->kind)) << " at t = " << ep->start;
        }
        ep = ++e < episodes.size() && t >= episodes[e].start ? &episodes[e] : nullptr;
      }
      if (ep && !ep->started) {
        ep->started = true;
        ep->count_before = ses.faultCount(faultOf(ep->kind));
      }
      active = ep;  // the plant, camera and handle see it from the next period on
      if (out.count != last_count) {
        count_changes.push_back(t);
        for (auto& x : episodes)
          if (t > x.start - 1.0 && t < x.start + x.length + 0.1 && x.kind != Kind::Vanish) x.disturbed = true;
        last_count = out.count;
      } else {
        allocations += a;
        ++counted_steps;
      }
      const Eigen::Vector3d f = out.control.force;
      if (!f.allFinite()) {
        ADD_FAILURE() << "force not finite at t = " << t;
        failed = true;
        return false;
      }
      max_force = std::max(max_force, f.norm());
      if ((f - last).norm() / dt > max_slew) {
        max_slew = (f - last).norm() / dt;
        max_slew_at = t;
      }
      last = f;
      if (ep) {
        const double since = t - ep->start;
        const double detect = ep->kind == Kind::StaleEe   ? ee_timeout + 1.0 / c.robot_rate + 2 * dt
                              : ep->kind == Kind::Vanish  ? c.objects_timeout + 0.067 + 2 * dt
                              : ep->kind == Kind::NanPose ? 1.0 / c.robot_rate + 2 * dt
                                                          : 2 * dt;
        if (since > detect + ramp && f.norm() > 1e-9) {
          ADD_FAILURE() << "force " << f.norm() << " N during " << toString(faultOf(ep->kind)) << " at t = " << t;
          failed = true;
          return false;
        }
        if (since > detect && out.control.fault == faultOf(ep->kind)) ep->seen = true;
      }
      if (ev.out.robot_period && !(active && active->kind == Kind::NanPose) &&
          distanceToObject(ev.objects[static_cast<std::size_t>(ev.handle.goal)], kin.fk(plant.real.joints()).position) <= 0.02) {
        hit = true;
        return false;
      }
      return ev.t < 30.0;
    };
    (void)session::runClosedLoop(ses, plant, op, camera, 31.0, check, offset);
    reached += hit;
    ++trials;
    offset += last_t + dt;
  }
  ASSERT_FALSE(failed);
  EXPECT_GT(trials, 100) << "back-to-back trials over 10 minutes";
  EXPECT_GT(reached, trials * 8 / 10) << "the guided operators reach their goals";
  EXPECT_LE(max_force, shaping.max_force + 1e-9);
  EXPECT_LE(max_slew, shaping.slew_rate * (1 + 1e-9)) << "at t = " << max_slew_at;
  EXPECT_GT(max_force, 1.0) << "the loop was guiding between faults";
  EXPECT_EQ(allocations, 0) << "over " << counted_steps << " of " << steps << " steps without a change of object count";
  std::printf(
      "soak: %d trials (%d reached), %.0f s simulated, %ld steps, %zu fault episodes, max force %.2f N, max slew %.0f N/s\n",
      trials, reached, offset, steps, episodes.size(), max_force, max_slew);
  for (Fault f : {Fault::StaleEe, Fault::InvalidInput, Fault::NoObjects, Fault::ClutchReleased}) {
    long clean = 0;
    for (const auto& ep : episodes) clean += faultOf(ep.kind) == f && !ep.disturbed && ep.start + ep.length < offset;
    EXPECT_GT(clean, 5) << toString(f) << ": episodes checked exactly";
    std::printf("  %s: %ld episodes checked exactly, %ld counted in all\n", toString(f), clean, ses.faultCount(f));
  }
}
