#pragma once
// Per-object intent features (thesis §4.1), computed sample by sample at the model rate:
//   distance  d_k = |object_k − EE|                                   (m)
//   direction a_k = angle(axis, object_k − EE)                        (rad, in [0, π])
// where axis = the EE z axis (FeatureMode::EeAxis) or, for position-only input, the motion
// heading: the EE velocity low-pass filtered with time constant `heading_tau`, held while
// the hand is slower than `still_speed` (FeatureMode::Heading). Both are defined at zero
// distance (angle 0), never NaN.
#include <Eigen/Geometry>
#include <vector>

namespace intentguide::features {

enum class FeatureMode { EeAxis, Heading };
[[nodiscard]] const char* toString(FeatureMode m) noexcept;
/// "ee_axis" or "heading"; throws std::invalid_argument otherwise.
[[nodiscard]] FeatureMode featureModeFromString(const std::string& s);

inline constexpr int kFeaturesPerObject = 2;  ///< distance, direction angle

struct FeatureConfig {
  FeatureMode mode{FeatureMode::EeAxis};
  double rate{100.0};        ///< Hz, samples fed to update()
  double heading_tau{0.08};  ///< s, velocity low-pass time constant (heading mode)
  double still_speed{0.01};  ///< m/s, below this the heading is held
};

/// Streaming feature computer for up to `max_objects` objects.
class FeatureExtractor {
 public:
  FeatureExtractor(const FeatureConfig& config, int max_objects);

  /// Forgets the motion history (start of a trial).
  void reset() noexcept;

  /// One sample. `objects`: `count` positions; `ee_rotation` is ignored in heading mode.
  /// Writes count × 2 values [d_0, a_0, d_1, a_1, ...] into `out`. Returns false (and writes
  /// nothing) when count exceeds max_objects or any input is not finite.
  /// Real-time safe: no allocation, no exceptions, no locks.
  bool update(const Eigen::Vector3d& ee_position, const Eigen::Quaterniond& ee_rotation, const Eigen::Vector3d* objects,
              int count, float* out) noexcept;

  /// The axis used at the last update (unit, or zero before any motion in heading mode).
  [[nodiscard]] const Eigen::Vector3d& axis() const noexcept { return axis_; }
  [[nodiscard]] const FeatureConfig& config() const noexcept { return config_; }
  [[nodiscard]] int maxObjects() const noexcept { return max_objects_; }

 private:
  FeatureConfig config_;
  int max_objects_;
  bool has_last_{false};
  Eigen::Vector3d last_position_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d axis_{Eigen::Vector3d::Zero()};
};

/// A fixed-capacity ring of the last `window` feature frames of up to `max_objects` objects,
/// read out as model input [object][time][feature] (oldest first), optionally normalised.
class WindowBuffer {
 public:
  WindowBuffer(int window, int max_objects);
  void clear() noexcept;
  /// Appends one frame of `count` objects (count × 2 floats). Real-time safe: no allocation,
  /// no exceptions, no locks. A change of `count` clears the history first.
  void push(const float* frame, int count) noexcept;
  [[nodiscard]] bool full() const noexcept { return size_ == window_; }
  [[nodiscard]] int size() const noexcept { return size_; }
  [[nodiscard]] int window() const noexcept { return window_; }
  [[nodiscard]] int count() const noexcept { return count_; }
  /// Copies the window into `out` ([count][window][2]); features are mapped (x − mean)/std
  /// with per-feature `mean`/`stddev` (2 values each; null = raw). Requires full().
  /// Real-time safe: no allocation, no exceptions, no locks.
  void read(float* out, const float* mean = nullptr, const float* stddev = nullptr) const noexcept;

 private:
  int window_, max_objects_;
  int head_{0}, size_{0}, count_{0};
  std::vector<float> ring_;  // [window][max_objects][2]
};

}  // namespace intentguide::features
