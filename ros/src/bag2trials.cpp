#include "intentguide/ros/bag2trials.hpp"

#include <fmt/format.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/serialization.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Header.h>
#include <std_msgs/Int32.h>
#include <tf2_msgs/TFMessage.h>

#include <stdexcept>

#include "bag_reader.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/core/trial_segmenter.hpp"

namespace intentguide::rosbridge {
namespace {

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
  const bool from_tf = !options.ee_frame.empty();
  const auto messages = readBag(bag_path, recordingStreams(options));
  bool has_clutch = false;
  for (const auto& m : messages) has_clutch = has_clutch || m.topic == tp.clutch;
  TrialSegmenter seg(options, bag_path, has_clutch);
  for (const BagMessage& m : messages) {
    const std::string& topic = m.topic;
    const auto seconds = [&](const std_msgs::Header& h) { return h.stamp.isZero() ? m.time : h.stamp.toSec(); };
    auto wrong = [&](const char* want) {
      throw InputError(bag_path, m.index, topic, std::string("expected ") + want + ", found " + m.type, "topic");
    };
    try {
      if (topic == tp.clutch) {
        std_msgs::Bool b;
        if (!decode(m, "std_msgs/Bool", b, bag_path)) wrong("std_msgs/Bool");
        seg.clutch(b.data);
      } else if (topic == tp.goal) {
        std_msgs::Int32 g;
        if (!decode(m, "std_msgs/Int32", g, bag_path)) wrong("std_msgs/Int32");
        seg.goal(g.data);
      } else if (topic == tp.objects && options.objects.empty()) {
        geometry_msgs::PoseArray a;
        if (!decode(m, "geometry_msgs/PoseArray", a, bag_path)) wrong("geometry_msgs/PoseArray");
        feedObjects(seg, a);
      } else if (from_tf && (topic == tp.tf || topic == tp.tf_static)) {
        tf2_msgs::TFMessage tf;
        if (!decode(m, "tf2_msgs/TFMessage", tf, bag_path)) wrong("tf2_msgs/TFMessage");
        feedTransforms(seg, tf, seconds, topic == tp.tf_static);
      } else if (topic == tp.ee && !from_tf) {
        geometry_msgs::PoseStamped ps;
        if (!decode(m, "geometry_msgs/PoseStamped", ps, bag_path)) wrong("geometry_msgs/PoseStamped");
        feedEePose(seg, ps, seconds);
      }
    } catch (const std::invalid_argument& e) {
      throw InputError(bag_path, m.index, topic, e.what(), "topic");
    }
  }
  return seg.finish();
}

}  // namespace intentguide::rosbridge
