#pragma once
// One interface for every intent method (the LSTM and the baselines): fed one sample at a
// time at the model rate, causally, it returns a probability per object.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

namespace intentguide::intent {

/// One synchronised sample at the model rate (100 Hz by default).
struct Sample {
  double t{0.0};                                                ///< s
  Eigen::Vector3d ee{Eigen::Vector3d::Zero()};                  ///< EE position, world (m)
  Eigen::Quaterniond rotation{Eigen::Quaterniond::Identity()};  ///< EE orientation (if has_rotation)
  bool has_rotation{false};
  const Eigen::Vector3d* objects{nullptr};  ///< `count` object centres, world (m)
  int count{0};
};

class Predictor {
 public:
  virtual ~Predictor() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  /// Starts a new trial with `num_objects` objects (allocation happens here, not in update).
  virtual void reset(int num_objects) = 0;
  /// Consumes one sample and writes `count` probabilities (sum 1) to `probs`. Returns false
  /// while the method has too little history (probs then uniform) or on invalid input.
  /// Real-time safe: no allocation, no exceptions, no locks.
  virtual bool update(const Sample& sample, double* probs) noexcept = 0;
};

/// Nearest object: p ∝ exp(−d_k / scale).
struct NearestConfig {
  double scale{0.05};  ///< m
};
/// Fastest relative closing speed r_k = (−ḋ_k)/d_k, low-pass filtered: p ∝ exp(r_k / scale).
struct ClosingConfig {
  double rate{100.0};  ///< Hz of the samples
  double tau{0.15};    ///< s, smoothing of r_k
  double scale{0.3};   ///< 1/s
};
/// MaxEnt goal inference (Dragan & Srinivasa 2013; Javdani et al. 2015) with path-length
/// cost and straight-line value V_g(x) = |g − x|: P(g | ξ_S→U) ∝ exp(β(−C(ξ) − V_g(U) + V_g(S))).
/// C(ξ) is common to all goals and cancels in the normalisation.
struct BayesConfig {
  double beta{25.0};  ///< rationality (1/m)
};
/// HMM over the goal: stay with probability exp(−λ dt), else switch uniformly; observation
/// log-likelihood κ_v·cos(heading→k)·min(1, speed/v_ref) + κ_a·cos(EE axis→k) − d_k/σ_d.
struct HmmConfig {
  double rate{100.0};        ///< Hz
  double lambda{0.5};        ///< 1/s, switching rate
  double kappa_v{3.0};       ///< heading concentration
  double v_ref{0.05};        ///< m/s, speed at which the heading counts fully
  double kappa_a{1.0};       ///< EE-axis concentration (0 when there is no orientation)
  double sigma_d{0.5};       ///< m
  double heading_tau{0.08};  ///< s, velocity smoothing
};

[[nodiscard]] std::unique_ptr<Predictor> makeNearest(const NearestConfig& c = {});
[[nodiscard]] std::unique_ptr<Predictor> makeClosing(const ClosingConfig& c = {});
[[nodiscard]] std::unique_ptr<Predictor> makeBayes(const BayesConfig& c = {});
[[nodiscard]] std::unique_ptr<Predictor> makeHmm(const HmmConfig& c = {});

/// Turns scores into the reported estimate: top probability capped at `cap` (the rest
/// rescaled), and a predicted goal that only changes when another object beats the current
/// one by `hysteresis`. Counts switches.
struct GoalEstimateConfig {
  double cap{0.99};
  double hysteresis{0.0};
};
class GoalEstimator {
 public:
  explicit GoalEstimator(const GoalEstimateConfig& c = {}) : config_(c) {}
  void reset() noexcept {
    goal_ = -1;
    switches_ = 0;
  }
  /// Caps `probs` in place (count values) and returns the predicted goal.
  /// Real-time safe: no allocation, no exceptions, no locks.
  int update(double* probs, int count) noexcept;
  [[nodiscard]] int goal() const noexcept { return goal_; }
  [[nodiscard]] int switches() const noexcept { return switches_; }

 private:
  GoalEstimateConfig config_;
  int goal_{-1};
  int switches_{0};
};

}  // namespace intentguide::intent
