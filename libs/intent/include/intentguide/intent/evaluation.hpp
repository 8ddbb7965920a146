#pragma once
// Causal evaluation of a predictor on trial files (issue: intent recognition, "Evaluation").
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "intentguide/core/statistics.hpp"
#include "intentguide/core/trial.hpp"
#include "intentguide/intent/predictor.hpp"

namespace intentguide::intent {

struct EvaluationConfig {
  double rate{100.0};                                 ///< trials are resampled to this rate first
  int window{40};                                     ///< rows are scored from the first full window on (sample window−1)
  GoalEstimateConfig estimate{kRuntimeGoalEstimate};  ///< the runtime's settings, so scores are what guidance sees
  Resample resample{Resample::Linear};                ///< how (Hold: causal, as the runtime reads a slower sensor)
};

/// Spans over which the TPR over normalised time is reported: each trial's time from its first
/// scored row to its end, in tenths.
inline constexpr std::size_t kTimeSpans = 10;

struct TrialScore {
  std::string source;
  int scored_rows{0};  ///< rows from the first full window on with a known goal
  int correct_rows{0};
  double tpr{0.0};                       ///< correct / scored
  double earliness{0.0};                 ///< s from trial start until right and staying right (duration if never)
  bool settled{false};                   ///< right at the end of the trial
  int switches{0};                       ///< changes of the predicted goal
  double duration{0.0};                  ///< s
  int goal_changes{0};                   ///< changes of the labelled goal within the trial (the operator changed their mind)
  std::vector<double> switch_latencies;  ///< s from each followed goal change until the prediction is right and stays right
  /// Rows scored in each tenth of the trial's time from its first scored row on (row r of R,
  /// first scored f: tenth ⌊(r − f)·10 / (R − f)⌋); all 0 for a trial of R ≤ f + 1.
  std::array<int, kTimeSpans> span_rows{};
  std::array<int, kTimeSpans> span_correct{};  ///< of those, the rows predicted right
};

struct MethodScore {
  std::string method;
  int trials{0};
  double tpr_pooled{0.0};   ///< Σ correct / Σ scored
  double tpr_mean{0.0};     ///< mean of per-trial TPR
  double earliness_s{0.0};  ///< mean
  double switches_per_trial{0.0};
  int goal_changes{0};                  ///< over all trials
  int goal_changes_followed{0};         ///< the prediction reached the new goal before the next change or the end
  double switch_latency_median_s{0.0};  ///< median over the followed changes (0 when none)
  /// TPR over normalised time: per tenth of each trial's time from its first scored row, the
  /// share of right rows averaged over the trials with rows there (trials of any length weigh
  /// the same); where a method is right early or only once the hand is near.
  std::array<double, kTimeSpans> tpr_by_span{};
  std::vector<TrialScore> per_trial;
};

/// Runs `predictor` causally over `trial` as it is (no resampling), from reset(): after each
/// row, `visit(row, probs)` with the row's probabilities (num_objects values).
template <class Visit>
void replayTrial(Predictor& predictor, const Trial& trial, Visit&& visit) {
  const int n = trial.num_objects;
  predictor.reset(n);
  std::vector<double> probs(static_cast<std::size_t>(n));
  std::vector<Eigen::Vector3d> objects(static_cast<std::size_t>(n));
  for (std::size_t r = 0; r < trial.rows(); ++r) {
    for (int k = 0; k < n; ++k) objects[static_cast<std::size_t>(k)] = trial.object(r, k);
    Sample s;
    s.t = trial.t[r];
    s.ee = trial.ee_position[r];
    s.has_rotation = trial.has_orientation;
    if (trial.has_orientation) s.rotation = trial.ee_orientation[r];
    s.objects = objects.data();
    s.count = n;
    predictor.update(s, probs.data());
    visit(r, probs.data());
  }
}

/// Runs `predictor` causally over `trial` (resampled to config.rate).
[[nodiscard]] TrialScore evaluateTrial(Predictor& predictor, const Trial& trial, const EvaluationConfig& config = {});
/// Runs it over every trial and pools the scores.
[[nodiscard]] MethodScore evaluateMethod(Predictor& predictor, const std::vector<Trial>& trials,
                                         const EvaluationConfig& config = {});
/// Pools per-trial scores as evaluateMethod does (for trials scored by different predictors of
/// one method, e.g. one LSTM model for trials with orientation, another without).
[[nodiscard]] MethodScore poolScores(std::string method, std::vector<TrialScore> per_trial);

/// Pooled TPR of `a` minus `b`'s (fractions) with its 95 % interval, from a paired bootstrap
/// over trials (core/statistics.hpp): `a` and `b` scored the same trials (per_trial in the same
/// order, same sources); each draw pools both methods' rows on the same trials drawn with
/// replacement. Throws std::invalid_argument if the trials differ.
[[nodiscard]] Interval pairedBootstrap(const MethodScore& a, const MethodScore& b, int resamples = 2000, std::uint64_t seed = 1);

}  // namespace intentguide::intent
