// Perception benchmarks: one real 640x480 frame (PCL's table_scene_mug_stereo_textured.pcd)
// to objects with the default pipeline (5 mm voxels), against the tutorial settings on every
// point as the reference in the same run; and a synthetic table with four objects and the
// arm (self-filter on). Counters: the median time of each stage (ms).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "intentguide/perception/synthetic.hpp"
#include "intentguide/perception/tabletop.hpp"

using namespace intentguide;
using namespace intentguide::perception;

namespace {

const PointCloud& mug() {
  static const PointCloud c = loadPcd(std::string(INTENTGUIDE_SHARED_DATA) + "/pcd/table_scene_mug_stereo_textured.pcd");
  return c;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

void run(benchmark::State& state, TabletopPipeline& pipe, const PointCloud& cloud, const std::optional<robot::Joints>& q) {
  std::vector<std::vector<double>> stages(9);
  std::size_t objects = 0;
  for (auto _ : state) {
    const auto res = pipe.process(cloud, q);
    benchmark::DoNotOptimize(res.objects.data());
    objects = res.objects.size();
    const auto& t = res.times;
    const double v[] = {t.pass_through, t.voxel, t.self_filter, t.normals, t.plane, t.prism, t.clusters, t.boxes, t.total};
    for (std::size_t i = 0; i < 9; ++i) stages[i].push_back(v[i]);
  }
  const char* names[] = {"pass_ms",  "voxel_ms",    "self_ms",  "normals_ms", "plane_ms",
                         "prism_ms", "clusters_ms", "boxes_ms", "total_ms"};
  for (std::size_t i = 0; i < 9; ++i) state.counters[names[i]] = median(stages[i]);
  state.counters["objects"] = static_cast<double>(objects);
}

void BM_MugFrameDefault(benchmark::State& state) {
  TabletopPipeline pipe;
  run(state, pipe, mug(), std::nullopt);
}
BENCHMARK(BM_MugFrameDefault)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Reference: the tutorials' settings on every point (no voxel grid).
void BM_MugFrameFullResolution(benchmark::State& state) {
  TabletopConfig c;
  c.voxel_leaf = 0.0;
  c.cluster_tolerance = 0.01;
  TabletopPipeline pipe(c);
  run(state, pipe, mug(), std::nullopt);
}
BENCHMARK(BM_MugFrameFullResolution)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_SyntheticTableWithArm(benchmark::State& state) {
  SyntheticScene s;
  s.camera_to_world = lookAt(Eigen::Vector3d(0.45, -0.75, 0.85), Eigen::Vector3d(0.45, 0.05, 0.0));
  s.table.min = Eigen::Vector2d(-0.2, -0.6);
  s.table.max = Eigen::Vector2d(1.0, 0.6);
  for (int i = 0; i < 4; ++i) {
    Object o;
    o.shape = i % 2 ? Shape::Cylinder : Shape::Box;
    o.size = Eigen::Vector3d(0.06, 0.06, 0.1);
    o.center = Eigen::Vector3d(0.3 + 0.15 * i, i % 2 ? 0.25 : -0.25, 0.05);
    s.objects.push_back(o);
  }
  s.arm = (robot::Joints() << 0.3, -1.2, 1.6, -1.9, -1.57, 0.0).finished();
  const PointCloud cloud = makeSyntheticCloud(s);
  TabletopConfig c;
  c.max_depth = 2.5;
  c.camera_to_world = s.camera_to_world;
  TabletopPipeline pipe(c);
  run(state, pipe, cloud, s.arm);
  state.counters["points"] = static_cast<double>(cloud.points.size());
}
BENCHMARK(BM_SyntheticTableWithArm)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
