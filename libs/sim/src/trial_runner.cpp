#include "intentguide/sim/trial_runner.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace intentguide::sim {

const char* toString(TrialOutcome o) noexcept { return o == TrialOutcome::Reached ? "reached" : "timeout"; }

session::SessionConfig simSessionConfig() {
  session::SessionConfig c;
  c.runtime.control.shaping.device_to_robot = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return c;
}

robot::Joints startJoints(const SimConfig& config, Rng& rng) {
  robot::Ur5Kinematics kin;
  // Tool pointing down above the table, found by IK from the classic home joints.
  const robot::Joints home_q =
      (robot::Joints() << 0.0, -std::numbers::pi / 2, std::numbers::pi / 2, -std::numbers::pi / 2, -std::numbers::pi / 2, 0.0)
          .finished();
  Pose start = kin.fk(home_q);
  start.position =
      config.start_position + Eigen::Vector3d(rng.normal(0.0, config.start_jitter), rng.normal(0.0, config.start_jitter),
                                              rng.normal(0.0, 0.5 * config.start_jitter));
  robot::Joints q0;
  if (kin.ik(start, home_q, q0) != robot::IkResult::Success)
    throw std::runtime_error(fmt::format("simulator: start pose ({:.3f}, {:.3f}, {:.3f}) unreachable", start.position.x(),
                                         start.position.y(), start.position.z()));
  return q0;
}

TrialResult runTrial(const SceneSpec& scene, const OperatorProfile& profile, int goal, std::uint64_t seed,
                     const SimConfig& config, std::unique_ptr<intent::Predictor> predictor,
                     const session::LoopObserver& observer) {
  session::Session ses(std::move(predictor), config.session);
  return runTrial(scene, profile, goal, seed, config, ses, observer, 0.0);
}

TrialResult runTrial(const SceneSpec& scene, const OperatorProfile& profile, int goal, std::uint64_t seed,
                     const SimConfig& config, session::Session& ses, const session::LoopObserver& observer, double t0) {
  Rng rng(seed);
  robot::Ur5Kinematics kin;
  const robot::Joints q0 = startJoints(config, rng);
  ses.restartPrediction();
  session::KinematicUr5 plant(q0, kin.params());
  const Pose handle_rest{};  // handle at the centre of the device workspace
  SimulatedOperator op(profile, splitmix64(seed ^ 0x6f70657261746f72ULL), goal, handle_rest, config.contact_distance);

  TrialResult res;
  Trial& tr = res.trial;
  tr.num_objects = static_cast<int>(scene.objects.size());
  tr.has_orientation = true;
  tr.extra_names = {"handle_x", "handle_y", "handle_z", "clutch", "force_x", "force_y", "force_z",
                    "q0",       "q1",       "q2",       "q3",     "q4",      "q5",      "manipulability"};
  // Sized for the longest trial up front: no reallocation inside the loop.
  const auto rows = static_cast<std::size_t>((config.timeout + 1.0) * ses.config().robot_rate) + 2;
  tr.t.reserve(rows);
  tr.ee_position.reserve(rows);
  tr.ee_orientation.reserve(rows);
  tr.goal.reserve(rows);
  tr.object_position.reserve(rows * scene.objects.size());
  tr.extra.reserve(rows * tr.extra_names.size());
  res.min_manipulability = kin.manipulability(q0);
  Eigen::Vector3d last_ee = kin.fk(q0).position;
  res.outcome = TrialOutcome::Timeout;
  const auto record = [&](const session::LoopEvent& e) {
    if (observer && !observer(e)) {
      res.duration = e.t;
      return false;
    }
    if (!e.out.robot_period) return true;
    const session::RobotCommand& u = e.session.command();
    if (u.status == robot::ControlStatus::IkFailed) ++res.ik_failures;
    res.min_manipulability = std::min(res.min_manipulability, u.manipulability);
    const Pose& ee = e.session.ee();
    const robot::Joints& q = plant.joints();
    const Eigen::Vector3d& f = e.applied_force;
    tr.t.push_back(e.t);
    tr.ee_position.push_back(ee.position);
    tr.ee_orientation.push_back(ee.orientation);
    tr.goal.push_back(e.handle.goal);
    for (const auto& o : e.objects) tr.object_position.push_back(o.center);
    const double extras[] = {e.handle.handle.position.x(),
                             e.handle.handle.position.y(),
                             e.handle.handle.position.z(),
                             e.handle.clutch ? 1.0 : 0.0,
                             f.x(),
                             f.y(),
                             f.z(),
                             q[0],
                             q[1],
                             q[2],
                             q[3],
                             q[4],
                             q[5],
                             u.manipulability};
    tr.extra.insert(tr.extra.end(), std::begin(extras), std::end(extras));
    res.path_length += (ee.position - last_ee).norm();
    last_ee = ee.position;
    res.duration = e.t;
    if (distanceToObject(e.objects[static_cast<std::size_t>(e.handle.goal)], ee.position) <= config.contact_distance) {
      res.outcome = TrialOutcome::Reached;
      return false;
    }
    return e.t < config.timeout;
  };
  (void)session::runClosedLoop(
      ses, plant, op,
      [&](double t, std::vector<Object>& out) {
        scene.objectsAt(t, out);
        return true;
      },
      config.timeout + 1.0, record, t0);
  const OperatorModel& opm = op.model();
  res.final_goal = opm.goal();
  res.goal_changes = opm.goalChanges();
  res.corrections = opm.corrections();

  tr.setMeta("format", "intentguide-trial 1");
  tr.setMeta("scene", scene.name);
  tr.setMeta("operator", profile.name);
  tr.setMeta("seed", fmt::format("{}", seed));
  tr.setMeta("robot", "UR5 CB3 (simulated, kinematic)");
  tr.setMeta("ee_frame", "tool0 in base_link (z = approach axis)");
  tr.setMeta("robot_rate_hz", fmt::format("{:g}", ses.config().robot_rate));
  tr.setMeta("device_rate_hz", fmt::format("{:g}", ses.config().runtime.guidance_rate));
  for (const auto& so : scene.objects)
    tr.setMeta(
        fmt::format("object{}", so.object.id),
        fmt::format("{} {} size {:.3f} {:.3f} {:.3f}{}", so.object.name, toString(so.object.shape), so.object.size.x(),
                    so.object.size.y(), so.object.size.z(), so.motion.kind == ObjectMotion::Kind::Static ? "" : " moving"));
  tr.setMeta("initial_goal", fmt::format("{}", goal));
  tr.setMeta("final_goal", fmt::format("{}", res.final_goal));
  tr.setMeta("outcome", toString(res.outcome));
  tr.setMeta("duration_s", fmt::format("{:.3f}", res.duration));
  tr.setMeta("goal_changes", fmt::format("{}", res.goal_changes));
  tr.setMeta("corrections", fmt::format("{}", res.corrections));
  return res;
}

}  // namespace intentguide::sim
