#pragma once
// Everything the ROS node does that is not message conversion, free of ROS: the latest
// inputs with their stamps, the shared-control step (prediction + guidance force), and the
// robot command (clutch mapping -> velocity controller -> joint velocities, or a Cartesian
// twist for MoveIt Servo). The node converts messages and calls these; tests call them directly.
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "intentguide/robot/velocity_controller.hpp"
#include "intentguide/runtime/threaded_runtime.hpp"
#include "intentguide/teleop/clutch_mapping.hpp"

namespace intentguide::runtime {

struct BridgeConfig {
  RuntimeConfig runtime{};                       ///< prediction, guidance and safety (config/intentguide.yaml)
  double objects_timeout{1.0};                   ///< s without a new object list: no objects, force ramps to zero
  double joints_timeout{0.1};                    ///< s without a joint state: the robot command is zero
  double twist_gain{4.0};                        ///< 1/s: twist = gain * (target - EE) for MoveIt Servo
  double max_twist_speed{0.25};                  ///< m/s cap on the linear twist
  teleop::ClutchMappingConfig mapping{};         ///< handle -> robot target
  robot::VelocityControllerConfig controller{};  ///< target -> joint velocities
};

/// What one guidance step produced.
struct BridgeOutput {
  ControlOutput control{};              ///< force (N, device frame), goal, confidence, fault
  int count{0};                         ///< objects in the scene
  double probabilities[kMaxObjects]{};  ///< per object, sums to 1 once predicted
};

/// What one robot period produced.
struct RobotCommand {
  bool valid{false};                                    ///< false: send zero (no joints, clutch released)
  robot::Joints joint_velocity{robot::Joints::Zero()};  ///< rad/s for joint_group_vel_controller
  Eigen::Vector3d linear{Eigen::Vector3d::Zero()};      ///< m/s, world frame (MoveIt Servo twist)
  Eigen::Vector3d angular{Eigen::Vector3d::Zero()};     ///< rad/s, world frame
  Pose target{};                                        ///< the clutch mapping's target (world)
};

class TeleopBridge {
 public:
  TeleopBridge(std::unique_ptr<intent::Predictor> predictor, const BridgeConfig& config);

  void setHandle(const Pose& handle) noexcept;  ///< device frame
  void setClutch(bool pressed) noexcept;
  void setEePose(double stamp, const Pose& ee) noexcept;  ///< world frame, s
  /// Joint state; with `ee_from_joints` the EE pose is its forward kinematics.
  void setJoints(double stamp, const robot::Joints& q, bool ee_from_joints);
  /// Object centres (world); a change in their number restarts the prediction and, with
  /// Field::Harmonic, solves the fields of the new scene here (objects as default-size boxes).
  void setObjects(double stamp, const std::vector<Eigen::Vector3d>& centres);

  /// One guidance period at time t (s).
  const BridgeOutput& step(double t, double dt) noexcept;
  /// One robot period at time t (s).
  const RobotCommand& command(double t);

  [[nodiscard]] const SharedControl& control() const noexcept { return control_; }
  [[nodiscard]] const BridgeConfig& config() const noexcept { return config_; }
  [[nodiscard]] bool hasEe() const noexcept { return ee_stamp_ > -1e8; }
  [[nodiscard]] const Pose& ee() const noexcept { return ee_; }

 private:
  BridgeConfig config_;
  SharedControl control_;
  robot::Ur5Kinematics kinematics_;
  robot::VelocityController controller_;
  teleop::ClutchMapping mapping_;
  Pose handle_{}, ee_{};
  bool clutch_{false}, mapping_ready_{false};
  double ee_stamp_{-1e9}, joints_stamp_{-1e9}, objects_stamp_{-1e9};
  robot::Joints q_{robot::Joints::Zero()};
  std::vector<Eigen::Vector3d> objects_;
  int active_count_{-1};
  BridgeOutput out_;
  RobotCommand cmd_;
};

}  // namespace intentguide::runtime
