#pragma once
// From a world-frame guidance force to the force commanded on the handle: confidence
// scaling, user gain, frame change, saturation, slew-rate limit, and a fault ramp to zero.
#include <Eigen/Geometry>

namespace intentguide::guidance {

enum class ForceFrame {
  Mapping,      ///< F_dev = R_drᵀ F_world: consistent with the clutch mapping's R_dr (default)
  EeThenFixed,  ///< thesis: F_ee = Rᵀ F_world (G' = R⁻¹G), then F_dev = R_ed F_ee
};

struct ShapingConfig {
  ForceFrame frame{ForceFrame::Mapping};
  Eigen::Matrix3d device_to_robot{Eigen::Matrix3d::Identity()};  ///< R_dr, same as the clutch mapping
  Eigen::Matrix3d ee_to_device{Eigen::Matrix3d::Identity()};     ///< R_ed, EeThenFixed only
  double gain{1.0};                                              ///< user gain (−), clamped to [0, max_gain]
  double max_gain{3.0};
  double max_force{12.0};         ///< N, device saturation (omega.7: 12 N)
  double slew_rate{1500.0};       ///< N/s, largest change of the command per second
  double fault_ramp_time{0.01};   ///< s, a fault brings the force to zero within this
  bool confidence_scaling{true};  ///< scale by (p_top − 1/N)/(1 − 1/N): an undecided prediction pushes gently
};

enum class ShapeStatus {
  Ok,
  Saturated,    ///< clamped to max_force
  SlewLimited,  ///< the change was limited by slew_rate
  Ramping,      ///< fault: ramping to zero
  Off,          ///< fault: force is zero
};

class ForceShaper {
 public:
  explicit ForceShaper(const ShapingConfig& c = {});
  void reset() noexcept { command_.setZero(); }
  /// One guidance period of `dt` s. `world_force` (N), `ee_rotation` (world ← EE),
  /// `top_probability` of the predicted goal among `num_objects`, `healthy` false on any
  /// fault (stale input, NaN, clutch released, old prediction). Returns the status; the
  /// command (N, device frame) is command(). Real-time safe: no allocation, no exceptions, no locks.
  ShapeStatus step(const Eigen::Vector3d& world_force, const Eigen::Quaterniond& ee_rotation, double top_probability,
                   int num_objects, bool healthy, double dt) noexcept;
  [[nodiscard]] const Eigen::Vector3d& command() const noexcept { return command_; }
  [[nodiscard]] const ShapingConfig& config() const noexcept { return config_; }
  void setGain(double g) noexcept;

 private:
  ShapingConfig config_;
  Eigen::Vector3d command_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d ramp_from_{Eigen::Vector3d::Zero()};
  bool faulted_{false};
};

/// (p − 1/N)/(1 − 1/N) clamped to [0, 1]; 1 for N = 1.
[[nodiscard]] double confidenceScale(double top_probability, int num_objects) noexcept;

}  // namespace intentguide::guidance
