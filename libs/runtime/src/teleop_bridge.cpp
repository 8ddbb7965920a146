#include "intentguide/runtime/teleop_bridge.hpp"

#include <algorithm>

namespace intentguide::runtime {

TeleopBridge::TeleopBridge(std::unique_ptr<intent::Predictor> predictor, const BridgeConfig& config)
    : config_(config),
      control_(std::move(predictor), config.runtime.control, kMaxObjects),
      controller_(kinematics_, config.controller),
      mapping_(config.mapping) {
  objects_.reserve(kMaxObjects);
}

void TeleopBridge::setHandle(const Pose& handle) noexcept { handle_ = handle; }
void TeleopBridge::setClutch(bool pressed) noexcept { clutch_ = pressed; }

void TeleopBridge::setEePose(double stamp, const Pose& ee) noexcept {
  ee_ = ee;
  ee_stamp_ = stamp;
  control_.setEePose(stamp, ee.position, ee.orientation);
  if (!mapping_ready_) {
    mapping_.reset(ee);
    mapping_ready_ = true;
  }
}

void TeleopBridge::setJoints(double stamp, const robot::Joints& q, bool ee_from_joints) {
  q_ = q;
  joints_stamp_ = stamp;
  if (ee_from_joints) setEePose(stamp, kinematics_.fk(q));
}

void TeleopBridge::setObjects(double stamp, const std::vector<Eigen::Vector3d>& centres) {
  const auto n = static_cast<std::ptrdiff_t>(std::min(centres.size(), static_cast<std::size_t>(kMaxObjects)));
  const bool new_scene = static_cast<std::size_t>(n) != objects_.size();
  objects_.assign(centres.begin(), centres.begin() + n);
  objects_stamp_ = stamp;
  if (new_scene && config_.runtime.control.field == Field::Harmonic) {  // solved here, off the guidance step
    std::vector<Object> scene(objects_.size());
    for (std::size_t k = 0; k < scene.size(); ++k) scene[k].center = objects_[k];
    control_.setScene(scene);
  }
}

const BridgeOutput& TeleopBridge::step(double t, double dt) noexcept {
  const bool fresh = t - objects_stamp_ <= config_.objects_timeout;
  const int count = fresh ? static_cast<int>(objects_.size()) : 0;
  if (count != active_count_ && count > 0) control_.restartPrediction(count);  // a new scene: the force ramps, never jumps
  active_count_ = count;
  out_.control = control_.step(t, dt, objects_.data(), count, clutch_);
  out_.count = count;
  const auto& p = control_.prediction();
  for (int i = 0; i < kMaxObjects; ++i) out_.probabilities[i] = i < p.count && i < count ? p.probabilities[i] : 0.0;
  return out_;
}

const RobotCommand& TeleopBridge::command(double t) {
  cmd_ = RobotCommand{};
  if (!mapping_ready_) return cmd_;
  mapping_.update(handle_, clutch_, ee_);
  cmd_.target = mapping_.target();
  if (!clutch_) return cmd_;
  const Eigen::Vector3d dp = cmd_.target.position - ee_.position;
  cmd_.linear = config_.twist_gain * dp;
  if (cmd_.linear.norm() > config_.max_twist_speed) cmd_.linear *= config_.max_twist_speed / cmd_.linear.norm();
  const Eigen::AngleAxisd dr(cmd_.target.orientation * ee_.orientation.conjugate());
  cmd_.angular = config_.twist_gain * dr.angle() * dr.axis();
  if (t - joints_stamp_ <= config_.joints_timeout) cmd_.joint_velocity = controller_.compute(cmd_.target, q_).velocity;
  cmd_.valid = true;
  return cmd_;
}

}  // namespace intentguide::runtime
