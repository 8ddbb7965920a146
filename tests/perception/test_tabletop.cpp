// The PCL pipeline on real clouds from the PCL project (../shared/data/pcd, published numbers
// in its README) and on synthetic scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include "intentguide/core/error.hpp"
#include "intentguide/core/rng.hpp"
#include "intentguide/perception/synthetic.hpp"
#include "intentguide/perception/tabletop.hpp"
#include "intentguide/perception/tracker.hpp"

using namespace intentguide;
using namespace intentguide::perception;

namespace {
const std::string kPcd = std::string(INTENTGUIDE_SHARED_DATA) + "/pcd/";

// Coefficients equal up to sign.
double planeDistance(const Eigen::Vector4d& a, const Eigen::Vector4d& b) { return std::min((a - b).norm(), (a + b).norm()); }

TabletopConfig publishedSettings() {
  TabletopConfig c;
  c.voxel_leaf = 0.0;  // the tutorials run on every point
  return c;
}
}  // namespace

TEST(PcdReader, ReadsTheMugSceneBinaryCompressed) {
  const PointCloud cloud = loadPcd(kPcd + "table_scene_mug_stereo_textured.pcd");
  EXPECT_EQ(cloud.width, 640u);
  EXPECT_EQ(cloud.height, 480u);
  ASSERT_EQ(cloud.points.size(), 307200u);
  std::size_t finite = 0;
  for (const auto& p : cloud.points) finite += p.allFinite() ? 1 : 0;
  EXPECT_EQ(finite, 209280u);  // published
}

// PCL tutorials (README): RANSAC plane, threshold 0.01, on the z in [0, 1.1] cloud: 123727 inliers.
TEST(Tabletop, MugScenePlainRansacPlaneMatchesPublishedInliers) {
  TabletopConfig c = publishedSettings();
  c.max_depth = 1.1;
  c.plane_threshold = 0.01;
  c.plane_iterations = 50;  // SACSegmentation's default, as in the tutorial
  TabletopPipeline pipe(c);
  const auto res = pipe.process(loadPcd(kPcd + "table_scene_mug_stereo_textured.pcd"));
  EXPECT_EQ(res.filtered_points, 139656u);  // published pass-through count
  ASSERT_TRUE(res.plane_found);
  EXPECT_NEAR(static_cast<double>(res.plane_inliers), 123727.0, 0.02 * 123727.0);
  const Eigen::Vector4d published(-0.0161854, 0.837724, 0.545855, -0.528787);
  EXPECT_LT(planeDistance(res.plane, published), 0.02) << res.plane.transpose();
}

// Cylinder segmentation tutorial: z in [0, 1.5] (139897 points), normals K = 50,
// SACMODEL_NORMAL_PLANE weight 0.1, 100 iterations, threshold 0.03.
TEST(Tabletop, MugSceneNormalPlaneMatchesPublishedCoefficients) {
  TabletopConfig c = publishedSettings();
  c.max_depth = 1.5;
  c.plane_normals = true;
  c.normal_neighbours = 50;
  c.normal_weight = 0.1;
  c.plane_iterations = 100;
  c.plane_threshold = 0.03;
  TabletopPipeline pipe(c);
  const auto res = pipe.process(loadPcd(kPcd + "table_scene_mug_stereo_textured.pcd"));
  EXPECT_EQ(res.filtered_points, 139897u);
  ASSERT_TRUE(res.plane_found);
  const Eigen::Vector4d published(-0.0161854, 0.837724, 0.545855, -0.528787);
  EXPECT_LT(planeDistance(res.plane, published), 0.01) << res.plane.transpose();
  EXPECT_NEAR(static_cast<double>(res.plane_inliers), 117410.0, 0.02 * 117410.0);

  // pcl-tools: the largest cluster above the plane (tolerance 0.01) has about 15691 points.
  c.cluster_tolerance = 0.01;
  TabletopPipeline fine(c);
  const auto clustered = fine.process(loadPcd(kPcd + "table_scene_mug_stereo_textured.pcd"));
  ASSERT_FALSE(clustered.objects.empty());
  EXPECT_NEAR(static_cast<double>(clustered.objects[0].points), 15691.0, 0.02 * 15691.0);
}

