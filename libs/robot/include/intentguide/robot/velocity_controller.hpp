#pragma once
// Joint-velocity control that tracks a target EE pose: IK (seeded from the current joints)
// gives the joint target, a P law gives the velocity, which is scaled uniformly (direction
// kept) to the joint speed limits and slowed down near singularities. A target whose IK
// solution lies more than max_joint_jump away (the arm fell behind a fast handle, or a
// configuration where a short move turns a joint far) is approached through the pose 1/2, 1/4,
// … of the way to it (kTargetHalvings), so the arm keeps following instead of holding still.
#include "intentguide/robot/ur5.hpp"

namespace intentguide::robot {

struct VelocityControllerConfig {
  double gain{8.0};            ///< joint-space proportional gain (1/s)
  double max_joint_jump{0.6};  ///< rad: IK solutions farther than this from q are rejected (branch flip); see kTargetHalvings
  double singularity_slowdown{0.02};  ///< manipulability below which speed is scaled down (Yoshikawa, m³)
  double singularity_min_scale{0.2};  ///< speed scale reached at manipulability 0
};

/// Halvings of the way to a target whose IK solution is too far from the current joints.
inline constexpr int kTargetHalvings = 4;

enum class ControlStatus {
  Ok,               ///< tracking
  NearSingularity,  ///< tracking, slowed down (manipulability below the threshold)
  IkFailed,         ///< target unreachable from here, even 1/2^kTargetHalvings of the way: holding still
  VelocityLimited,  ///< tracking, scaled to the joint speed limits
  TargetFar,        ///< the whole way to the target was out of one step: tracking a pose part-way to it
};
[[nodiscard]] const char* toString(ControlStatus s) noexcept;

struct ControlOutput {
  Joints velocity{Joints::Zero()};  ///< commanded joint velocities (rad/s)
  ControlStatus status{ControlStatus::Ok};
  double manipulability{0.0};  ///< at the current joints
  double speed_scale{1.0};     ///< applied scale in (0, 1]
};

class VelocityController {
 public:
  VelocityController(const Ur5Kinematics& kinematics, const VelocityControllerConfig& config = {});
  /// Velocity that moves `q` toward `target` (base_link -> tool0) over the next period.
  [[nodiscard]] ControlOutput compute(const Pose& target, const Joints& q);
  [[nodiscard]] const VelocityControllerConfig& config() const noexcept { return config_; }

 private:
  const Ur5Kinematics& kin_;
  VelocityControllerConfig config_;
};

/// A kinematic arm: integrates commanded joint velocities, clamped to position limits.
struct KinematicArm {
  Joints q{Joints::Zero()};
  void step(const Joints& velocity, double dt, const Ur5Params& params) {
    q = (q + velocity * dt).cwiseMax(params.lower).cwiseMin(params.upper);
  }
};

}  // namespace intentguide::robot
