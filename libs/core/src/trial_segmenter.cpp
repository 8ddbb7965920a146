#include "intentguide/core/trial_segmenter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace intentguide {

TrialSegmenter::TrialSegmenter(SegmenterOptions options) : o_(std::move(options)), pressed_(!o_.has_clutch) {}

namespace {
SegmenterOptions segmenterOptions(const RecordingOptions& r, std::string source, bool has_clutch) {
  SegmenterOptions o;
  o.min_duration = r.min_duration;
  o.has_clutch = has_clutch;
  o.source = std::move(source);
  o.goal_stream = r.topics.goal;
  o.ee_frame = r.ee_frame;
  o.world_frame = r.world_frame;
  return o;
}
}  // namespace

TrialSegmenter::TrialSegmenter(const RecordingOptions& recording, std::string source, bool has_clutch)
    : TrialSegmenter(segmenterOptions(recording, std::move(source), has_clutch)) {
  if (!recording.objects.empty()) objects(recording.objects);
}

void TrialSegmenter::clutch(bool pressed) {
  if (pressed && !pressed_) seg_ = Trial{};
  if (!pressed && pressed_) close();
  pressed_ = pressed;
}

void TrialSegmenter::goal(int index) { goal_ = index; }

void TrialSegmenter::objects(const std::vector<Eigen::Vector3d>& centres) {
  for (const auto& c : centres)
    if (!c.allFinite()) throw std::invalid_argument("an object position is not finite");
  objects_ = centres;
}

void TrialSegmenter::ee(double stamp, const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  if (!pressed_ || objects_.empty()) return;
  Trial& t = seg_;
  if (t.rows() == 0) {
    t.num_objects = static_cast<int>(objects_.size());
    t.has_orientation = true;
  } else if (static_cast<int>(objects_.size()) != t.num_objects) {
    throw std::invalid_argument(
        fmt::format("the object list changed from {} to {} within one clutch press", t.num_objects, objects_.size()));
  }
  if (!std::isfinite(stamp)) throw std::invalid_argument("the stamp is not finite");
  if (t.rows() && stamp <= t.t.back()) {
    if (stamp == t.t.back()) return;
    throw std::invalid_argument(fmt::format("stamp {:.6f} goes back in time (previous {:.6f})", stamp, t.t.back()));
  }
  if (!position.allFinite() || !orientation.coeffs().allFinite() || orientation.norm() < 1e-6)
    throw std::invalid_argument("the EE pose is not finite or its quaternion is zero");
  t.t.push_back(stamp);
  t.ee_position.push_back(position);
  t.ee_orientation.push_back(orientation.normalized());
  t.goal.push_back(-1);
  for (const auto& c : objects_) t.object_position.push_back(c);
}

std::vector<std::string> recordingStreams(const RecordingOptions& o) {
  const auto& tp = o.topics;
  std::vector<std::string> out;
  if (o.ee_frame.empty()) {
    out.push_back(tp.ee);
  } else {
    out.push_back(tp.tf);
    out.push_back(tp.tf_static);
  }
  if (o.objects.empty()) out.push_back(tp.objects);
  out.push_back(tp.clutch);
  out.push_back(tp.goal);
  return out;
}

void TrialSegmenter::transform(std::string_view parent, std::string_view child, const Pose& parent_T_child, double stamp,
                               bool is_static) {
  const auto bare = [](std::string_view f) { return f.empty() || f.front() != '/' ? f : f.substr(1); };
  parent = bare(parent);
  child = bare(child);
  const TfTree::Set r = tree_.set(parent, child, parent_T_child, stamp, is_static);
  if (r != TfTree::Set::Ok)
    throw std::invalid_argument(fmt::format("the transform {} -> {} is refused: {}", parent, child, toString(r)));
  if (o_.ee_frame.empty()) return;
  const auto l = tree_.lookup(o_.world_frame, o_.ee_frame);
  if (!l || l->stamp <= tf_stamp_ || l->stamp == 0.0) return;  // unknown yet, not newer, or all static
  tf_stamp_ = l->stamp;
  ee(l->stamp, l->target_T_source.position, l->target_T_source.orientation);
}

void TrialSegmenter::close() {
  Trial& t = seg_;
  if (t.rows() >= 2 && t.t.back() - t.t.front() >= o_.min_duration) {
    int label = goal_;
    std::string source = "goal topic " + o_.goal_stream;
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
    t.setMeta("source", o_.source);
    t.setMeta("goal_source", source);
    t.setMeta("trial_in_bag", std::to_string(out_.size()));
    const double t0 = t.t.front();
    for (auto& s : t.t) s -= t0;
    out_.push_back(std::move(t));
  }
  seg_ = Trial{};
}

std::vector<Trial> TrialSegmenter::finish() {
  if (pressed_) close();
  pressed_ = !o_.has_clutch;
  return std::move(out_);
}

}  // namespace intentguide
