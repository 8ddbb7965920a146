#include "intentguide/core/scene.hpp"

#include <algorithm>
#include <cmath>

namespace intentguide {

double distanceToObject(const Object& object, const Eigen::Vector3d& p) noexcept {
  const Eigen::Vector3d d = p - object.center;
  const Eigen::Vector3d half = 0.5 * object.size;
  const double dz = std::max(std::abs(d.z()) - half.z(), 0.0);
  if (object.shape == Shape::Cylinder) {
    const double radial = std::max(std::hypot(d.x(), d.y()) - half.x(), 0.0);
    return std::hypot(radial, dz);
  }
  const double dx = std::max(std::abs(d.x()) - half.x(), 0.0);
  const double dy = std::max(std::abs(d.y()) - half.y(), 0.0);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

const char* toString(Shape shape) noexcept { return shape == Shape::Cylinder ? "cylinder" : "box"; }

}  // namespace intentguide
