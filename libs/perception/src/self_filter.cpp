#include "intentguide/perception/self_filter.hpp"

namespace intentguide::perception {

SelfFilter::SelfFilter(const robot::Ur5Kinematics& kinematics, const robot::Joints& q, double padding,
                       const Eigen::Isometry3d& world_to_sensor)
    : capsules_(robot::ur5LinkCapsules(kinematics, q, padding)) {
  for (auto& c : capsules_) {
    c.a = world_to_sensor * c.a;
    c.b = world_to_sensor * c.b;
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(c.radius);
    bounds_.extend(c.a - r);
    bounds_.extend(c.a + r);
    bounds_.extend(c.b - r);
    bounds_.extend(c.b + r);
  }
}

bool SelfFilter::contains(const Eigen::Vector3f& p) const noexcept {
  const Eigen::Vector3d x = p.cast<double>();
  if (!bounds_.contains(x)) return false;
  for (const auto& c : capsules_)
    if (c.axisDistance(x) <= c.radius) return true;
  return false;
}

}  // namespace intentguide::perception
