#pragma once
// The shared-control core, stepped single-threaded and deterministically (simulation and
// tests): prediction at the model rate from the latest EE pose and objects, the goal
// estimate, the attractive force toward the likely goals (blend_goals), and the force shaper
// with its safety rules. The threaded runtime runs the same two halves on two threads.
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "intentguide/core/scene.hpp"
#include "intentguide/guidance/force_shaper.hpp"
#include "intentguide/guidance/harmonic.hpp"
#include "intentguide/guidance/potentials.hpp"
#include "intentguide/intent/predictor.hpp"

namespace intentguide::runtime {

/// How the attractive force finds its way: straight toward the goal (the configured
/// potential's gradient), or along a harmonic field that bends around the other objects and
/// has no local minima (direction from the field, magnitude from the potential law).
enum class Field { Potential, Harmonic };
[[nodiscard]] const char* toString(Field f) noexcept;

struct SharedControlConfig {
  /// m, in the EE frame (`tool0`, z out of the flange): the point of the tool the operator
  /// steers (a gripper's fingertips: 0, 0, ~0.15). The predictor, the goal's pull and the
  /// agreement gating read this point, EE position + R·tcp; the arm is still commanded at tool0.
  Eigen::Vector3d tcp{Eigen::Vector3d::Zero()};
  double prediction_period{0.01};   ///< s (thesis: 0.06)
  double ee_timeout{0.05};          ///< s without a new EE pose → fault
  double prediction_timeout{0.05};  ///< s without a new prediction → fault
  intent::GoalEstimateConfig estimate{intent::kRuntimeGoalEstimate};
  guidance::PotentialConfig potential{};
  guidance::RepulsionConfig repulsion{};
  guidance::ShapingConfig shaping{};
  Field field{Field::Potential};
  guidance::HarmonicConfig harmonic{};  ///< grid for Field::Harmonic
  /// Agreement gating: the pull is scaled by how far the operator's own motion heads to the
  /// goal, g = clamp((cos θ − agreement_cos)/(1 − agreement_cos), 0, 1), θ between the
  /// low-pass EE velocity (agreement_tau) and the direction to the goal (each goal's own with
  /// blend_goals). An operator going elsewhere is not pulled toward an early wrong guess, so
  /// the guidance cannot steer the motion that the predictor then reads as evidence.
  bool agreement_gating{true};
  double agreement_cos{0.75};  ///< cos θ at and below which the pull is zero (0.75: 41°)
  double agreement_tau{0.1};   ///< s, velocity low-pass
  /// m/s: a hand slower than this is pulled as without gating. 0 (the default): always gated,
  /// a hand that stands (it heads nowhere) is not pulled, so a force cannot start a resting
  /// operator toward a guess. `experiment guidance-families` (seeds 1–4 × 60 trials per suite),
  /// an operator who yields to the force: TPR with − without guidance averaged over the 12
  /// suites −0.26 points at 0.02 (below 0 beyond the 95 % interval on hesitant/mixed,
  /// teleop/static4, teleop/mixed and joystick/mixed, −0.4 to −0.7) → −0.07 (every interval
  /// holds 0 or lies above it); `experiment completion-time --trials 40` over 18 seeds: the
  /// reach's time change −11.1 / −24.2 % → −10.9 / −23.5 % (expert / novice), the TPR change at
  /// equal progress +0.01 / +0.08 → −0.02 / +0.00, inside the intervals.
  double agreement_speed{0.0};
  /// Pull toward every object at once, each object's force (its attraction, the others'
  /// repulsion) weighted by its probability and gated by its own agreement (above), instead of
  /// toward the predicted goal alone (policy blending over goals): F = Σ_k p_k·g_k·F_k / Σ_k p_k.
  /// Two likely goals then pull along what they share, and one the operator is not heading to
  /// not at all, so an early wrong guess is not pushed into the motion the predictor reads.
  /// `experiment completion-time --trials 40`, seeds 3, 11, 12, 21, 22, 23: online TPR at equal
  /// progress with − without the force, expert −0.6 → −0.3 points, novice −0.2 → +0.2, the
  /// time gains the same (−14.3 %, −26.2 → −27.2 %). false: the predicted goal's pull alone.
  bool blend_goals{true};
};

/// One harmonic field per object of a scene (object k as the goal, the others as obstacles).
using HarmonicFields = std::vector<guidance::HarmonicField>;
/// Solves them (allocates; about 0.1-1 s per object: at scene set-up, not on the loop).
[[nodiscard]] std::shared_ptr<const HarmonicFields> solveHarmonicFields(const guidance::HarmonicConfig& grid,
                                                                        const std::vector<Object>& objects);

inline constexpr int kMaxObjects = 16;  ///< objects per scene the runtime is sized for

/// Everything the loops read from the outside world, as one copyable value.
struct InputSnapshot {
  double ee_stamp{-1e9};                                 ///< s
  Eigen::Vector3d ee_position{Eigen::Vector3d::Zero()};  ///< world (m)
  Eigen::Quaterniond ee_rotation{Eigen::Quaterniond::Identity()};
  int count{0};
  Eigen::Vector3d objects[kMaxObjects];  ///< centres, world (m)
  bool clutch{false};
};

/// What the prediction loop hands to the guidance loop.
struct PredictionResult {
  double stamp{-1e9};  ///< s, when it was computed
  int generation{0};   ///< which restart of the prediction it belongs to (session::Session)
  int goal{-1};
  int count{0};
  double probabilities[kMaxObjects]{};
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

/// The prediction half: predictor and goal estimate. Runs at the prediction rate.
class PredictionStage {
 public:
  PredictionStage(std::unique_ptr<intent::Predictor> predictor, const intent::GoalEstimateConfig& estimate);
  void reset(int num_objects);
  /// Returns true and fills `out` when the predictor produced a prediction.
  /// Real-time safe after reset() (given a real-time-safe predictor).
  bool predict(double t, const InputSnapshot& in, PredictionResult& out) noexcept;

