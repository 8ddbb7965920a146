#pragma once
// Robot self-filter: the UR5's links as padded capsules, so points on the arm are never taken
// for objects. PCL-free.
#include <Eigen/Geometry>
#include <array>

#include "intentguide/robot/ur5.hpp"

namespace intentguide::perception {

class SelfFilter {
 public:
  /// Capsules of the arm at `q` (world frame, radius + `padding` m), expressed in the frame
  /// of the points to be tested: sensor_p = world_to_sensor * world_p.
  SelfFilter(const robot::Ur5Kinematics& kinematics, const robot::Joints& q, double padding,
             const Eigen::Isometry3d& world_to_sensor = Eigen::Isometry3d::Identity());

  /// True when `p` (sensor frame, m) lies inside one of the capsules.
  [[nodiscard]] bool contains(const Eigen::Vector3f& p) const noexcept;

  [[nodiscard]] const std::array<robot::Capsule, robot::kUr5Capsules>& capsules() const noexcept { return capsules_; }

 private:
  std::array<robot::Capsule, robot::kUr5Capsules> capsules_;
  Eigen::AlignedBox3d bounds_;  // of all capsules: the quick reject
};

}  // namespace intentguide::perception
