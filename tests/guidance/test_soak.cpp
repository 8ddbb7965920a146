// The closed loop over long simulated runs with the shipped LSTM model:
//  - 10 s of steady state allocate nothing (counting allocator);
//  - a 10-minute soak with random scenes, a moving EE and injected faults (stale EE stream,
//    NaN poses, objects appearing and vanishing, clutch toggling): the force always within
//    the saturation and the slew limit, zero within its timeout + 10 ms of every fault,
//    every fault episode counted exactly once, and no allocation outside scene changes.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/counting_allocator.hpp"
#include "intentguide/core/rng.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/runtime/teleop_bridge.hpp"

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

TEST(Soak, TenSecondsOfSteadyStateAllocateNothing) {
  BridgeConfig c;
  TeleopBridge bridge(std::make_unique<intent::LstmPredictor>(model()), c);
  Rng rng(5);
  const auto objects = randomScene(rng, 7);
  const Wander w(rng);
  bridge.setClutch(true);
  bridge.setObjects(0.0, objects);
  double t = 0;
  auto step = [&] {
    bridge.setEePose(t, w.at(t));
    if (std::fmod(t, 0.1) < 5e-4) bridge.setObjects(t, objects);
    const auto& out = bridge.step(t, 1e-3);
    t += 1e-3;
    return out.control.force.norm();
  };
  for (int i = 0; i < 1000; ++i) step();  // warm-up: the first window fills
  const long before = testing_support::allocations();
  double max_force = 0;
  for (int i = 0; i < 10000; ++i) max_force = std::max(max_force, step());
  EXPECT_EQ(testing_support::allocations() - before, 0) << "allocations in 10 s of steady state";
  EXPECT_GT(max_force, 0.1) << "the loop was guiding";
}

