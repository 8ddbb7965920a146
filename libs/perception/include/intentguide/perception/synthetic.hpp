#pragma once
// Synthetic tabletop clouds for tests and benchmarks: a table top, boxes and cylinders
// standing on it, optionally the UR5's links at a joint state, Gaussian noise; sampled on
// the surfaces a sensor above the table would see (no occlusion), expressed in the sensor
// frame. Deterministic for a seed. PCL-free.
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "intentguide/core/scene.hpp"
#include "intentguide/perception/cloud.hpp"
#include "intentguide/robot/ur5.hpp"

namespace intentguide::perception {

struct SyntheticTable {
  Eigen::Vector2d min{-0.4, -0.8};  ///< table top extent in world x, y (m)
  Eigen::Vector2d max{1.0, 0.8};
  double height{0.0};  ///< world z of the table top (m)
};

struct SyntheticScene {
  SyntheticTable table{};
  std::vector<Object> objects;       ///< world frame; they stand on the table (box or vertical cylinder)
  std::optional<robot::Joints> arm;  ///< the UR5 at these joints (base at the world origin)
  double spacing{0.005};             ///< m between samples on every surface
  double noise{0.002};               ///< m, standard deviation per coordinate
  int clutter_points{0};             ///< uniform random points in the volume above the table
  Eigen::Isometry3d camera_to_world{Eigen::Isometry3d::Identity()};  ///< sensor pose
  std::uint64_t seed{1};
};

/// A sensor looking down at the table from `eye` toward `target` (world frame), its z axis the
/// viewing direction and y pointing down in the image, as a depth camera's optical frame.
[[nodiscard]] Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

/// Samples the scene; points in the sensor frame.
[[nodiscard]] PointCloud makeSyntheticCloud(const SyntheticScene& scene);

}  // namespace intentguide::perception
