#include "intentguide/sim/trial_runner.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace intentguide::sim {

const char* toString(TrialOutcome o) noexcept { return o == TrialOutcome::Reached ? "reached" : "timeout"; }

TrialResult runTrial(const SceneSpec& scene, const OperatorProfile& profile, int goal, std::uint64_t seed,
                     const SimConfig& config, const ForceSource& force) {
  Rng rng(seed);
  robot::Ur5Kinematics kin;
  robot::VelocityController controller(kin, config.controller);
  robot::KinematicArm arm;

  // Start pose: tool pointing down above the table, found by IK from the classic home joints.
  const robot::Joints home_q =
      (robot::Joints() << 0.0, -std::numbers::pi / 2, std::numbers::pi / 2, -std::numbers::pi / 2, -std::numbers::pi / 2, 0.0)
          .finished();
  Pose start = kin.fk(home_q);
  start.position =
      config.start_position + Eigen::Vector3d(rng.normal(0.0, config.start_jitter), rng.normal(0.0, config.start_jitter),
                                              rng.normal(0.0, 0.5 * config.start_jitter));
  if (kin.ik(start, home_q, arm.q) != robot::IkResult::Success)
    throw std::runtime_error(fmt::format("simulator: start pose ({:.3f}, {:.3f}, {:.3f}) unreachable", start.position.x(),
                                         start.position.y(), start.position.z()));

  teleop::ClutchMapping mapping(config.mapping);
  Pose ee = kin.fk(arm.q);
  mapping.reset(ee);
  const Pose handle_rest{};  // handle at the centre of the device workspace
  OperatorModel op(profile, splitmix64(seed ^ 0x6f70657261746f72ULL), goal, handle_rest, config.contact_distance);

  TrialResult res;
  Trial& tr = res.trial;
  tr.num_objects = static_cast<int>(scene.objects.size());
  tr.has_orientation = true;
  tr.extra_names = {"handle_x", "handle_y", "handle_z", "clutch", "force_x", "force_y", "force_z",
                    "q0",       "q1",       "q2",       "q3",     "q4",      "q5",      "manipulability"};
  const double dt = 1.0 / config.device_rate;
  const double robot_dt = 1.0 / config.robot_rate;
  std::vector<Object> objects;
  OperatorCommand cmd;
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  res.min_manipulability = kin.manipulability(arm.q);
  double next_robot = 0.0;
  Eigen::Vector3d last_ee = ee.position;
  for (long step = 0;; ++step) {
    const double t = static_cast<double>(step) * dt;
    scene.objectsAt(t, objects);
    if (force) {
      HandleState hs{t, cmd.handle, ee, &objects};
      f = force(hs);
    }
    cmd = op.step(t, dt, objects, ee, mapping, f);
    if (t + 1e-12 < next_robot) continue;
    next_robot += robot_dt;
    // Robot period: map the handle, control, integrate, record.
    (void)mapping.update(cmd.handle, cmd.clutch, ee);
    const robot::ControlOutput u = controller.compute(mapping.target(), arm.q);
    if (u.status == robot::ControlStatus::IkFailed) ++res.ik_failures;
    res.min_manipulability = std::min(res.min_manipulability, u.manipulability);
    tr.t.push_back(t);
    tr.ee_position.push_back(ee.position);
    tr.ee_orientation.push_back(ee.orientation);
    tr.goal.push_back(cmd.goal);
    for (const auto& o : objects) tr.object_position.push_back(o.center);
    const double extras[] = {cmd.handle.position.x(),
                             cmd.handle.position.y(),
                             cmd.handle.position.z(),
                             cmd.clutch ? 1.0 : 0.0,
                             f.x(),
                             f.y(),
                             f.z(),
                             arm.q[0],
                             arm.q[1],
                             arm.q[2],
                             arm.q[3],
                             arm.q[4],
                             arm.q[5],
                             u.manipulability};
    tr.extra.insert(tr.extra.end(), std::begin(extras), std::end(extras));
    res.path_length += (ee.position - last_ee).norm();
    last_ee = ee.position;
    if (distanceToObject(objects[static_cast<std::size_t>(cmd.goal)], ee.position) <= config.contact_distance) {
      res.outcome = TrialOutcome::Reached;
      res.duration = t;
      break;
    }
    if (t >= config.timeout) {
      res.outcome = TrialOutcome::Timeout;
      res.duration = t;
      break;
    }
    arm.step(u.velocity, robot_dt, kin.params());
    ee = kin.fk(arm.q);
  }
  res.final_goal = op.goal();
  res.goal_changes = op.goalChanges();
  res.corrections = op.corrections();

  tr.setMeta("format", "intentguide-trial 1");
  tr.setMeta("scene", scene.name);
  tr.setMeta("operator", profile.name);
  tr.setMeta("seed", fmt::format("{}", seed));
  tr.setMeta("robot", "UR5 CB3 (simulated, kinematic)");
  tr.setMeta("ee_frame", "tool0 in base_link (z = approach axis)");
  tr.setMeta("robot_rate_hz", fmt::format("{:g}", config.robot_rate));
  tr.setMeta("device_rate_hz", fmt::format("{:g}", config.device_rate));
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