// The default pipeline (5 mm voxels): exactly one object, the mug, near the published
// cylinder axis, about 8 cm across (13 cm along the handle), well inside the time budget.
TEST(Tabletop, MugSceneDefaultPipelineFindsExactlyTheMug) {
  TabletopPipeline pipe;
  const auto res = pipe.process(loadPcd(kPcd + "table_scene_mug_stereo_textured.pcd"));
  ASSERT_TRUE(res.plane_found);
  const Eigen::Vector4d published(-0.0161854, 0.837724, 0.545855, -0.528787);
  EXPECT_LT(planeDistance(res.plane, published), 0.01) << res.plane.transpose();
  ASSERT_EQ(res.objects.size(), 1u);
  const auto& mug = res.objects[0];
  const Eigen::Vector3d axis_point(0.0452105, 0.0924601, 0.790215), axis(0.20495, -0.721649, -0.661225);
  const Eigen::Vector3d rel = mug.centroid - axis_point;
  const double off_axis = (rel - rel.dot(axis.normalized()) * axis.normalized()).norm();
  EXPECT_LT(off_axis, 0.0396354) << "centroid " << mug.centroid.transpose();  // within the published radius
  const double across = std::min(mug.size.x(), mug.size.y()), along = std::max(mug.size.x(), mug.size.y());
  EXPECT_NEAR(across, 2 * 0.0396354, 0.015);  // the published diameter
  EXPECT_LT(along, 0.14);                     // diameter + handle
  EXPECT_GT(mug.size.z(), 0.07);              // a mug's height above the table
  EXPECT_LT(mug.size.z(), 0.14);
  // The box stands on the table: its centre is half its height above the plane.
  EXPECT_NEAR(res.plane.head<3>().dot(mug.center) + res.plane[3], 0.5 * mug.size.z(), 1e-6);
}

// PCL's own test: more than 2000 inliers at 0.03, coefficients / d ~ (-0.8964, -0.5868, -1.208) +- 0.1.
TEST(Tabletop, SacPlaneTestCloud) {
  TabletopConfig c = publishedSettings();
  c.min_depth = -10;
  c.max_depth = 10;
  c.plane_threshold = 0.03;
  TabletopPipeline pipe(c);
  const auto res = pipe.process(loadPcd(kPcd + "sac_plane_test.pcd"));
  ASSERT_TRUE(res.plane_found);
  EXPECT_GT(res.plane_inliers, 2000u);
  const Eigen::Vector3d by_d = res.plane.head<3>() / res.plane[3];
  EXPECT_LT((by_d - Eigen::Vector3d(-0.8964, -0.5868, -1.208)).cwiseAbs().maxCoeff(), 0.1) << by_d.transpose();
}

