#include "intentguide/session/closed_loop.hpp"

namespace intentguide::session {

double runClosedLoop(Session& session, Plant& plant, Operator& op, const SceneSource& scene, double max_duration,
                     const LoopObserver& observer, double t0) {
  const double dt = session.devicePeriod();
  std::vector<Object> objects;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  if (plant.hasNewState()) session.setJoints(t0, plant.joints(), true);
  double t = 0.0;
  for (long step = 0;; ++step) {
    t = static_cast<double>(step) * dt;
    if (scene(t, objects)) session.setObjects(t0 + t, objects);
    const HandleCommand hc = op.step(OperatorView{t, dt, objects, session.ee(), session.mapping(), force});
    session.setHandle(hc.handle);
    session.setClutch(hc.clutch);
    const TickOutput& out = session.tick(t0 + t);
    if (observer && !observer(LoopEvent{t, out, hc, force, objects, session})) break;
    if (t >= max_duration) break;
    if (out.robot_period) {
      plant.apply(session.command(), session.robotPeriod());
      if (plant.hasNewState()) session.setJoints(t0 + t, plant.joints(), true);
    }
    force = out.control.force;
  }
  return t;
}

}  // namespace intentguide::session
