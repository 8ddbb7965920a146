// The PCL part of the perception module: the only translation unit including PCL headers
// besides pcd_io.cpp.
#include "intentguide/perception/tabletop.hpp"

#include <fmt/format.h>
#include <pcl/common/centroid.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/project_inliers.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/convex_hull.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "intentguide/perception/self_filter.hpp"

namespace intentguide::perception {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_{std::chrono::steady_clock::now()};
};

double cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Andrew's monotone chain.
std::vector<Eigen::Vector2d> hull2d(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (const auto& q : p) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], q) <= 0) --k;
    h[k++] = q;
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// Box with z along the table normal and x, y the sides of the minimum-area rectangle around
// the footprint (one side lies on a hull edge); it reaches down to the table, since a camera
// sees only an object's upper and near faces.
DetectedObject boxOf(const Cloud& cloud, const pcl::PointIndices& idx, const Eigen::Vector4d& plane) {
  DetectedObject o;
  o.points = idx.indices.size();
  const Eigen::Vector3d n = plane.head<3>();
  const Eigen::Vector3d u0 = n.unitOrthogonal(), v0 = n.cross(u0);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double top = -1e300;
  std::vector<Eigen::Vector2d> footprint;
  footprint.reserve(idx.indices.size());
  for (int i : idx.indices) {
    const Eigen::Vector3d q = cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
    mean += q;
    top = std::max(top, n.dot(q) + plane[3]);
    footprint.emplace_back(q.dot(u0), q.dot(v0));
  }
  o.centroid = mean / static_cast<double>(idx.indices.size());
  const auto h = hull2d(std::move(footprint));
  double best_area = 1e300;
  Eigen::Vector2d axis(1, 0), lo(0, 0), hi(0, 0);
  for (std::size_t e = 0; e < h.size(); ++e) {
    const Eigen::Vector2d d = h[(e + 1) % h.size()] - h[e];
    if (d.norm() < 1e-12) continue;
    const Eigen::Vector2d a = d.normalized(), b(-a.y(), a.x());
    Eigen::Vector2d l(1e300, 1e300), u(-1e300, -1e300);
    for (const auto& q : h) {
      const Eigen::Vector2d r(q.dot(a), q.dot(b));
      l = l.cwiseMin(r);
      u = u.cwiseMax(r);
    }
    const double area = (u - l).prod();
    if (area < best_area) best_area = area, axis = a, lo = l, hi = u;
  }
  if (hi.x() - lo.x() < hi.y() - lo.y()) {  // x along the longer side
    axis = Eigen::Vector2d(-axis.y(), axis.x());
    const Eigen::Vector2d l(lo.y(), -hi.x()), u(hi.y(), -lo.x());
    lo = l, hi = u;
  }
  const Eigen::Vector3d ax = axis.x() * u0 + axis.y() * v0;
  o.rotation.col(0) = ax;
  o.rotation.col(2) = n;
  o.rotation.col(1) = n.cross(ax);
  o.size = Eigen::Vector3d(hi.x() - lo.x(), hi.y() - lo.y(), std::max(top, 0.0));
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  const Eigen::Vector2d bperp(-axis.y(), axis.x());
  const Eigen::Vector2d mid_uv = mid.x() * axis + mid.y() * bperp;  // footprint centre in (u0, v0)
  o.center = mid_uv.x() * u0 + mid_uv.y() * v0 + (0.5 * o.size.z() - plane[3]) * n;
  return o;
}

}  // namespace

struct TabletopPipeline::Impl {
  TabletopConfig config;
  robot::Ur5Kinematics kinematics;
};

TabletopPipeline::TabletopPipeline(const TabletopConfig& config) : impl_(std::make_unique<Impl>()) { impl_->config = config; }
TabletopPipeline::~TabletopPipeline() = default;
const TabletopConfig& TabletopPipeline::config() const noexcept { return impl_->config; }

