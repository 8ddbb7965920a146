// The PCL-free half of perception: tracking, self-filter, PCD header checks, configuration.
#include <gtest/gtest.h>

#include "intentguide/core/error.hpp"
#include "intentguide/perception/cloud.hpp"
#include "intentguide/perception/config.hpp"
#include "intentguide/perception/self_filter.hpp"
#include "intentguide/perception/synthetic.hpp"
#include "intentguide/perception/tracker.hpp"

using namespace intentguide;
using namespace intentguide::perception;

namespace {
DetectedObject at(double x, double y) {
  DetectedObject o;
  o.center = Eigen::Vector3d(x, y, 0.05);
  o.size = Eigen::Vector3d(0.05, 0.04, 0.1);
  return o;
}
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(Tracker, ConfirmsAfterNFramesAndKeepsIds) {
  TrackerConfig c;
  c.confirm_frames = 3;
  ObjectTracker t(c);
  EXPECT_TRUE(t.update(0.0, {at(0, 0), at(0.5, 0)}).objects.empty());
  EXPECT_TRUE(t.update(0.1, {at(0.5, 0.01), at(0.01, 0)}).objects.empty());  // order swapped
  const Scene& s = t.update(0.2, {at(0.02, 0), at(0.5, 0.02)});
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].id, 0);
  EXPECT_EQ(s.objects[1].id, 1);
  EXPECT_LT(s.objects[0].center.x(), 0.03);
  EXPECT_GT(s.objects[1].center.x(), 0.45);
  EXPECT_DOUBLE_EQ(s.stamp, 0.2);
}

TEST(Tracker, SmoothsPositionHoldsLostObjectsThenDropsThem) {
  TrackerConfig c;
  c.confirm_frames = 1;
  c.smoothing = 0.5;
  c.hold_time = 0.3;
  ObjectTracker t(c);
  t.update(0.0, {at(0, 0)});
  const Scene& s = t.update(0.1, {at(0.04, 0)});
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_NEAR(s.objects[0].center.x(), 0.02, 1e-12);  // halfway
  EXPECT_EQ(t.update(0.3, {}).objects.size(), 1u);    // unseen 0.2 s: held
  EXPECT_EQ(t.update(0.45, {}).objects.size(), 0u);   // unseen 0.35 s: dropped
  const Scene& again = t.update(0.5, {at(0.02, 0)});
  ASSERT_EQ(again.objects.size(), 1u);
  EXPECT_EQ(again.objects[0].id, 1) << "a dropped object comes back with a new id";
}

TEST(Tracker, GateSeparatesAJumpFromAMoveAndUnconfirmedTracksDie) {
  TrackerConfig c;
  c.confirm_frames = 2;
  c.gate = 0.05;
  ObjectTracker t(c);
  t.update(0.0, {at(0, 0)});
  t.update(0.1, {at(0.03, 0)});                  // within the gate: same object, confirmed
  const Scene& s = t.update(0.2, {at(0.3, 0)});  // a jump: new tentative track, old one held
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].id, 0);
  EXPECT_EQ(t.tracks().size(), 2u);
  t.update(0.3, {});  // the tentative one was not seen again: gone
  EXPECT_EQ(t.tracks().size(), 1u);
  EXPECT_NE(errorOf([&] { t.update(0.1, {}); }).find("before the previous frame"), std::string::npos);
}

TEST(SelfFilter, DropsPointsOnTheArmInTheSensorFrame) {
  robot::Ur5Kinematics kin;
  const robot::Joints q = (robot::Joints() << 0.3, -1.2, 1.6, -1.9, -1.57, 0.0).finished();
  const Eigen::Isometry3d cam = lookAt(Eigen::Vector3d(0.4, -0.8, 0.9), Eigen::Vector3d(0.4, 0, 0));
  const SelfFilter f(kin, q, 0.02, cam.inverse());
  const Eigen::Vector3d flange = kin.fk(q).position;
  EXPECT_TRUE(f.contains((cam.inverse() * flange).cast<float>()));
  EXPECT_TRUE(f.contains((cam.inverse() * Eigen::Vector3d(0, 0, 0.05)).cast<float>()));  // the base
  EXPECT_FALSE(f.contains((cam.inverse() * Eigen::Vector3d(0.8, -0.4, 0.05)).cast<float>()));
  EXPECT_FALSE(f.contains(Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN())));
}

TEST(SyntheticScene, IsDeterministicAndInTheSensorFrame) {
  SyntheticScene s;
  s.camera_to_world = lookAt(Eigen::Vector3d(0.4, -0.8, 0.9), Eigen::Vector3d(0.4, 0, 0));
  s.table.min = Eigen::Vector2d(0, 0);
  s.table.max = Eigen::Vector2d(0.2, 0.1);
  s.noise = 0.0;
  const PointCloud a = makeSyntheticCloud(s), b = makeSyntheticCloud(s);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.points.size(), 41u * 21u);  // 5 mm grid, corners included
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i], b.points[i]);
    EXPECT_NEAR((s.camera_to_world * a.points[i].cast<double>()).z(), 0.0, 1e-6);  // on the table top
    EXPECT_GT(a.points[i].z(), 0.5f);                                              // in front of the sensor
  }
}

