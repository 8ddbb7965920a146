#pragma once
// The tabletop pipeline (thesis §5.2, plus a robot self-filter): point cloud -> table plane
// -> clusters above the table -> one oriented box per object.
//
//   pass-through (camera z) -> [crop box] -> [voxel grid] -> [self-filter: UR5 link capsules
//   at the joint state] -> RANSAC plane (optionally on normals) -> convex hull of the
//   inliers -> polygonal prism above it -> Euclidean clusters -> boxes
//
// Every stage runs in the camera frame; results are expressed in the world frame through
// `camera_to_world` (identity: results stay in the camera frame). PCL lives only in the .cpp.
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "intentguide/perception/cloud.hpp"
#include "intentguide/robot/ur5.hpp"

namespace intentguide::perception {

struct TabletopConfig {
  // Pass-through on the camera's z (depth) and an optional crop box, camera frame.
  double min_depth{0.0};                                      ///< m
  double max_depth{1.5};                                      ///< m
  bool crop{false};                                           ///< apply the crop box below
  Eigen::Vector3d crop_min{Eigen::Vector3d::Constant(-1.0)};  ///< m, camera frame
  Eigen::Vector3d crop_max{Eigen::Vector3d::Constant(1.0)};   ///< m, camera frame
  double voxel_leaf{0.005};                                   ///< m; 0 keeps every point (the published tests use 0)
  // Table plane.
  double plane_threshold{0.01};  ///< RANSAC inlier distance (m)
  int plane_iterations{200};     ///< RANSAC iterations
  bool plane_normals{false};     ///< SACMODEL_NORMAL_PLANE on estimated normals (slower)
  int normal_neighbours{50};     ///< K for the normal estimation
  double normal_weight{0.1};     ///< angular weight of SACMODEL_NORMAL_PLANE
  int min_plane_inliers{500};    ///< fewer: "no table found", empty scene
  // Objects: points between these heights above the table, inside its convex hull.
  double min_height{0.01};         ///< m above the plane
  double max_height{0.5};          ///< m above the plane
  double cluster_tolerance{0.02};  ///< m, Euclidean clustering
  int min_cluster_points{50};      ///< smaller clusters are noise
  int max_cluster_points{250000};  ///< larger clusters are not objects
  // Robot self-filter.
  double self_filter_padding{0.03};  ///< m added to every link capsule radius
  /// Sensor pose in the world (robot base) frame: world_p = camera_to_world * camera_p.
  Eigen::Isometry3d camera_to_world{Eigen::Isometry3d::Identity()};
};

/// One object above the table, world frame.
struct DetectedObject {
  Eigen::Vector3d center{Eigen::Vector3d::Zero()};        ///< box centre (m)
  Eigen::Matrix3d rotation{Eigen::Matrix3d::Identity()};  ///< box axes (columns); z = table normal
  Eigen::Vector3d size{Eigen::Vector3d::Zero()};          ///< box extents along its axes (m); z from the table up
  Eigen::Vector3d centroid{Eigen::Vector3d::Zero()};      ///< mean of the cluster's points (m)
  std::size_t points{0};                                  ///< points in the cluster
};

/// Wall time of each stage, milliseconds.
struct StageTimes {
  double pass_through{0}, self_filter{0}, voxel{0}, normals{0}, plane{0}, prism{0}, clusters{0}, boxes{0}, total{0};
};

struct TabletopResult {
  bool plane_found{false};
  Eigen::Vector4d plane{Eigen::Vector4d::Zero()};  ///< a x + b y + c z + d = 0, unit normal toward the sensor, world frame
  std::size_t plane_inliers{0};
  std::size_t input_points{0};          ///< points in the cloud (NaN included)
  std::size_t filtered_points{0};       ///< after pass-through, crop, self-filter and voxel grid
  std::size_t self_filtered{0};         ///< points removed as the robot's own links
  std::vector<DetectedObject> objects;  ///< largest first
  std::vector<std::string> warnings;    ///< why the scene is empty, if it is
  StageTimes times;
};

/// Not thread-safe (PCL search structures are reused): one instance per thread.
class TabletopPipeline {
 public:
  explicit TabletopPipeline(const TabletopConfig& config = {});
  ~TabletopPipeline();
  TabletopPipeline(const TabletopPipeline&) = delete;
  TabletopPipeline& operator=(const TabletopPipeline&) = delete;

  /// Runs the pipeline. With `joints`, points inside the UR5's padded link capsules are
  /// dropped first. An empty or all-NaN cloud, or one without a plane, gives an empty
  /// result with a warning, never an exception.
  [[nodiscard]] TabletopResult process(const PointCloud& cloud, const std::optional<robot::Joints>& joints = {});

  [[nodiscard]] const TabletopConfig& config() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace intentguide::perception