TabletopResult TabletopPipeline::process(const PointCloud& input, const std::optional<robot::Joints>& joints) {
  const TabletopConfig& c = impl_->config;
  TabletopResult res;
  res.input_points = input.points.size();
  Stopwatch total, watch;

  Cloud::Ptr raw(new Cloud);
  raw->reserve(input.points.size());
  for (const auto& p : input.points) raw->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  raw->is_dense = false;
  Cloud::Ptr cloud(new Cloud);
  pcl::PassThrough<pcl::PointXYZ> pass;
  pass.setInputCloud(raw);
  pass.setFilterFieldName("z");
  pass.setFilterLimits(static_cast<float>(c.min_depth), static_cast<float>(c.max_depth));
  pass.filter(*cloud);
  if (c.crop) {
    Cloud::Ptr cropped(new Cloud);
    pcl::CropBox<pcl::PointXYZ> box;
    box.setMin(Eigen::Vector4f(static_cast<float>(c.crop_min.x()), static_cast<float>(c.crop_min.y()),
                               static_cast<float>(c.crop_min.z()), 1.0f));
    box.setMax(Eigen::Vector4f(static_cast<float>(c.crop_max.x()), static_cast<float>(c.crop_max.y()),
                               static_cast<float>(c.crop_max.z()), 1.0f));
    box.setInputCloud(cloud);
    box.filter(*cropped);
    cloud = cropped;
  }
  res.times.pass_through = watch.lap();

  if (c.voxel_leaf > 0.0 && !cloud->empty()) {
    Cloud::Ptr down(new Cloud);
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    const auto leaf = static_cast<float>(c.voxel_leaf);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setInputCloud(cloud);
    grid.filter(*down);
    cloud = down;
  }
  res.times.voxel = watch.lap();

  if (joints) {
    const SelfFilter filter(impl_->kinematics, *joints, c.self_filter_padding, c.camera_to_world.inverse());
    Cloud::Ptr kept(new Cloud);
    kept->reserve(cloud->size());
    for (const auto& p : *cloud)
      if (!filter.contains(p.getVector3fMap())) kept->push_back(p);
    res.self_filtered = cloud->size() - kept->size();
    cloud = kept;
  }
  res.times.self_filter = watch.lap();
  res.filtered_points = cloud->size();

  auto finish = [&](const std::string& warning) {
    if (!warning.empty()) res.warnings.push_back(warning);
    res.times.total = total.lap();
    return res;
  };
  if (cloud->size() < static_cast<std::size_t>(std::max(3, c.min_plane_inliers)))
    return finish(input.points.empty()
                      ? "the cloud is empty"
                      : fmt::format("{} usable points after filtering (NaN, depth {}..{} m): too few for a table", cloud->size(),
                                    c.min_depth, c.max_depth));

  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
  pcl::ModelCoefficients::Ptr coeff(new pcl::ModelCoefficients);
  if (c.plane_normals) {
    pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setSearchMethod(tree);
    ne.setInputCloud(cloud);
    ne.setKSearch(c.normal_neighbours);
    ne.compute(*normals);
    res.times.normals = watch.lap();
    pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> seg;
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_NORMAL_PLANE);
    seg.setNormalDistanceWeight(c.normal_weight);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setMaxIterations(c.plane_iterations);
    seg.setDistanceThreshold(c.plane_threshold);
    seg.setInputCloud(cloud);
    seg.setInputNormals(normals);
    seg.segment(*inliers, *coeff);
  } else {
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setMaxIterations(c.plane_iterations);
    seg.setDistanceThreshold(c.plane_threshold);
    seg.setInputCloud(cloud);
    seg.segment(*inliers, *coeff);
  }
  res.times.plane = watch.lap();
  if (coeff->values.size() != 4 || inliers->indices.size() < static_cast<std::size_t>(c.min_plane_inliers))
    return finish(fmt::format("no table plane: {} inliers at {} m (need {})", inliers->indices.size(), c.plane_threshold,
                              c.min_plane_inliers));
  Eigen::Vector4d plane(coeff->values[0], coeff->values[1], coeff->values[2], coeff->values[3]);
  plane /= plane.head<3>().norm();
  if (plane[3] < 0) plane = -plane;  // normal toward the sensor (at the camera-frame origin)
  res.plane_found = true;
  res.plane_inliers = inliers->indices.size();

  Cloud::Ptr projected(new Cloud), hull(new Cloud);
  pcl::ProjectInliers<pcl::PointXYZ> proj;
  proj.setModelType(pcl::SACMODEL_PLANE);
  proj.setInputCloud(cloud);
  proj.setIndices(inliers);
  proj.setModelCoefficients(coeff);
  proj.filter(*projected);
  pcl::ConvexHull<pcl::PointXYZ> chull;
  chull.setDimension(2);
  chull.setInputCloud(projected);
  chull.reconstruct(*hull);
  pcl::PointIndices::Ptr above(new pcl::PointIndices);
  if (hull->size() >= 3) {
    pcl::ExtractPolygonalPrismData<pcl::PointXYZ> prism;
    prism.setInputCloud(cloud);
    prism.setInputPlanarHull(hull);
    prism.setHeightLimits(c.min_height, c.max_height);
    prism.segment(*above);
  }
  res.times.prism = watch.lap();
  if (hull->size() < 3) return finish("the table's convex hull is degenerate");

  std::vector<pcl::PointIndices> clusters;
  if (!above->indices.empty()) {
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(c.cluster_tolerance);
    ec.setMinClusterSize(c.min_cluster_points);
    ec.setMaxClusterSize(c.max_cluster_points);
    ec.setSearchMethod(tree);
    ec.setInputCloud(cloud);
    ec.setIndices(above);
    ec.extract(clusters);
  }
  res.times.clusters = watch.lap();

  const Eigen::Isometry3d& w = c.camera_to_world;
  const Eigen::Vector3d n_w = w.linear() * plane.head<3>();
  const Eigen::Vector4d plane_w(n_w.x(), n_w.y(), n_w.z(), plane[3] - n_w.dot(w.translation()));
  res.plane = plane_w;
  for (const auto& idx : clusters) {
    DetectedObject o = boxOf(*cloud, idx, plane);
    o.center = w * o.center;
    o.centroid = w * o.centroid;
    o.rotation = w.linear() * o.rotation;
    res.objects.push_back(o);
  }
  std::sort(res.objects.begin(), res.objects.end(), [](const auto& a, const auto& b) { return a.points > b.points; });
  res.times.boxes = watch.lap();
  return finish(res.objects.empty() ? "a table but no object on it" : "");
}

}  // namespace intentguide::perception
