#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <numbers>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "intentguide/core/geometry.hpp"
#include "intentguide/core/parallel.hpp"
#include "intentguide/core/rng.hpp"
#include "intentguide/core/scene.hpp"

using namespace intentguide;

TEST(Geometry, AngleBetweenIsAccurateAndDefinedAtZero) {
  EXPECT_NEAR(angleBetween({1, 0, 0}, {0, 1, 0}), std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(angleBetween({1, 0, 0}, {-1, 1e-9, 0}), std::numbers::pi - 1e-9, 1e-15);
  EXPECT_NEAR(angleBetween({1, 0, 0}, {1, 1e-9, 0}), 1e-9, 1e-20);
  EXPECT_EQ(angleBetween({0, 0, 0}, {1, 0, 0}), 0.0);
}

TEST(Geometry, PoseCompositionAndInverse) {
  Pose a{{0.1, 0.2, 0.3}, Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()))};
  const Pose id = a * a.inverse();
  EXPECT_LT(id.position.norm(), 1e-15);
  EXPECT_LT(rotationDistance(id.orientation, Eigen::Quaterniond::Identity()), 1e-7);
  EXPECT_TRUE(a.zAxis().isApprox(a.orientation.toRotationMatrix().col(2)));
}

namespace {
struct Xyz {
  double x, y, z;
};
struct Xyzw {
  double x, y, z, w;
};
struct PoseMsg {  // the field layout of geometry_msgs/Pose (ROS 1 and the DDS struct)
  Xyz position;
  Xyzw orientation;
};
}  // namespace

TEST(Geometry, PoseFromMsgNormalisesAndRejectsAnUnsetQuaternion) {
  const Pose p = poseFromMsg(PoseMsg{{0.1, -0.2, 0.3}, {0, 0, 2, 2}});  // 90° about z, not unit
  EXPECT_TRUE(p.position.isApprox(Eigen::Vector3d(0.1, -0.2, 0.3)));
  EXPECT_NEAR(p.orientation.norm(), 1.0, 1e-15);
  EXPECT_TRUE(p.zAxis().isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE((p.orientation * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  const Pose unset = poseFromMsg(PoseMsg{{0.1, 0.2, 0.3}, {0, 0, 0, 0}});
  EXPECT_TRUE(std::isnan(unset.orientation.w()));
  EXPECT_FALSE(unset.orientation.coeffs().allFinite());
}

TEST(Scene, DistanceToBoxAndCylinder) {
  Object box{0, "b", Shape::Box, {0.1, 0.2, 0.3}, {1.0, 0.0, 0.15}};
  EXPECT_DOUBLE_EQ(distanceToObject(box, {1.0, 0.0, 0.15}), 0.0);
  EXPECT_NEAR(distanceToObject(box, {1.0, 0.0, 0.40}), 0.10, 1e-12);
  EXPECT_NEAR(distanceToObject(box, {1.08, 0.13, 0.15}), std::hypot(0.03, 0.03), 1e-12);
  Object cyl{1, "c", Shape::Cylinder, {0.1, 0.1, 0.2}, {0.0, 0.0, 0.1}};
  EXPECT_NEAR(distanceToObject(cyl, {0.3, 0.4, 0.1}), 0.45, 1e-12);
  EXPECT_NEAR(distanceToObject(cyl, {0.0, 0.0, 0.25}), 0.05, 1e-12);
}

TEST(Rng, DeterministicUniformAndNormalMoments) {
  Rng a(42), b(42), c(43);
  EXPECT_EQ(a.next(), b.next());
  EXPECT_NE(a.next(), c.next());
  Rng r(7);
  double sum = 0, sum2 = 0, lo = 1, hi = 0;
  constexpr int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    const double z = r.normal();
    sum += z;
    sum2 += z * z;
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
}

TEST(ParallelFor, EveryIndexOnceWhateverTheThreadsAndTheFirstErrorComesBack) {
  for (int threads : {0, 1, 3, 64}) {
    std::vector<int> hits(1000, 0);
    parallelFor(1000, threads, [&](int i) { hits[static_cast<std::size_t>(i)] += i; });
    for (int i = 0; i < 1000; ++i) EXPECT_EQ(hits[static_cast<std::size_t>(i)], i) << threads;
  }
  std::set<std::thread::id> ids;
  std::mutex m;
  parallelFor(64, 4, [&](int) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const std::lock_guard lock(m);
    ids.insert(std::this_thread::get_id());
  });
  EXPECT_GT(ids.size(), 1u);  // 64 sleeps of 5 ms: more than one thread took some
  parallelFor(0, 4, [](int) { FAIL() << "no index"; });
  for (int threads : {1, 2}) {
    std::atomic<int> after{0};
    EXPECT_THROW(parallelFor(100, threads,
                             [&](int i) {
                               if (i == 10) throw std::runtime_error("trial 10");
                               if (i > 10) ++after;
                             }),
                 std::runtime_error);
    if (threads == 1) {
      EXPECT_EQ(after, 0);  // handing out stops at the error
    }
  }
  EXPECT_GE(hardwareThreads(), 1);
}
