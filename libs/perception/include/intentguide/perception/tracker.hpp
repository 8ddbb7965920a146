#pragma once
// Frame-to-frame object tracking: stable ids across frames while the arm moves through the
// view and clusters come and go. Gated nearest-neighbour association on centroids (greedy,
// closest pairs first), a confirmation count before a new object is published, a hold time
// before a lost one is dropped, and exponential smoothing of the position. PCL-free.
#include <vector>

#include "intentguide/core/scene.hpp"
#include "intentguide/perception/tabletop.hpp"

namespace intentguide::perception {

struct TrackerConfig {
  double gate{0.05};      ///< m: a detection farther than this from a track starts a new one
  int confirm_frames{3};  ///< consecutive frames a new object must be seen before it is published
  double hold_time{0.5};  ///< s: a confirmed object unseen this long is dropped
  double smoothing{0.5};  ///< weight of the new measurement in the position (1: no smoothing)
};

struct Track {
  int id{0};
  Eigen::Vector3d center{Eigen::Vector3d::Zero()};  ///< smoothed box centre, world frame (m)
  Eigen::Vector3d size{Eigen::Vector3d::Zero()};    ///< world-axis-aligned extents of the last box (m)
  int hits{0};                                      ///< consecutive frames seen (counts up to confirmation)
  double last_seen{0.0};                            ///< s
  bool confirmed{false};
};

class ObjectTracker {
 public:
  explicit ObjectTracker(const TrackerConfig& config = {});

  /// Associates one frame's detections (world frame, stamp in s) and returns the confirmed
  /// objects with stable ids, stamped. Stamps must not go backwards (InputError if they do).
  const Scene& update(double stamp, const std::vector<DetectedObject>& detections);

  [[nodiscard]] const std::vector<Track>& tracks() const noexcept { return tracks_; }
  [[nodiscard]] const Scene& scene() const noexcept { return scene_; }

 private:
  TrackerConfig config_;
  std::vector<Track> tracks_;
  Scene scene_;
  int next_id_{0};
  double last_stamp_{-1e300};
};

}  // namespace intentguide::perception
