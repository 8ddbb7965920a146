#pragma once
// Geometry helpers on Eigen. World frame = robot base frame; SI units (metres, radians).
#include <limits>

#include <Eigen/Geometry>

namespace intentguide {

/// A rigid pose: position (m) and orientation of a frame expressed in a parent frame.
struct Pose {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};               ///< metres
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  ///< unit quaternion

  /// Homogeneous composition: (*this) * other.
  [[nodiscard]] Pose operator*(const Pose& other) const {
    return {position + orientation * other.position, (orientation * other.orientation).normalized()};
  }
  [[nodiscard]] Pose inverse() const {
    const Eigen::Quaterniond qi = orientation.conjugate();
    return {-(qi * position), qi};
  }
  /// The z axis of the frame (third column of R): the end-effector approach direction.
  [[nodiscard]] Eigen::Vector3d zAxis() const { return orientation * Eigen::Vector3d::UnitZ(); }
};

/// A pose from a message with fields position.{x, y, z} (m) and orientation.{x, y, z, w}: ROS 1
/// geometry_msgs/Pose and its ROS 2 (DDS) struct alike. The quaternion is normalised; an all-zero
/// one (a field left unset) becomes NaN, so the session rejects the sample as invalid input
/// instead of reading it as a rotation.
template <class Msg>
[[nodiscard]] Pose poseFromMsg(const Msg& m) {
  Pose out;
  out.position = Eigen::Vector3d(m.position.x, m.position.y, m.position.z);
  out.orientation = Eigen::Quaterniond(m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z);
  if (out.orientation.norm() < 1e-9) out.orientation.w() = std::numeric_limits<double>::quiet_NaN();
  out.orientation.normalize();
  return out;
}

/// Angle (rad, in [0, π]) between two vectors; 0 when either has (near) zero length.
/// Real-time safe: no allocation, no exceptions, no locks.
[[nodiscard]] double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) noexcept;

/// Geodesic angle (rad, in [0, π]) between two orientations.
[[nodiscard]] double rotationDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) noexcept;

/// Rotation about z by `angle` (rad).
[[nodiscard]] Eigen::Matrix3d rotZ(double angle);

/// Smallest rotation taking unit direction `from` onto unit direction `to` (handles antiparallel).
[[nodiscard]] Eigen::Quaterniond rotationBetween(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

}  // namespace intentguide
