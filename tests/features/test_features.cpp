// The per-object features (thesis §4.1) and the window buffer the LSTM reads.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "intentguide/features/features.hpp"

using namespace intentguide;
using namespace intentguide::features;

TEST(Features, DistanceAndEeAxisAngleAreThoseOfThesisSection41) {
  FeatureExtractor fx({}, 3);
  const Eigen::Vector3d objects[] = {{1, 0, 0}, {0, 0, -2}, {0, 0, 0}};
  // EE z axis pointing down (180° about x).
  const Eigen::Quaterniond down(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()));
  float out[6];
  ASSERT_TRUE(fx.update(Eigen::Vector3d::Zero(), down, objects, 3, out));
  EXPECT_FLOAT_EQ(out[0], 1.0f);
  EXPECT_NEAR(out[1], std::numbers::pi / 2, 1e-6);
  EXPECT_FLOAT_EQ(out[2], 2.0f);
  EXPECT_NEAR(out[3], 0.0, 1e-6);
  EXPECT_EQ(out[4], 0.0f) << "zero distance";
  EXPECT_EQ(out[5], 0.0f) << "defined at zero distance, not NaN";
  const Eigen::Vector3d bad[] = {{std::nan(""), 0, 0}};
  EXPECT_FALSE(fx.update(Eigen::Vector3d::Zero(), down, bad, 1, out));
  EXPECT_FALSE(fx.update(Eigen::Vector3d::Zero(), down, objects, 4, out)) << "more than max objects";
}

TEST(Features, HeadingModeFollowsSmoothedMotionAndHoldsWhenStill) {
  FeatureExtractor fx({FeatureMode::Heading, 100.0, 0.05, 0.01}, 1);
  const Eigen::Vector3d obj[] = {{0, 1, 0}};
  float out[2];
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < 100; ++i) {
    p.x() += 0.002;  // 0.2 m/s along x
    fx.update(p, Eigen::Quaterniond::Identity(), obj, 1, out);
  }
  EXPECT_TRUE(fx.axis().isApprox(Eigen::Vector3d::UnitX(), 1e-6));
  const float moving_angle = out[1];
  for (int i = 0; i < 100; ++i) fx.update(p, Eigen::Quaterniond::Identity(), obj, 1, out);  // still
  EXPECT_TRUE(fx.axis().isApprox(Eigen::Vector3d::UnitX(), 1e-6)) << "heading held while still";
  EXPECT_NEAR(out[1], moving_angle, 1e-6);
}

TEST(WindowBuffer, KeepsTheLastWindowOldestFirstAndNormalises) {
  WindowBuffer w(3, 2);
  for (int i = 0; i < 5; ++i) {
    const float fi = static_cast<float>(i);
    const float f[4] = {fi, 10.0f + fi, 100.0f + fi, 1000.0f + fi};
    w.push(f, 2);
  }
  ASSERT_TRUE(w.full());
  float out[12];
  w.read(out);
  const float expect[12] = {2, 12, 3, 13, 4, 14, 102, 1002, 103, 1003, 104, 1004};
  for (int i = 0; i < 12; ++i) EXPECT_EQ(out[i], expect[i]) << i;
  const float mean[2] = {1, 10}, sd[2] = {2, 4};
  w.read(out, mean, sd);
  EXPECT_FLOAT_EQ(out[0], 0.5f);
  EXPECT_FLOAT_EQ(out[1], 0.5f);
}
