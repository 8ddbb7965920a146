#include "intentguide/core/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace intentguide {

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) noexcept {
  const double na = a.norm();
  const double nb = b.norm();
  if (na < 1e-12 || nb < 1e-12) return 0.0;
  // atan2 of |a×b| and a·b is accurate near 0 and π, unlike acos.
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

double rotationDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) noexcept {
  const double d = std::clamp(std::abs(a.normalized().dot(b.normalized())), 0.0, 1.0);
  return 2.0 * std::acos(d);
}

Eigen::Matrix3d rotZ(double angle) { return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

Eigen::Quaterniond rotationBetween(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  return Eigen::Quaterniond::FromTwoVectors(from.normalized(), to.normalized());
}

}  // namespace intentguide
