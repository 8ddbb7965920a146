#include "intentguide/teleop/clutch_mapping.hpp"

#include <algorithm>
#include <cmath>

namespace intentguide::teleop {

ClutchMapping::ClutchMapping(const ClutchMappingConfig& config) : config_(config) {}

void ClutchMapping::reset(const Pose& robot_target) {
  engaged_ = false;
  target_ = robot_target;
  s0_ = robot_target;
}

bool ClutchMapping::clampToWorkspace(Eigen::Vector3d& p) const noexcept {
  const WorkspaceLimits& w = config_.workspace;
  const Eigen::Vector3d before = p;
  p.z() = std::clamp(p.z(), w.table_z + w.min_height, w.table_z + w.max_height);
  Eigen::Vector3d r = p - w.shoulder;
  const double dist = r.norm();
  if (dist > w.max_reach) p = w.shoulder + r * (w.max_reach / dist);
  const double radial = std::hypot(p.x() - w.shoulder.x(), p.y() - w.shoulder.y());
  if (radial < w.min_reach) {
    Eigen::Vector2d dir(p.x() - w.shoulder.x(), p.y() - w.shoulder.y());
    dir = radial > 1e-9 ? Eigen::Vector2d(dir / radial) : Eigen::Vector2d(1.0, 0.0);
    p.x() = w.shoulder.x() + dir.x() * w.min_reach;
    p.y() = w.shoulder.y() + dir.y() * w.min_reach;
  }
  return (p - before).squaredNorm() > 1e-18;
}

MappingStatus ClutchMapping::update(const Pose& handle, bool clutch, const Pose& robot_pose) noexcept {
  if (!clutch) {
    engaged_ = false;
    return MappingStatus::Frozen;
  }
  if (!engaged_) {
    engaged_ = true;
    h0_ = handle;
    s0_ = robot_pose;
  }
  const Eigen::Matrix3d& rdr = config_.device_to_robot;
  Eigen::Vector3d p = s0_.position + config_.position_scale * (rdr * (handle.position - h0_.position));
  target_.orientation = s0_.orientation;
  if (config_.map_orientation) {
    const Eigen::Matrix3d delta = (handle.orientation * h0_.orientation.conjugate()).toRotationMatrix();
    target_.orientation = Eigen::Quaterniond(rdr * delta * rdr.transpose() * s0_.orientation.toRotationMatrix()).normalized();
  }
  const bool clamped = clampToWorkspace(p);
  target_.position = p;
  return clamped ? MappingStatus::Clamped : MappingStatus::Engaged;
}

Pose ClutchMapping::handleFor(const Pose& desired) const noexcept {
  const Eigen::Matrix3d& rdr = config_.device_to_robot;
  Pose h;
  h.position = h0_.position + rdr.transpose() * (desired.position - s0_.position) / config_.position_scale;
  h.orientation = h0_.orientation;
  if (config_.map_orientation) {
    const Eigen::Matrix3d delta = rdr.transpose() * (desired.orientation * s0_.orientation.conjugate()).toRotationMatrix() * rdr;
    h.orientation = Eigen::Quaterniond(delta * h0_.orientation.toRotationMatrix()).normalized();
  }
  return h;
}

}  // namespace intentguide::teleop
