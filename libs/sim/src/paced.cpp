#include "intentguide/sim/paced.hpp"

#include <algorithm>
#include <chrono>

#include "intentguide/core/rng.hpp"
#include "intentguide/session/closed_loop.hpp"
#include "intentguide/session/realtime.hpp"
#include "intentguide/sim/operator_model.hpp"
#include "intentguide/sim/scenes.hpp"
#include "intentguide/sim/trial_runner.hpp"

namespace intentguide::sim {

void runPacedSimulation(const PacedSimOptions& o, std::unique_ptr<intent::Predictor> predictor, SimRing& ring,
                        const std::atomic<bool>& stop, const std::function<void(const std::string&)>& log) {
  Rng rng(static_cast<std::uint64_t>(o.seed));
  const auto profile = operatorProfile(o.operator_profile);
  SimConfig sc;
  sc.session = o.session;
  session::Session session(std::move(predictor), sc.session);
  session::RealtimeConfig rt;
  if (!o.realtime) rt.fifo = rt.lock_memory = false;
  log(session::enableRealtime(rt).message);  // before the loop starts
  const auto wall0 = std::chrono::steady_clock::now();
  const auto system0 = std::chrono::system_clock::now();
  double offset = 0.0;
  long step = 0;
  auto rec = std::make_unique<SimFrame>();
  const session::LoopObserver publish = [&](const session::LoopEvent& e) {
    if (stop) return false;
    const auto since =
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(offset + e.t));
    session::waitUntil(wall0 + since, rt.spin_us);
    rec->wall_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                       (system0 + (std::chrono::steady_clock::now() - wall0)).time_since_epoch())
                       .count();
    rec->out = e.out;
    rec->command = e.session.command();
    rec->ee = e.session.ee();
    rec->handle = e.handle.handle;
    rec->count = std::min(static_cast<int>(e.objects.size()), runtime::kMaxObjects);
    for (int k = 0; k < rec->count; ++k) rec->objects[k] = e.objects[static_cast<std::size_t>(k)].center;
    rec->step = step++;
    rec->announce_goal = -1;
    rec->announce_release = false;
    (void)ring.push(*rec);
    return true;
  };
  for (int trial = 0; !stop; ++trial) {
    const SceneSpec scene = makeScene(o.scene, rng);
    const int goal = rng.index(static_cast<int>(scene.objects.size()));
    rec->announce_goal = goal;
    (void)ring.push(*rec);
    const auto res = runTrial(scene, profile, goal, static_cast<std::uint64_t>(o.seed) * 1000 + static_cast<std::uint64_t>(trial),
                              sc, session, publish, offset);
    if (stop) break;
    offset += res.duration + session.devicePeriod();
    rec->announce_goal = -1;
    rec->announce_release = true;
    rec->trial = trial;
    rec->trial_goal = goal;
    rec->reached = res.outcome == TrialOutcome::Reached;
    rec->duration = res.duration;
    (void)ring.push(*rec);
    // The hand lets go for 0.2 s between trials: clutch released, zero force, the arm still.
    const std::size_t last = res.trial.rows() - 1, stride = res.trial.extra_names.size();
    robot::Joints q;
    for (int j = 0; j < 6; ++j) q[j] = res.trial.extra[last * stride + 7 + static_cast<std::size_t>(j)];  // q0..q5
    session::KinematicUr5 arm(q);
    session::HandleAtRest hand;
    const auto still = [&](double t, std::vector<Object>& out) {
      scene.objectsAt(res.duration + t, out);
      return true;
    };
    offset += session::runClosedLoop(session, arm, hand, still, 0.2, publish, offset) + session.devicePeriod();
  }
}

}  // namespace intentguide::sim
