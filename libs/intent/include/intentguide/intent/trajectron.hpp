#pragma once
// A Robot Trajectron-style baseline (Song, Li, Aertbeliën & Detry, "Robot Trajectron:
// Trajectory Prediction-based Shared Control for Robot Manipulation", ICRA 2024): a learned
// model of where the hand's motion is going, from its recent history alone, read as a
// distribution over the goals. As in their code (Robot-Trajectron, RT_ws):
//  - the input is the hand's last states 0.1 s apart, each position (relative to the current
//    one), velocity and acceleration by finite differences of those positions, standardised
//    with their constants (scale 15, std 3 / 2 / 1: 0.2 m, 0.133 m/s, 0.067 m/s²), through
//    an LSTM history encoder of 32 units; nothing about the objects goes in;
//  - the output is a Gaussian mixture over where the hand will be when the motion ends
//    (their rollout runs until the hand reaches the table, up to 10 s);
//  - a goal's score is the predicted density around it (their ±8 cm box with inverse-distance
//    weights; here a Gaussian window of σ `goal_window`, which integrates in closed form),
//    normalised over the goals.
// What differs: their CVAE (25 discrete latents, a GRU decoder of velocities integrated to
// positions) is a mixture density network here (the mixture's components play the latents'
// part) that predicts the endpoint directly; trained by `training::trainTrajectron` on trial
// files, where the endpoint is the hand's position at the end of each labelled reach.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "intentguide/core/rng.hpp"
#include "intentguide/intent/network.hpp"
#include "intentguide/intent/predictor.hpp"

namespace intentguide {
struct Trial;
}

namespace intentguide::intent {

/// Shapes and constants shared by the trainer and the predictor.
struct TrajectronConfig {
  double dt{0.1};                         ///< s between history states (theirs: 10 Hz)
  int history{8};                         ///< states per input, oldest first (theirs: 10 poses, first two dropped)
  int components{5};                      ///< Gaussians of the endpoint mixture
  double position_scale{0.2};             ///< m: relative positions are divided by it
  double velocity_scale{2.0 / 15.0};      ///< m/s
  double acceleration_scale{1.0 / 15.0};  ///< m/s²
  double endpoint_scale{0.2};             ///< m: the endpoint displacement is predicted in these units
  double goal_window{0.04};               ///< m, σ of the window around each goal
  double min_history{0.3};                ///< s of history before the first prediction (theirs: 4 poses)
};

/// Features per history state: relative position (3), velocity (3), acceleration (3).
inline constexpr int kTrajectronStateFeatures = 9;
/// Per mixture component in the network's output: logit, mean (3), log σ (3), standardised units.
inline constexpr int kTrajectronComponentOutputs = 7;

/// The trained model: `network` maps [history][9] to [components·7].
struct TrajectronModel {
  std::shared_ptr<const Network> network;
  TrajectronConfig config{};
  std::vector<std::pair<std::string, std::string>> provenance;  ///< e.g. data, seed, epochs, val_loss
};

/// std::invalid_argument unless the network is [history][9] → [components·7] and the constants in range.
void checkTrajectron(const TrajectronModel& model);

/// History positions needed per input: config.history + 2 (two for the derivatives), oldest first.
[[nodiscard]] inline int trajectronPositions(const TrajectronConfig& c) noexcept { return c.history + 2; }

/// The network input ([history][9], oldest first) from `trajectronPositions(c)` world positions
/// (m) `c.dt` apart, oldest first, the last the current one. Real-time safe.
void trajectronFeatures(const Eigen::Vector3d* positions, const TrajectronConfig& c, float* out) noexcept;

/// Log-density (standardised units, up to a constant shared by every goal) of each of `count`
/// goals (world, m) under the endpoint mixture `head` ([components·7], the network's output)
/// around the current position `current`, each widened by the goal window. Real-time safe.
void trajectronGoalLogDensity(const float* head, const TrajectronConfig& c, const Eigen::Vector3d& current,
                              const Eigen::Vector3d* goals, int count, double* out) noexcept;

/// log σ of a component is clamped to this range (standardised units) in training and inference.
inline constexpr float kTrajectronLogSigmaMin = -6.0f, kTrajectronLogSigmaMax = 3.0f;

/// Training examples of one trial (any rate; positions read by holding the last row at or
/// before each history time): from `c.min_history` s on, every `stride_s` s, at rows whose goal
/// is labelled, the input ([history][9]) appended to `x` and the target — where the hand is at
/// the last row of that goal's run, relative to now, in endpoint_scale units (3) — to `y`.
/// Earlier history than the trial's first row is its first position (a hand at rest).
void trajectronExamples(const Trial& trial, const TrajectronConfig& c, double stride_s, std::vector<float>& x,
                        std::vector<float>& y);

/// A model of the trained shape (LSTM 32 → Dense 64, relu → Dense components·7) with uniform
/// random weights from `rng` (benchmarks and tests; not a trained model).
[[nodiscard]] TrajectronModel randomTrajectron(Rng& rng, const TrajectronConfig& config = {});

/// The predictor (name "trajectron"); std::invalid_argument for a network of the wrong shape.
/// Ready from `min_history` s on; position only (the orientation is not read).
[[nodiscard]] std::unique_ptr<Predictor> makeTrajectron(const TrajectronModel& model, int max_objects = 16);

}  // namespace intentguide::intent