TEST(PcdHeader, EveryMalformedHeaderNamesItsLineAndField) {
  const std::string ok =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 nan\n";
  EXPECT_EQ(validatePcd(ok, "ok.pcd"), 2u);
  auto err = [&](const std::string& from, const std::string& to) {
    std::string bad = ok;
    bad.replace(bad.find(from), from.size(), to);
    return errorOf([&] { (void)validatePcd(bad, "bad.pcd"); });
  };
  EXPECT_NE(err("SIZE 4 4 4", "SIZE 4 4").find("bad.pcd:3: field 'SIZE': has 2 entries for 3 fields"), std::string::npos);
  EXPECT_NE(err("TYPE F F F", "TYPE F F I").find("bad.pcd:4: field 'z'"), std::string::npos);
  EXPECT_NE(err("FIELDS x y z", "FIELDS x y w").find("needs x, y and z"), std::string::npos);
  EXPECT_NE(err("POINTS 2", "POINTS 3").find("bad.pcd:8: field 'POINTS'"), std::string::npos);
  EXPECT_NE(err("WIDTH 2", "WIDTH 99999999999").find("more than"), std::string::npos);
  EXPECT_NE(err("4 5 nan", "4 5").find("bad.pcd:11: 2 values, the header promises 3"), std::string::npos);
  EXPECT_NE(err("4 5 nan", "4 5 six").find("'six' is not a number"), std::string::npos);
  EXPECT_NE(err("DATA ascii", "DATA jpeg").find("found 'jpeg'"), std::string::npos);
  EXPECT_NE(err("VERSION 0.7", "SIZE 4 4 4").find("appears twice"), std::string::npos);
  EXPECT_NE(err("DATA ascii\n1 2 3\n4 5 nan\n", "DATA binary\n").find("binary body holds 0 bytes"), std::string::npos);
  EXPECT_NE(errorOf([] { (void)validatePcd("", "empty.pcd"); }).find("missing from the header"), std::string::npos);
  // fuzz_pcd: a whitespace-only header line crashed PCL 1.13's reader (null dereference).
  EXPECT_NE(err("VERSION 0.7\n", "VERSION 0.7\n\v\n").find("bad.pcd:2: a header line holds only whitespace"), std::string::npos);
  EXPECT_NE(err("VERSION 0.7\n", "VERSION 0.7\n \r\n").find("only whitespace"), std::string::npos);
  EXPECT_NE(err("WIDTH 2", "WIDTH\x01 2").find("control or non-ASCII"), std::string::npos);
  // fuzz_pcd (CI): PCL's reader goes on parsing header lines after DATA, so a binary body that
  // begins like one (here a comment, then a new POINTS) re-defined the cloud and corrupted the heap.
  const std::string binary_head =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  std::string body = "#\nPOINTS 9\n";
  body.resize(24, 'a');
  EXPECT_NE(errorOf([&] {
              (void)validatePcd(binary_head + body, "b.pcd");
            }).find("b.pcd:10: field 'DATA': the data begins like a header line ('#')"),
            std::string::npos);
  body.erase(0, 1);  // an empty line first: PCL skips it and reads the next
  body.resize(24, 'a');
  EXPECT_NE(errorOf([&] {
              (void)validatePcd(binary_head + body, "b.pcd");
            }).find("b.pcd:11: field 'DATA': the data begins like a header line ('POINTS')"),
            std::string::npos);
  std::string floats(24, '\0');  // a body of zeros is data, not header
  EXPECT_EQ(validatePcd(binary_head + floats, "b.pcd"), 2u);
}

TEST(PerceptionConfig, FormatParsesBackAndErrorsNameTheKey) {
  PerceptionConfig c;
  c.tabletop.voxel_leaf = 0.01;
  c.tabletop.camera_to_world.translation() = Eigen::Vector3d(0.1, -0.2, 0.9);
  c.tabletop.camera_to_world.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix();
  c.tracker.confirm_frames = 5;
  const PerceptionConfig back = parsePerceptionConfig(formatPerceptionConfig(c), "round.yaml");
  EXPECT_DOUBLE_EQ(back.tabletop.voxel_leaf, 0.01);
  EXPECT_EQ(back.tracker.confirm_frames, 5);
  EXPECT_TRUE(back.tabletop.camera_to_world.isApprox(c.tabletop.camera_to_world, 1e-5));
  EXPECT_EQ(formatPerceptionConfig(back), formatPerceptionConfig(c));

  const auto m =
      parsePerceptionConfig("camera_to_world:\n  matrix: [0, -1, 0, 1,  1, 0, 0, 2,  0, 0, 1, 3,  0, 0, 0, 1]\n", "m.yaml");
  EXPECT_TRUE(m.tabletop.camera_to_world.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE((m.tabletop.camera_to_world * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(1, 3, 3)));

  auto err = [](const std::string& y) { return errorOf([&] { (void)parsePerceptionConfig(y, "p.yaml"); }); };
  EXPECT_NE(err("plane:\n  treshold_m: 0.01\n").find("p.yaml:2: key 'plane.treshold_m': unknown key"), std::string::npos);
  EXPECT_NE(err("voxel_leaf_m: 2\n").find("key 'voxel_leaf_m': 2 is out of range"), std::string::npos);
  EXPECT_NE(err("tracking:\n  confirm_frames: 2.5\n").find("whole number"), std::string::npos);
  EXPECT_NE(err("camera_to_world:\n  quat_xyzw: [0, 0, 0.5, 0.5]\n").find("unit quaternion"), std::string::npos);
  EXPECT_NE(err("camera_to_world:\n  matrix: [1, 0, 0, 0,  0, 2, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]\n").find("rigid transform"),
            std::string::npos);
  EXPECT_NE(err("pass_through:\n  min_depth_m: 2\n  max_depth_m: 1\n").find("must exceed"), std::string::npos);
}
