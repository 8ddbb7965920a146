#include "intentguide/perception/tracker.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <tuple>

#include "intentguide/core/error.hpp"

namespace intentguide::perception {

ObjectTracker::ObjectTracker(const TrackerConfig& config) : config_(config) {}

const Scene& ObjectTracker::update(double stamp, const std::vector<DetectedObject>& detections) {
  if (stamp < last_stamp_)
    throw InputError("tracker", 0, "stamp", fmt::format("stamp {} is before the previous frame's {}", stamp, last_stamp_));
  last_stamp_ = stamp;

  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;  // distance, track, detection
  for (std::size_t t = 0; t < tracks_.size(); ++t)
    for (std::size_t d = 0; d < detections.size(); ++d) {
      const double dist = (tracks_[t].center - detections[d].center).norm();
      if (dist <= config_.gate) pairs.emplace_back(dist, t, d);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> track_used(tracks_.size(), false), det_used(detections.size(), false);
  auto aligned = [](const DetectedObject& o) -> Eigen::Vector3d { return o.rotation.cwiseAbs() * o.size; };
  for (const auto& [dist, t, d] : pairs) {
    if (track_used[t] || det_used[d]) continue;
    track_used[t] = det_used[d] = true;
    Track& tr = tracks_[t];
    tr.center = (1.0 - config_.smoothing) * tr.center + config_.smoothing * detections[d].center;
    tr.size = aligned(detections[d]);
    tr.hits = std::min(tr.hits + 1, config_.confirm_frames);
    tr.last_seen = stamp;
    tr.confirmed = tr.confirmed || tr.hits >= config_.confirm_frames;
  }
  // Unconfirmed tracks must be seen every frame; confirmed ones survive the hold time.
  std::vector<Track> kept;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    Track& tr = tracks_[t];
    if (!track_used[t]) {
      if (!tr.confirmed || stamp - tr.last_seen > config_.hold_time) continue;
    }
    kept.push_back(tr);
  }
  for (std::size_t d = 0; d < detections.size(); ++d) {
    if (det_used[d]) continue;
    Track tr;
    tr.id = next_id_++;
    tr.center = detections[d].center;
    tr.size = aligned(detections[d]);
    tr.hits = 1;
    tr.last_seen = stamp;
    tr.confirmed = config_.confirm_frames <= 1;
    kept.push_back(tr);
  }
  tracks_ = std::move(kept);
  std::sort(tracks_.begin(), tracks_.end(), [](const Track& a, const Track& b) { return a.id < b.id; });

  scene_.stamp = stamp;
  scene_.objects.clear();
  for (const auto& tr : tracks_) {
    if (!tr.confirmed) continue;
    Object o;
    o.id = tr.id;
    o.name = fmt::format("object_{}", tr.id);
    o.shape = Shape::Box;
    o.size = tr.size;
    o.center = tr.center;
    scene_.objects.push_back(o);
  }
  return scene_;
}

}  // namespace intentguide::perception