 private:
  std::unique_ptr<intent::Predictor> predictor_;
  intent::GoalEstimator estimator_;
  int n_{0};
  double scratch_[kMaxObjects]{};
};

/// The guidance half: fault checks, attractive/repulsive force, shaping. Runs at the device rate.
class GuidanceStage {
 public:
  explicit GuidanceStage(const SharedControlConfig& config);
  void reset();
  /// Real-time safe: no allocation, no exceptions, no locks.
  const ControlOutput& guide(double t, double dt, const InputSnapshot& in, const PredictionResult& prediction) noexcept;
  [[nodiscard]] long faultCount(Fault f) const noexcept { return fault_counts_[static_cast<int>(f)]; }
  /// Fields for Field::Harmonic; without them (or for another object count) the force
  /// falls back to the straight potential.
  void setFields(std::shared_ptr<const HarmonicFields> fields) noexcept { fields_ = std::move(fields); }

 private:
  /// World force (N) toward object `goal`: its attraction plus the other objects' repulsion.
  [[nodiscard]] Eigen::Vector3d goalForce(const InputSnapshot& in, int goal) const noexcept;
  /// Agreement gating's factor in [0, 1] for a goal this far from the EE (world, m).
  [[nodiscard]] double agreement(const Eigen::Vector3d& to_goal) const noexcept;
  SharedControlConfig config_;
  std::shared_ptr<const HarmonicFields> fields_;
  guidance::ForceShaper shaper_;
  ControlOutput out_;
  long fault_counts_[6]{};
  Eigen::Vector3d last_ee_{Eigen::Vector3d::Zero()}, velocity_{Eigen::Vector3d::Zero()};
  bool has_last_{false};
};

/// Both halves stepped in one thread, deterministically (simulation, tests).
class SharedControl {
 public:
  /// `predictor` is owned; sized for up to `max_objects`.
  SharedControl(std::unique_ptr<intent::Predictor> predictor, const SharedControlConfig& config, int max_objects);

  /// Starts a trial with `num_objects` objects.
  void reset(int num_objects);
  /// A new scene mid-run (objects appeared or vanished): restarts the prediction for
  /// `num_objects` objects but keeps the force shaper and the EE pose, so the force ramps
  /// (stale prediction) instead of jumping. Allocation-free.
  void restartPrediction(int num_objects);

  /// With Field::Harmonic, solves one field per object of `objects` (allocates; about
  /// 0.1-1 s per object, so call it when a scene is set up, not on the loop). Otherwise a no-op.
  void setScene(const std::vector<Object>& objects);

  /// Records the newest EE pose (world, tool0) with its stamp (s); the loops read its `tcp` point.
  void setEePose(double stamp, const Eigen::Vector3d& position, const Eigen::Quaterniond& rotation) noexcept;

  /// One guidance period at time t (s): runs the prediction when due, then the force.
  /// `objects`: num_objects centres (world). Real-time safe after reset(): no allocation,
  /// no exceptions, no locks (given a real-time-safe predictor).
  const ControlOutput& step(double t, double dt, const Eigen::Vector3d* objects, int count, bool clutch) noexcept;

  [[nodiscard]] const PredictionResult& prediction() const noexcept { return prediction_; }
  [[nodiscard]] long faultCount(Fault f) const noexcept { return guidance_.faultCount(f); }
  [[nodiscard]] const SharedControlConfig& config() const noexcept { return config_; }

 private:
  SharedControlConfig config_;
  int max_objects_;
  PredictionStage prediction_stage_;
  GuidanceStage guidance_;
  InputSnapshot input_;
  PredictionResult prediction_;
  double next_prediction_{0.0};
};

}  // namespace intentguide::runtime
