#pragma once
// Clutch teleoperation mapping (thesis §3): on clutch press record the handle pose h(t0) and
// the robot target s(t0); while pressed
//   p_target = s_p(t0) + scale · R_dr · (h_p(t1) − h_p(t0))
//   R_target = (R_dr · ΔR · R_drᵀ) · s_R(t0),   ΔR = h_R(t1) · h_R(t0)⁻¹
// with R_dr the fixed device → robot rotation. Release freezes the target. The result is
// clamped to the workspace (above the table, within reach of the shoulder).
#include <Eigen/Geometry>

#include "intentguide/core/geometry.hpp"

namespace intentguide::teleop {

struct WorkspaceLimits {
  double table_z{0.0};                           ///< table top height in the world frame (m)
  double min_height{0.02};                       ///< lowest allowed target above the table (m)
  double max_height{0.9};                        ///< highest allowed target above the table (m)
  Eigen::Vector3d shoulder{0.0, 0.0, 0.089159};  ///< reach is measured from here (m); UR5 d1
  double max_reach{0.80};                        ///< farthest target from the shoulder (m); UR5 reach 0.85
  double min_reach{0.15};                        ///< nearest target to the shoulder axis (m), keeps off the base singularity
};

struct ClutchMappingConfig {
  Eigen::Matrix3d device_to_robot{Eigen::Matrix3d::Identity()};  ///< R_dr, rotation only
  double position_scale{5.0};                                    ///< robot metres per handle metre
  bool map_orientation{true};                                    ///< false: orientation stays at s_R(t0)
  WorkspaceLimits workspace{};
};

enum class MappingStatus {
  Engaged,  ///< clutch pressed: target follows the handle
  Frozen,   ///< clutch released: target held
  Clamped,  ///< engaged, target clamped by the workspace limits
};

class ClutchMapping {
 public:
  explicit ClutchMapping(const ClutchMappingConfig& config = {});

  /// Sets the held target (e.g. the robot's pose at start-up) and releases the clutch.
  void reset(const Pose& robot_target);

  /// One update from the handle pose (device frame) and clutch state. `robot_pose` is the
  /// robot's current EE pose, used as s(t0) on a clutch press. Returns the status; the
  /// target is target(). Real-time safe: no allocation, no exceptions, no locks.
  MappingStatus update(const Pose& handle, bool clutch, const Pose& robot_pose) noexcept;

  [[nodiscard]] const Pose& target() const noexcept { return target_; }
  [[nodiscard]] bool engaged() const noexcept { return engaged_; }
  [[nodiscard]] const ClutchMappingConfig& config() const noexcept { return config_; }

  /// Handle pose that maps to robot pose `desired` for the current clutch anchor: the inverse
  /// of the mapping (used by simulated operators, who plan in the robot frame).
  [[nodiscard]] Pose handleFor(const Pose& desired) const noexcept;

  /// Clamps a position into the workspace; returns true when it changed.
  [[nodiscard]] bool clampToWorkspace(Eigen::Vector3d& p) const noexcept;

 private:
  ClutchMappingConfig config_;
  bool engaged_{false};
  Pose h0_;
  Pose s0_;
  Pose target_;
};

}  // namespace intentguide::teleop
