#include "intentguide/guidance/force_shaper.hpp"

#include <algorithm>
#include <cmath>

namespace intentguide::guidance {

double confidenceScale(double p, int n) noexcept {
  if (n <= 1) return 1.0;
  if (!std::isfinite(p)) return 0.0;
  const double chance = 1.0 / n;
  return std::clamp((p - chance) / (1.0 - chance), 0.0, 1.0);
}

ForceShaper::ForceShaper(const ShapingConfig& c) : config_(c) { setGain(c.gain); }

void ForceShaper::setGain(double g) noexcept { config_.gain = std::isfinite(g) ? std::clamp(g, 0.0, config_.max_gain) : 0.0; }

ShapeStatus ForceShaper::step(const Eigen::Vector3d& world_force, const Eigen::Quaterniond& ee_rotation, double top_probability,
                              int num_objects, bool healthy, double dt) noexcept {
  if (!(dt > 0.0) || !std::isfinite(dt)) dt = 1e-3;
  healthy = healthy && world_force.allFinite() && ee_rotation.coeffs().allFinite() && ee_rotation.norm() > 1e-9;
  if (!healthy) {
    // Linear ramp from the force at the fault to zero over fault_ramp_time.
    if (!faulted_) {
      faulted_ = true;
      ramp_from_ = command_;
    }
    const double step = ramp_from_.norm() * dt / config_.fault_ramp_time;
    const double n = command_.norm();
    command_ = n <= step * (1.0 + 1e-9) ? Eigen::Vector3d::Zero() : Eigen::Vector3d(command_ * ((n - step) / n));
    return command_.isZero(0.0) ? ShapeStatus::Off : ShapeStatus::Ramping;
  }
  faulted_ = false;
  Eigen::Vector3d f = world_force * config_.gain;
  if (config_.confidence_scaling) f *= confidenceScale(top_probability, num_objects);
  if (config_.frame == ForceFrame::Mapping)
    f = config_.device_to_robot.transpose() * f;
  else
    f = config_.ee_to_device * (ee_rotation.normalized().conjugate() * f);
  ShapeStatus status = ShapeStatus::Ok;
  const double n = f.norm();
  if (n > config_.max_force) {
    f *= config_.max_force / n;
    status = ShapeStatus::Saturated;
  }
  const Eigen::Vector3d delta = f - command_;
  const double max_step = config_.slew_rate * dt;
  if (delta.norm() > max_step) {
    command_ += delta * (max_step / delta.norm());
    return ShapeStatus::SlewLimited;
  }
  command_ = f;
  return status;
}

}  // namespace intentguide::guidance