namespace {
// A table with objects seen from above and in front of the robot.
SyntheticScene syntheticTable(std::uint64_t seed) {
  SyntheticScene s;
  s.camera_to_world = lookAt(Eigen::Vector3d(0.45, -0.75, 0.85), Eigen::Vector3d(0.45, 0.05, 0.0));
  auto add = [&](Shape shape, double x, double y, Eigen::Vector3d size) {
    Object o;
    o.id = static_cast<int>(s.objects.size());
    o.shape = shape;
    o.size = size;
    o.center = Eigen::Vector3d(x, y, 0.5 * size.z());
    s.objects.push_back(o);
  };
  add(Shape::Box, 0.55, 0.25, {0.06, 0.06, 0.12});
  add(Shape::Cylinder, 0.35, -0.2, {0.07, 0.07, 0.10});
  add(Shape::Box, 0.7, -0.05, {0.05, 0.08, 0.06});
  add(Shape::Cylinder, 0.25, 0.3, {0.05, 0.05, 0.15});
  s.table.min = Eigen::Vector2d(-0.2, -0.6);
  s.table.max = Eigen::Vector2d(1.0, 0.6);
  s.seed = seed;
  return s;
}
TabletopConfig syntheticConfig(const SyntheticScene& s) {
  TabletopConfig c;
  c.max_depth = 2.5;
  c.camera_to_world = s.camera_to_world;
  return c;
}
// The arm reaching over the table between the objects.
robot::Joints reaching() { return (robot::Joints() << 0.3, -1.2, 1.6, -1.9, -1.57, 0.0).finished(); }

std::size_t matched(const std::vector<DetectedObject>& found, const std::vector<Object>& truth, double tol) {
  std::size_t n = 0;
  for (const auto& t : truth)
    for (const auto& f : found)
      if ((f.center - t.center).norm() < tol) {
        ++n;
        break;
      }
  return n;
}
}  // namespace

TEST(Tabletop, SyntheticSceneFindsEveryObjectInTheWorldFrame) {
  const SyntheticScene s = syntheticTable(3);
  TabletopPipeline pipe(syntheticConfig(s));
  const auto res = pipe.process(makeSyntheticCloud(s));
  ASSERT_TRUE(res.plane_found);
  EXPECT_LT((res.plane - Eigen::Vector4d(0, 0, 1, 0)).norm(), 0.01) << res.plane.transpose();  // the table, world frame
  ASSERT_EQ(res.objects.size(), s.objects.size());
  EXPECT_EQ(matched(res.objects, s.objects, 0.02), s.objects.size());
  for (const auto& t : s.objects) {
    for (const auto& f : res.objects) {
      if ((f.center - t.center).norm() > 0.02) continue;
      EXPECT_NEAR(f.size.z(), t.size.z(), 0.015);
      // Footprint sides (longer first): the hull of noisy points (2 mm) errs on the large side.
      const double t_long = std::max(t.size.x(), t.size.y()), t_short = std::min(t.size.x(), t.size.y());
      EXPECT_GE(f.size.x(), f.size.y());
      EXPECT_GT(f.size.x(), t_long - 0.005);
      EXPECT_LT(f.size.x(), t_long + 0.02);
      EXPECT_GT(f.size.y(), t_short - 0.005);
      EXPECT_LT(f.size.y(), t_short + 0.02);
    }
  }
}

TEST(Tabletop, SelfFilterKeepsTheArmOutOfTheObjects) {
  SyntheticScene s = syntheticTable(4);
  s.arm = reaching();
  TabletopPipeline pipe(syntheticConfig(s));
  const PointCloud cloud = makeSyntheticCloud(s);
  const auto blind = pipe.process(cloud);
  EXPECT_GT(blind.objects.size(), s.objects.size()) << "without the joint state the arm looks like objects";
  const auto filtered = pipe.process(cloud, s.arm);
  EXPECT_GT(filtered.self_filtered, 1000u);
  EXPECT_EQ(filtered.objects.size(), s.objects.size());
  EXPECT_EQ(matched(filtered.objects, s.objects, 0.02), s.objects.size());
}

