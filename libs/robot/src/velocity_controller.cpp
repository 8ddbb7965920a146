#include "intentguide/robot/velocity_controller.hpp"

#include <algorithm>

namespace intentguide::robot {

const char* toString(ControlStatus s) noexcept {
  switch (s) {
    case ControlStatus::Ok: return "ok";
    case ControlStatus::NearSingularity: return "near singularity";
    case ControlStatus::IkFailed: return "ik failed";
    case ControlStatus::VelocityLimited: return "velocity limited";
    case ControlStatus::TargetFar: return "target far: stepping toward it";
  }
  return "unknown";
}

VelocityController::VelocityController(const Ur5Kinematics& kinematics, const VelocityControllerConfig& config)
    : kin_(kinematics), config_(config) {}

ControlOutput VelocityController::compute(const Pose& target, const Joints& q) {
  ControlOutput out;
  out.manipulability = kin_.manipulability(q);
  Joints goal;
  const auto solves = [&](const Pose& aim) {
    return kin_.ik(aim, q, goal, 0) == IkResult::Success && (goal - q).cwiseAbs().maxCoeff() <= config_.max_joint_jump;
  };
  bool stepped = false;
  if (!solves(target)) {
    const Pose now = kin_.fk(q);
    double f = 1.0;
    for (int h = 0; h < kTargetHalvings && !stepped; ++h) {
      f *= 0.5;
      stepped = solves({now.position + f * (target.position - now.position), now.orientation.slerp(f, target.orientation)});
    }
    if (!stepped) {
      out.status = ControlStatus::IkFailed;
      return out;
    }
  }
  Joints v = config_.gain * (goal - q);
  const Joints& vmax = kin_.params().max_velocity;
  double scale = 1.0;
  for (int i = 0; i < kJoints; ++i)
    if (std::abs(v[i]) > vmax[i]) scale = std::min(scale, vmax[i] / std::abs(v[i]));
  if (scale < 1.0) out.status = ControlStatus::VelocityLimited;
  if (out.manipulability < config_.singularity_slowdown) {
    const double s =
        config_.singularity_min_scale + (1.0 - config_.singularity_min_scale) * out.manipulability / config_.singularity_slowdown;
    scale *= s;
    out.status = ControlStatus::NearSingularity;
  }
  if (stepped && out.status != ControlStatus::NearSingularity) out.status = ControlStatus::TargetFar;
  out.speed_scale = scale;
  out.velocity = scale * v;
  return out;
}

}  // namespace intentguide::robot
