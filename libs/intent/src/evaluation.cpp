#include "intentguide/intent/evaluation.hpp"

#include <stdexcept>

namespace intentguide::intent {

TrialScore evaluateTrial(Predictor& predictor, const Trial& raw, const EvaluationConfig& config) {
  const Trial trial = resampleTrial(raw, config.rate);
  const int n = trial.num_objects;
  TrialScore score;
  score.source = raw.source;
  score.duration = trial.t.back() - trial.t.front();
  predictor.reset(n);
  GoalEstimator estimator(config.estimate);
  std::vector<double> probs(static_cast<std::size_t>(n));
  std::vector<Eigen::Vector3d> objects(static_cast<std::size_t>(n));
  double last_wrong = -1.0;  // time of the last wrong scored row
  bool any_scored = false;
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
    const int predicted = estimator.update(probs.data(), n);
    if (static_cast<int>(r) < config.window - 1 || trial.goal[r] < 0) continue;
    any_scored = true;
    ++score.scored_rows;
    if (predicted == trial.goal[r]) {
      ++score.correct_rows;
    } else {
      last_wrong = trial.t[r];
    }
  }
  score.switches = estimator.switches();
  score.tpr = score.scored_rows > 0 ? static_cast<double>(score.correct_rows) / score.scored_rows : 0.0;
  score.settled = any_scored && last_wrong < trial.t.back();
  const double first_scored = trial.t.front() + (config.window - 1) / config.rate;
  score.earliness = !score.settled ? score.duration : (last_wrong < 0 ? first_scored : last_wrong + 1.0 / config.rate) - trial.t.front();
  return score;
}

MethodScore evaluateMethod(Predictor& predictor, const std::vector<Trial>& trials, const EvaluationConfig& config) {
  MethodScore m;
  m.method = predictor.name();
  long scored = 0, correct = 0;
  for (const auto& t : trials) {
    TrialScore s = evaluateTrial(predictor, t, config);
    scored += s.scored_rows;
    correct += s.correct_rows;
    m.tpr_mean += s.tpr;
    m.earliness_s += s.earliness;
    m.switches_per_trial += s.switches;
    m.per_trial.push_back(std::move(s));
  }
  m.trials = static_cast<int>(trials.size());
  if (m.trials > 0) {
    m.tpr_mean /= m.trials;
    m.earliness_s /= m.trials;
    m.switches_per_trial /= m.trials;
  }
  m.tpr_pooled = scored > 0 ? static_cast<double>(correct) / static_cast<double>(scored) : 0.0;
  return m;
}

}  // namespace intentguide::intent
