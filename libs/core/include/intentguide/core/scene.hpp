#pragma once
// What the system knows about the table: objects with an id, a shape and a centre.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace intentguide {

enum class Shape { Box, Cylinder };

/// One object on the table, in the world (robot base) frame.
struct Object {
  int id{0};                                        ///< stable id (index in trial files)
  std::string name;                                 ///< human-readable label
  Shape shape{Shape::Box};                          ///< box: axis-aligned; cylinder: vertical axis
  Eigen::Vector3d size{0.05, 0.05, 0.10};           ///< full extents x, y, z (m); cylinder: diameter, diameter, height
  Eigen::Vector3d center{Eigen::Vector3d::Zero()};  ///< geometric centre (m)
};

/// Distance (m) from point `p` to the surface of `object` (0 inside it).
/// Real-time safe: no allocation, no exceptions, no locks.
[[nodiscard]] double distanceToObject(const Object& object, const Eigen::Vector3d& p) noexcept;

/// A snapshot of the objects at one instant.
struct Scene {
  double stamp{0.0};            ///< seconds, same clock as the EE pose
  std::vector<Object> objects;  ///< ids are unique within a scene
};

[[nodiscard]] const char* toString(Shape shape) noexcept;

}  // namespace intentguide