TEST(Tabletop, TrackedIdsStayStableWhileObjectsMoveAndOneIsHidden) {
  SyntheticScene s = syntheticTable(5);
  TabletopPipeline pipe(syntheticConfig(s));
  ObjectTracker tracker;
  std::map<int, int> id_of_truth;  // truth index -> published id
  const double dt = 1.0 / 15.0;    // a 15 Hz camera
  for (int frame = 0; frame < 20; ++frame) {
    SyntheticScene f = s;
    f.seed = 100 + static_cast<std::uint64_t>(frame);
    f.objects[0].center.x() += 0.01 * frame;                               // slides 1 cm per frame
    if (frame >= 8 && frame < 11) f.objects.erase(f.objects.begin() + 2);  // hidden for 0.2 s
    const auto res = pipe.process(makeSyntheticCloud(f));
    const Scene& scene = tracker.update(frame * dt, res.objects);
    EXPECT_DOUBLE_EQ(scene.stamp, frame * dt);
    if (frame < 2) {
      EXPECT_TRUE(scene.objects.empty()) << "published before confirmation";
      continue;
    }
    ASSERT_EQ(scene.objects.size(), s.objects.size()) << "frame " << frame;
    for (std::size_t t = 0; t < s.objects.size(); ++t) {
      const Eigen::Vector3d truth =
          s.objects[t].center + (t == 0 ? Eigen::Vector3d(0.01 * frame, 0, 0) : Eigen::Vector3d::Zero());
      const Object* best = nullptr;
      for (const auto& o : scene.objects)
        if (!best || (o.center - truth).norm() < (best->center - truth).norm()) best = &o;
      ASSERT_NE(best, nullptr);
      EXPECT_LT((best->center - truth).norm(), 0.03) << "frame " << frame << " object " << t;
      auto [it, fresh] = id_of_truth.emplace(static_cast<int>(t), best->id);
      EXPECT_EQ(it->second, best->id) << "id changed at frame " << frame;
    }
  }
}

TEST(Tabletop, BadCloudsGiveAnEmptySceneWithAWarning) {
  TabletopPipeline pipe;
  const auto empty = pipe.process(PointCloud{});
  EXPECT_FALSE(empty.plane_found);
  EXPECT_TRUE(empty.objects.empty());
  ASSERT_EQ(empty.warnings.size(), 1u);
  EXPECT_NE(empty.warnings[0].find("empty"), std::string::npos);

  PointCloud nan;
  nan.points.assign(1000, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const auto all_nan = pipe.process(nan);
  EXPECT_FALSE(all_nan.plane_found);
  ASSERT_EQ(all_nan.warnings.size(), 1u);
  EXPECT_NE(all_nan.warnings[0].find("0 usable points"), std::string::npos) << all_nan.warnings[0];

  PointCloud fog;  // uniform points in a cube: no plane holds 500 of them
  Rng rng(2);
  for (int i = 0; i < 5000; ++i)
    fog.points.emplace_back(static_cast<float>(rng.uniform(-0.5, 0.5)), static_cast<float>(rng.uniform(-0.5, 0.5)),
                            static_cast<float>(rng.uniform(0.5, 1.4)));
  TabletopConfig c;
  c.voxel_leaf = 0.0;
  TabletopPipeline raw(c);
  const auto no_plane = raw.process(fog);
  EXPECT_FALSE(no_plane.plane_found);
  ASSERT_EQ(no_plane.warnings.size(), 1u);
  EXPECT_NE(no_plane.warnings[0].find("no table plane"), std::string::npos) << no_plane.warnings[0];
}

TEST(PcdReader, ForeignAndTruncatedFilesAreClearErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "intentguide_pcd_test";
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return (dir / name).string();
  };
  auto message = [](const std::string& path) {
    try {
      (void)loadPcd(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(write("trial.csv", "t,x,y,z\n0,1,2,3\n")).find("not a PCD header keyword"), std::string::npos);
  const std::string mug = kPcd + "table_scene_mug_stereo_textured.pcd";
  std::ifstream in(mug, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = message(write("cut.pcd", bytes.substr(0, bytes.size() / 2)));
  EXPECT_NE(cut.find("truncated"), std::string::npos) << cut;
  EXPECT_NE(cut.find("cut.pcd:11"), std::string::npos) << cut;  // the DATA line
  EXPECT_NE(message(dir.string() + "/missing.pcd").find("missing.pcd"), std::string::npos);
  std::filesystem::remove_all(dir);
}
