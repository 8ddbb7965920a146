#include "intentguide/intent/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace intentguide::intent {

namespace {
// Already on the uniform grid resampleTrial would produce (t0 + i/rate)?
bool onGrid(const Trial& t, double rate) {
  if (t.rows() == 0) return false;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (std::abs(t.t[r] - (t.t.front() + static_cast<double>(r) / rate)) > 1e-9) return false;
  return true;
}
}  // namespace

TrialScore evaluateTrial(Predictor& predictor, const Trial& raw, const EvaluationConfig& config) {
  Trial resampled;
  if (!onGrid(raw, config.rate)) resampled = resampleTrial(raw, config.rate, config.resample);
  const Trial& trial = resampled.rows() > 0 ? resampled : raw;
  const int n = trial.num_objects;
  TrialScore score;
  score.source = raw.source;
  score.duration = trial.t.back() - trial.t.front();
  GoalEstimator estimator(config.estimate);
  double last_wrong = -1.0;  // time of the last wrong scored row
  bool any_scored = false;
  double change_at = -1.0, right_since = -1.0;  // the open goal change, and since when the prediction is right
  auto closeChange = [&] {
    if (change_at >= 0.0 && right_since >= 0.0) score.switch_latencies.push_back(right_since - change_at);
    change_at = right_since = -1.0;
  };
  const std::size_t first = static_cast<std::size_t>(std::max(config.window - 1, 0));  // the first scored row
  const bool split = trial.rows() > first + 1;                                         // into tenths of its time (kTimeSpans)
  replayTrial(predictor, trial, [&](std::size_t r, double* probs) {
    const int predicted = estimator.update(probs, n);
    if (r > 0 && trial.goal[r] >= 0 && trial.goal[r - 1] >= 0 && trial.goal[r] != trial.goal[r - 1]) {
      closeChange();
      ++score.goal_changes;
      change_at = trial.t[r];
    }
    if (change_at >= 0.0) {
      if (predicted != trial.goal[r])
        right_since = -1.0;
      else if (right_since < 0.0)
        right_since = trial.t[r];
    }
    if (static_cast<int>(r) < config.window - 1 || trial.goal[r] < 0) return;
    any_scored = true;
    ++score.scored_rows;
    const std::size_t span = split ? std::min(kTimeSpans - 1, (r - first) * kTimeSpans / (trial.rows() - first)) : 0;
    if (split) ++score.span_rows[span];
    if (predicted == trial.goal[r]) {
      ++score.correct_rows;
      if (split) ++score.span_correct[span];
    } else {
      last_wrong = trial.t[r];
    }
  });
  closeChange();
  score.switches = estimator.switches();
  score.tpr = score.scored_rows > 0 ? static_cast<double>(score.correct_rows) / score.scored_rows : 0.0;
  score.settled = any_scored && last_wrong < trial.t.back();
  const double first_scored = trial.t.front() + (config.window - 1) / config.rate;
  score.earliness =
      !score.settled ? score.duration : (last_wrong < 0 ? first_scored : last_wrong + 1.0 / config.rate) - trial.t.front();
  return score;
}

MethodScore evaluateMethod(Predictor& predictor, const std::vector<Trial>& trials, const EvaluationConfig& config) {
  std::vector<TrialScore> per_trial;
  per_trial.reserve(trials.size());
  for (const auto& t : trials) per_trial.push_back(evaluateTrial(predictor, t, config));
  return poolScores(predictor.name(), std::move(per_trial));
}

MethodScore poolScores(std::string method, std::vector<TrialScore> per_trial) {
  MethodScore m;
  m.method = std::move(method);
  long scored = 0, correct = 0;
  std::vector<double> latencies;
  for (const auto& s : per_trial) {
    scored += s.scored_rows;
    correct += s.correct_rows;
    m.tpr_mean += s.tpr;
    m.earliness_s += s.earliness;
    m.switches_per_trial += s.switches;
    m.goal_changes += s.goal_changes;
    m.goal_changes_followed += static_cast<int>(s.switch_latencies.size());
    latencies.insert(latencies.end(), s.switch_latencies.begin(), s.switch_latencies.end());
  }
  std::array<int, kTimeSpans> span_trials{};
  for (const auto& s : per_trial)
    for (std::size_t b = 0; b < kTimeSpans; ++b)
      if (s.span_rows[b] > 0) {
        m.tpr_by_span[b] += static_cast<double>(s.span_correct[b]) / s.span_rows[b];
        ++span_trials[b];
      }
  for (std::size_t b = 0; b < kTimeSpans; ++b)
    if (span_trials[b] > 0) m.tpr_by_span[b] /= span_trials[b];
  m.per_trial = std::move(per_trial);
  m.trials = static_cast<int>(m.per_trial.size());
  if (m.trials > 0) {
    m.tpr_mean /= m.trials;
    m.earliness_s /= m.trials;
    m.switches_per_trial /= m.trials;
  }
  if (!latencies.empty()) {
    std::nth_element(latencies.begin(), latencies.begin() + static_cast<std::ptrdiff_t>(latencies.size() / 2), latencies.end());
    m.switch_latency_median_s = latencies[latencies.size() / 2];
  }
  m.tpr_pooled = scored > 0 ? static_cast<double>(correct) / static_cast<double>(scored) : 0.0;
  return m;
}

Interval pairedBootstrap(const MethodScore& a, const MethodScore& b, int resamples, std::uint64_t seed) {
  const auto n = a.per_trial.size();
  if (b.per_trial.size() != n)
    throw std::invalid_argument("pairedBootstrap: " + a.method + " and " + b.method + " scored different trials");
  std::vector<double> ca(n), sa(n), cb(n), sb(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (a.per_trial[i].source != b.per_trial[i].source)
      throw std::invalid_argument("pairedBootstrap: trial " + std::to_string(i) + " is " + a.per_trial[i].source + " for " +
                                  a.method + ", " + b.per_trial[i].source + " for " + b.method);
    ca[i] = a.per_trial[i].correct_rows, sa[i] = a.per_trial[i].scored_rows;
    cb[i] = b.per_trial[i].correct_rows, sb[i] = b.per_trial[i].scored_rows;
  }
  return bootstrapInterval(
      n, [&](const std::vector<int>& k) { return pooledRatio(k, ca, sa) - pooledRatio(k, cb, sb); }, resamples, seed);
}

}  // namespace intentguide::intent
