#include "intentguide/ros/bag2trials.hpp"

#include <fmt/format.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/serialization.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Int32.h>

#include <cmath>
#include <limits>

#include "bag_reader.hpp"
#include "intentguide/core/error.hpp"

namespace intentguide::rosbridge {
namespace {

struct Segment {
  Trial trial;
};

// Decodes `m` as a T, or nullopt when the bag records another type under that topic.
template <class T>
bool decode(const BagMessage& m, const std::string& type, T& out, const std::string& path) {
  if (m.type != type) return false;
  try {
    ros::serialization::IStream stream(const_cast<std::uint8_t*>(m.data.data()), static_cast<std::uint32_t>(m.data.size()));
    ros::serialization::deserialize(stream, out);
  } catch (const std::exception& e) {
    throw InputError(path, m.index, m.topic, std::string("cannot decode the message: ") + e.what(), "topic");
  }
  return true;
}

}  // namespace

std::vector<Trial> bagToTrials(const std::string& bag_path, const BagOptions& options) {
  const auto& tp = options.topics;
  const auto messages = readBag(bag_path, {tp.ee, tp.objects, tp.clutch, tp.goal});
  bool has_clutch = false;
  for (const auto& m : messages) has_clutch = has_clutch || m.topic == tp.clutch;

  std::vector<Trial> out;
  std::vector<Eigen::Vector3d> objects;
  bool pressed = !has_clutch;
  int goal = -1;
  Segment seg;
  auto finish = [&] {
    Trial& t = seg.trial;
    if (t.rows() >= 2 && t.t.back() - t.t.front() >= options.min_duration) {
      int label = goal;
      std::string source = "goal topic " + tp.goal;
      if (label < 0 || label >= t.num_objects) {
        const std::size_t last = t.rows() - 1;
        double best = std::numeric_limits<double>::infinity();
        for (int k = 0; k < t.num_objects; ++k) {
          const double d = (t.object(last, k) - t.ee_position[last]).norm();
          if (d < best) best = d, label = k;
        }
        source = "nearest object at the end";
      }
      std::fill(t.goal.begin(), t.goal.end(), label);
      t.setMeta("source", bag_path);
      t.setMeta("goal_source", source);
      t.setMeta("trial_in_bag", std::to_string(out.size()));
      out.push_back(std::move(t));
    }
    seg = Segment{};
  };
  for (const BagMessage& m : messages) {
    const std::string& topic = m.topic;
    auto fail = [&](const std::string& msg) { throw InputError(bag_path, m.index, topic, msg, "topic"); };
    auto wrong = [&](const char* want) { fail(std::string("expected ") + want + ", found " + m.type); };
    if (topic == tp.clutch) {
      std_msgs::Bool b;
      if (!decode(m, "std_msgs/Bool", b, bag_path)) wrong("std_msgs/Bool");
      if (b.data && !pressed) seg = Segment{};
      if (!b.data && pressed) finish();
      pressed = b.data;
    } else if (topic == tp.goal) {
      std_msgs::Int32 g;
      if (!decode(m, "std_msgs/Int32", g, bag_path)) wrong("std_msgs/Int32");
      goal = g.data;
    } else if (topic == tp.objects) {
      geometry_msgs::PoseArray a;
      if (!decode(m, "geometry_msgs/PoseArray", a, bag_path)) wrong("geometry_msgs/PoseArray");
      objects.clear();
      for (const auto& p : a.poses) {
        const Eigen::Vector3d c(p.position.x, p.position.y, p.position.z);
        if (!c.allFinite()) fail("an object position is not finite");
        objects.push_back(c);
      }
    } else if (topic == tp.ee) {
      geometry_msgs::PoseStamped ps;
      if (!decode(m, "geometry_msgs/PoseStamped", ps, bag_path)) wrong("geometry_msgs/PoseStamped");
      const auto* p = &ps;
      if (!pressed || objects.empty()) continue;
      Trial& t = seg.trial;
      if (t.rows() == 0) {
        t.num_objects = static_cast<int>(objects.size());
        t.has_orientation = true;
      } else if (static_cast<int>(objects.size()) != t.num_objects) {
        fail(fmt::format("the object list changed from {} to {} within one clutch press", t.num_objects, objects.size()));
      }
      const double stamp = p->header.stamp.isZero() ? m.time : p->header.stamp.toSec();
      if (t.rows() && stamp <= t.t.back()) {
        if (stamp == t.t.back()) continue;  // a repeated pose: the same sample
        fail(fmt::format("stamp {:.6f} goes back in time (previous {:.6f})", stamp, t.t.back()));
      }
      const auto& q = p->pose.orientation;
      Eigen::Quaterniond rot(q.w, q.x, q.y, q.z);
      const Eigen::Vector3d pos(p->pose.position.x, p->pose.position.y, p->pose.position.z);
      if (!pos.allFinite() || !rot.coeffs().allFinite() || rot.norm() < 1e-6)
        fail("the EE pose is not finite or its quaternion is zero");
      t.t.push_back(stamp);
      t.ee_position.push_back(pos);
      t.ee_orientation.push_back(rot.normalized());
      t.goal.push_back(-1);
      for (const auto& c : objects) t.object_position.push_back(c);
    }
  }
  if (pressed) finish();
  // Times relative to each trial's start, as the simulator writes them.
  for (auto& t : out) {
    const double t0 = t.t.front();
    for (auto& s : t.t) s -= t0;
  }
  return out;
}

}  // namespace intentguide::rosbridge
