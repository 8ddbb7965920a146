#pragma once
// The shared-control core, stepped single-threaded and deterministically (simulation and
// tests): prediction at the model rate from the latest EE pose and objects, the goal
// estimate, the attractive force toward the predicted goal, and the force shaper with its
// safety rules. The threaded runtime runs the same two halves on two threads.
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "intentguide/guidance/force_shaper.hpp"
#include "intentguide/guidance/potentials.hpp"
#include "intentguide/intent/predictor.hpp"

namespace intentguide::runtime {

struct SharedControlConfig {
  double prediction_period{0.01};   ///< s (thesis: 0.06)
  double ee_timeout{0.05};          ///< s without a new EE pose → fault
  double prediction_timeout{0.05};  ///< s without a new prediction → fault
  intent::GoalEstimateConfig estimate{0.99, 0.05};
  guidance::PotentialConfig potential{};
  guidance::RepulsionConfig repulsion{};
  guidance::ShapingConfig shaping{};
};

/// Why the force is what it is (counted per cause).
enum class Fault { None, StaleEe, StalePrediction, InvalidInput, ClutchReleased, NoObjects };
[[nodiscard]] const char* toString(Fault f) noexcept;

struct ControlOutput {
  Eigen::Vector3d force{Eigen::Vector3d::Zero()};  ///< N, device frame
  int goal{-1};                                    ///< predicted goal
  double confidence{0.0};                          ///< its probability
  Fault fault{Fault::None};
};

class SharedControl {
 public:
  /// `predictor` is owned; sized for up to `max_objects`.
  SharedControl(std::unique_ptr<intent::Predictor> predictor, const SharedControlConfig& config, int max_objects);

  /// Starts a trial with `num_objects` objects.
  void reset(int num_objects);

  /// Records the newest EE pose (world) with its stamp (s).
  void setEePose(double stamp, const Eigen::Vector3d& position, const Eigen::Quaterniond& rotation) noexcept;

  /// One guidance period at time t (s): runs the prediction when due, then the force.
  /// `objects`: num_objects centres (world). Real-time safe after reset(): no allocation,
  /// no exceptions, no locks (given a real-time-safe predictor).
  const ControlOutput& step(double t, double dt, const Eigen::Vector3d* objects, int count, bool clutch) noexcept;

  [[nodiscard]] const std::vector<double>& probabilities() const noexcept { return probs_; }
  [[nodiscard]] long faultCount(Fault f) const noexcept { return fault_counts_[static_cast<int>(f)]; }
  [[nodiscard]] const SharedControlConfig& config() const noexcept { return config_; }

 private:
  std::unique_ptr<intent::Predictor> predictor_;
  SharedControlConfig config_;
  int max_objects_;
  int n_{0};
  intent::GoalEstimator estimator_;
  guidance::ForceShaper shaper_;
  std::vector<double> probs_, scratch_;
  double ee_stamp_{-1e9}, last_prediction_{-1e9}, next_prediction_{0.0};
  Eigen::Vector3d ee_p_{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond ee_q_{Eigen::Quaterniond::Identity()};
  ControlOutput out_;
  long fault_counts_[6]{};
};

}  // namespace intentguide::runtime
