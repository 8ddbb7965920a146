#include "intentguide/perception/config.hpp"

#include <fmt/format.h>

#include "intentguide/core/file_io.hpp"
#include "intentguide/core/yaml_reader.hpp"

namespace intentguide::perception {

PerceptionConfig parsePerceptionConfig(const std::string& yaml, const std::string& source) {
  PerceptionConfig c;
  const YamlReader r{source};
  const YAML::Node root = r.load(yaml);
  if (root.IsNull()) return c;
  auto& t = c.tabletop;
  auto& k = c.tracker;
  using N = const YAML::Node&;
  using K = const std::string&;
  r.guard([&] {
    r.section(root, "",
              {{"camera_to_world",
                [&](N n, K key) {
                  bool pose = false, matrix = false;
                  Eigen::Vector3d xyz = t.camera_to_world.translation();
                  Eigen::Quaterniond q(t.camera_to_world.linear());
                  r.section(n, key,
                            {{"xyz_m",
                              [&](N m, K q2) {
                                xyz = r.vector(m, q2, 3, -100, 100);
                                pose = true;
                              }},
                             {"quat_xyzw",
                              [&](N m, K q2) {
                                const Eigen::VectorXd v = r.vector(m, q2, 4, -1, 1);
                                if (std::abs(v.norm() - 1.0) > 1e-3) r.fail(m, q2, "is not a unit quaternion");
                                q = Eigen::Quaterniond(v[3], v[0], v[1], v[2]).normalized();
                                pose = true;
                              }},
                             {"matrix", [&](N m, K q2) {
                                const Eigen::VectorXd v = r.vector(m, q2, 16, -100, 100);
                                Eigen::Matrix4d mat;
                                for (int i = 0; i < 16; ++i) mat(i / 4, i % 4) = v[i];
                                const Eigen::Matrix3d rot = mat.topLeftCorner<3, 3>();
                                if ((rot * rot.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-4 ||
                                    rot.determinant() < 0.999 || (mat.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
                                  r.fail(m, q2, "is not a rigid transform (rotation block orthonormal, last row 0 0 0 1)");
                                t.camera_to_world.linear() = rot;
                                t.camera_to_world.translation() = mat.topRightCorner<3, 1>();
                                matrix = true;
                              }}});
                  if (pose && matrix) r.fail(n, key, "give either matrix or xyz_m + quat_xyzw, not both");
                  if (pose) {
                    t.camera_to_world.linear() = q.toRotationMatrix();
                    t.camera_to_world.translation() = xyz;
                  }
                }},
               {"pass_through",
                [&](N n, K key) {
                  r.section(n, key,
                            {{"min_depth_m", [&](N m, K q) { t.min_depth = r.number(m, q, -100, 100); }},
                             {"max_depth_m", [&](N m, K q) { t.max_depth = r.number(m, q, -100, 100); }}});
                }},
               {"crop",
                [&](N n, K key) {
                  r.section(n, key,
                            {{"enabled", [&](N m, K q) { t.crop = r.boolean(m, q); }},
                             {"min_m", [&](N m, K q) { t.crop_min = r.vector(m, q, 3, -100, 100); }},
                             {"max_m", [&](N m, K q) { t.crop_max = r.vector(m, q, 3, -100, 100); }}});
                }},
               {"voxel_leaf_m", [&](N n, K key) { t.voxel_leaf = r.number(n, key, 0.0, 0.1); }},
               {"plane",
                [&](N n, K key) {
                  r.section(n, key,
                            {{"threshold_m", [&](N m, K q) { t.plane_threshold = r.number(m, q, 1e-4, 0.5); }},
                             {"iterations", [&](N m, K q) { t.plane_iterations = r.integer(m, q, 1, 100000); }},
                             {"normals", [&](N m, K q) { t.plane_normals = r.boolean(m, q); }},
                             {"normal_neighbours", [&](N m, K q) { t.normal_neighbours = r.integer(m, q, 3, 1000); }},
                             {"normal_weight", [&](N m, K q) { t.normal_weight = r.number(m, q, 0.0, 1.0); }},
                             {"min_inliers", [&](N m, K q) { t.min_plane_inliers = r.integer(m, q, 3, 10000000); }}});
                }},
               {"objects",
                [&](N n, K key) {
                  r.section(n, key,
                            {{"min_height_m", [&](N m, K q) { t.min_height = r.number(m, q, 0.0, 2.0); }},
                             {"max_height_m", [&](N m, K q) { t.max_height = r.number(m, q, 0.0, 5.0); }},
                             {"cluster_tolerance_m", [&](N m, K q) { t.cluster_tolerance = r.number(m, q, 1e-4, 0.5); }},
                             {"min_points", [&](N m, K q) { t.min_cluster_points = r.integer(m, q, 1, 10000000); }},
                             {"max_points", [&](N m, K q) { t.max_cluster_points = r.integer(m, q, 1, 100000000); }}});
                }},
               {"self_filter",
                [&](N n, K key) {
                  r.section(n, key, {{"padding_m", [&](N m, K q) { t.self_filter_padding = r.number(m, q, 0.0, 0.5); }}});
                }},
               {"tracking", [&](N n, K key) {
                  r.section(n, key,
                            {{"gate_m", [&](N m, K q) { k.gate = r.number(m, q, 1e-4, 2.0); }},
                             {"confirm_frames", [&](N m, K q) { k.confirm_frames = r.integer(m, q, 1, 1000); }},
                             {"hold_time_s", [&](N m, K q) { k.hold_time = r.number(m, q, 0.0, 60.0); }},
                             {"smoothing", [&](N m, K q) { k.smoothing = r.number(m, q, 0.01, 1.0); }}});
                }}});
  });
  if (t.min_depth >= t.max_depth) r.fail(root, "pass_through.max_depth_m", "must exceed pass_through.min_depth_m");
  if (t.min_height >= t.max_height) r.fail(root, "objects.max_height_m", "must exceed objects.min_height_m");
  if (t.min_cluster_points > t.max_cluster_points) r.fail(root, "objects.max_points", "must not be below objects.min_points");
  if ((t.crop_min.array() >= t.crop_max.array()).any()) r.fail(root, "crop.max_m", "must exceed crop.min_m on every axis");
  return c;
}

PerceptionConfig loadPerceptionConfig(const std::string& path) {
  return parsePerceptionConfig(readWholeFile(path, kMaxConfigBytes), path);
}

std::string formatPerceptionConfig(const PerceptionConfig& c) {
  const auto& t = c.tabletop;
  const auto& k = c.tracker;
  const Eigen::Quaterniond q(t.camera_to_world.linear());
  const Eigen::Vector3d p = t.camera_to_world.translation();
  auto v3 = [](const Eigen::Vector3d& v) { return fmt::format("[{:g}, {:g}, {:g}]", v.x(), v.y(), v.z()); };
  std::string y = "# intentguide perception configuration. Units in the key names; every key optional.\n";
  y += "camera_to_world:              # sensor pose, world_p = T * camera_p (or matrix: 16 numbers, row-major)\n";
  y += fmt::format("  xyz_m: {}\n  quat_xyzw: [{:g}, {:g}, {:g}, {:g}]\n", v3(p), q.x(), q.y(), q.z(), q.w());
  y += fmt::format("pass_through:                 # on the camera's depth axis z\n  min_depth_m: {:g}\n  max_depth_m: {:g}\n",
                   t.min_depth, t.max_depth);
  y += fmt::format("crop:                         # box in the camera frame\n  enabled: {}\n  min_m: {}\n  max_m: {}\n", t.crop,
                   v3(t.crop_min), v3(t.crop_max));
  y += fmt::format("voxel_leaf_m: {:g}           # 0: keep every point\n", t.voxel_leaf);
  y += fmt::format(
      "plane:                        # RANSAC table plane\n  threshold_m: {:g}\n  iterations: {}\n  normals: {}              "
      "  # SACMODEL_NORMAL_PLANE on estimated normals (slower)\n  normal_neighbours: {}\n  normal_weight: {:g}\n  "
      "min_inliers: {}             # fewer: no table, empty scene\n",
      t.plane_threshold, t.plane_iterations, t.plane_normals, t.normal_neighbours, t.normal_weight, t.min_plane_inliers);
  y += fmt::format(
      "objects:                      # clusters above the table, inside its convex hull\n  min_height_m: {:g}\n  "
      "max_height_m: {:g}\n  cluster_tolerance_m: {:g}\n  min_points: {}\n  max_points: {}\n",
      t.min_height, t.max_height, t.cluster_tolerance, t.min_cluster_points, t.max_cluster_points);
  y += fmt::format("self_filter:                  # UR5 link capsules, given the joint state\n  padding_m: {:g}\n",
                   t.self_filter_padding);
  y += fmt::format(
      "tracking:\n  gate_m: {:g}                 # association distance\n  confirm_frames: {}            # frames before "
      "a new object is published\n  hold_time_s: {:g}           # unseen this long: dropped\n  smoothing: {:g}            "
      "  # weight of the new position\n",
      k.gate, k.confirm_frames, k.hold_time, k.smoothing);
  return y;
}

}  // namespace intentguide::perception