TEST(Soak, TenMinutesWithFaultsStayWithinLimitsAndCountEveryFaultOnce) {
  BridgeConfig c;
  const auto& shaping = c.runtime.control.shaping;
  TeleopBridge bridge(std::make_unique<intent::LstmPredictor>(model()), c);
  Rng rng(2024);
  enum class Kind { StaleEe, NanPose, Vanish, Clutch, Count };
  auto faultOf = [](Kind k) {
    return k == Kind::StaleEe   ? Fault::StaleEe
           : k == Kind::NanPose ? Fault::InvalidInput
           : k == Kind::Vanish  ? Fault::NoObjects
                                : Fault::ClutchReleased;
  };
  struct Episode {
    Kind kind;
    double start, length;
  };
  // Faults every 4-7 s, scene changes every 20-40 s, never overlapping.
  std::vector<Episode> episodes;
  std::vector<double> scene_changes;
  for (double t = 3.0, next_scene = 20.0; t < 590.0;) {
    const Kind k = static_cast<Kind>(rng.index(static_cast<int>(Kind::Count)));
    const double len = k == Kind::StaleEe   ? rng.uniform(0.1, 0.4)
                       : k == Kind::NanPose ? rng.uniform(0.01, 0.1)
                       : k == Kind::Vanish  ? rng.uniform(1.2, 2.0)
                                            : rng.uniform(0.1, 0.6);
    episodes.push_back({k, t, len});
    t += len + rng.uniform(4.0, 7.0);
    if (t > next_scene) {
      scene_changes.push_back(t - 2.0);
      next_scene += rng.uniform(20.0, 40.0);
    }
  }
  std::vector<Eigen::Vector3d> objects = randomScene(rng, 4), next_objects;
  next_objects.reserve(kMaxObjects);
  Wander w(rng);
  const double dt = 1e-3, ee_timeout = c.runtime.control.ee_timeout, ramp = shaping.fault_ramp_time;
  std::size_t e = 0, s = 0;
  long expected[6]{};
  long allocations = 0, steps_outside_scene_changes = 0;
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  double max_force = 0, max_slew = 0, max_slew_at = 0;
  bool clutch = true, seen = false;
  bridge.setClutch(true);
  Fault prev_fault = Fault::None;
  for (long i = 0; i < 600000; ++i) {
    const double t = static_cast<double>(i) * dt;
    const Episode* ep = e < episodes.size() && t >= episodes[e].start ? &episodes[e] : nullptr;
    const bool in_ep = ep && t < ep->start + ep->length;
    if (ep && !in_ep) {  // the episode is over: it was counted exactly once
      ++e;
      ep = nullptr;
    }
    bool scene_change = false;
    if (s < scene_changes.size() && t >= scene_changes[s]) {
      ++s;
      next_objects = randomScene(rng, 2 + rng.index(6));  // 2..7 objects
      std::swap(objects, next_objects);
      scene_change = true;
    }
    const long before = testing_support::allocations();
    if (!(in_ep && ep->kind == Kind::StaleEe)) {
      Pose p = w.at(t);
      if (in_ep && ep->kind == Kind::NanPose) p.position.x() = std::nan("");
      bridge.setEePose(t, p);
    }
    if (!(in_ep && ep->kind == Kind::Vanish) && i % 67 == 0) bridge.setObjects(t, objects);  // a 15 Hz camera
    const bool want_clutch = !(in_ep && ep->kind == Kind::Clutch);
    if (want_clutch != clutch) bridge.setClutch(clutch = want_clutch);
    const BridgeOutput& out = bridge.step(t, dt);
    // A scene change restarts the prediction (sized at construction; counted separately).
    const long a = testing_support::allocations() - before;
    if (!scene_change && out.count == static_cast<int>(objects.size())) {
      allocations += a;
      ++steps_outside_scene_changes;
    }
    if (out.control.fault != prev_fault) {
      if (std::getenv("SOAK_DEBUG"))
        std::printf("t=%.3f %s -> %s (ep %d in=%d)\n", t, toString(prev_fault), toString(out.control.fault),
                    ep ? static_cast<int>(ep->kind) : -1, in_ep);
      prev_fault = out.control.fault;
    }
    const Eigen::Vector3d f = out.control.force;
    ASSERT_TRUE(f.allFinite()) << "t = " << t;
    max_force = std::max(max_force, f.norm());
    if ((f - last).norm() / dt > max_slew) {
      max_slew = (f - last).norm() / dt;
      max_slew_at = t;
    }
    last = f;
    if (in_ep) {
      const double since = t - ep->start;
      const double detect = ep->kind == Kind::StaleEe  ? ee_timeout + 2 * dt
                            : ep->kind == Kind::Vanish ? c.objects_timeout + 0.067 + 2 * dt
                                                       : dt;
      if (since > detect + ramp) {
        ASSERT_LT(f.norm(), 1e-9) << "fault " << static_cast<int>(ep->kind) << " at t = " << t;
      }
      if (since > detect && out.control.fault == faultOf(ep->kind)) seen = true;
    }
    if (ep && t + dt >= ep->start + ep->length && in_ep) {  // last step of the episode
      if (seen) ++expected[static_cast<int>(faultOf(ep->kind))];
      seen = false;
    }
  }
  EXPECT_LE(max_force, shaping.max_force + 1e-9);
  EXPECT_LE(max_slew, shaping.slew_rate * (1 + 1e-9)) << "at t = " << max_slew_at;
  EXPECT_GT(max_force, 1.0) << "the loop was guiding between faults";
  EXPECT_EQ(allocations, 0) << "over " << steps_outside_scene_changes << " steps outside scene changes";
  const auto& ctl = bridge.control();
  for (Fault f : {Fault::StaleEe, Fault::InvalidInput, Fault::NoObjects, Fault::ClutchReleased}) {
    long episodes_of_kind = 0;
    for (const auto& ep : episodes) episodes_of_kind += faultOf(ep.kind) == f && ep.start + ep.length < 600.0;
    EXPECT_GT(episodes_of_kind, 5) << toString(f);
    EXPECT_EQ(ctl.faultCount(f), episodes_of_kind) << toString(f) << ": one count per episode";
    EXPECT_EQ(expected[static_cast<int>(f)], episodes_of_kind) << toString(f) << ": reported while it lasted";
  }
}
