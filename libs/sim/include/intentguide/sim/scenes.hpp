#pragma once
// Simulated tables: a table top, objects (boxes and cylinders) and, for dynamic scenes,
// scripted object paths. World frame = UR5 base_link; the table top is the plane z = table_z.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "intentguide/core/rng.hpp"
#include "intentguide/core/scene.hpp"

namespace intentguide::sim {

/// A scripted object path: centre(t) = base + amplitude ⊙ sin(2π t / period + phase) for
/// Oscillate, or a horizontal circle of radius amplitude.x() for Circle.
struct ObjectMotion {
  enum class Kind { Static, Oscillate, Circle } kind{Kind::Static};
  Eigen::Vector3d amplitude{Eigen::Vector3d::Zero()};  ///< m
  double period{8.0};                                  ///< s
  double phase{0.0};                                   ///< rad
};

struct SceneObjectSpec {
  Object object;  ///< centre at t = 0
  ObjectMotion motion{};
};

struct SceneSpec {
  std::string name;
  double table_z{0.0};                     ///< m
  Eigen::Vector2d table_min{0.05, -0.60};  ///< table extent in x, y (m)
  Eigen::Vector2d table_max{0.95, 0.60};
  std::vector<SceneObjectSpec> objects;

  /// The objects at time t (s).
  [[nodiscard]] std::vector<Object> objectsAt(double t) const;
  /// In-place variant for loops: `out` is resized once, then reused.
  void objectsAt(double t, std::vector<Object>& out) const;
  [[nodiscard]] bool isDynamic() const;
};

/// Names accepted by makeScene().
[[nodiscard]] const std::vector<std::string>& sceneNames();

/// Builds a scene: "training" (4 objects, fixed layout as in the thesis's training table),
/// "random" (`random_objects` objects placed at random without overlap, from `rng`),
/// "objects3", "objects7" (fixed layouts) and "dynamic" (4 objects, 2 moving).
/// Throws std::invalid_argument naming the valid scenes for an unknown name.
[[nodiscard]] SceneSpec makeScene(const std::string& name, Rng& rng, int random_objects = 4);

}  // namespace intentguide::sim
