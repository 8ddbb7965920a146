#include "intentguide/intent/lstm_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace intentguide::intent {

namespace {
const IntentModel& checked(const IntentModel& m) {
  if (!m.network) throw std::invalid_argument("LstmPredictor: model has no network");
  if (m.network->inputSize() != features::kFeaturesPerObject || m.network->outputSize() != 1 ||
      (!m.streaming && m.network->outputSteps(m.window) != 1))
    throw std::invalid_argument("LstmPredictor: not an intent model (needs 2 features in, one score per window out)");
  return m;
}
}  // namespace

LstmPredictor::LstmPredictor(IntentModel model, int max_objects)
    : model_(std::move(model)),
      max_objects_(max_objects),
      fx_({checked(model_).feature_mode, model_.rate}, max_objects),
      window_(model_.streaming ? 1 : model_.window, max_objects),
      engine_(model_.network, max_objects, model_.streaming ? 1 : model_.window),
      frame_(static_cast<std::size_t>(max_objects) * features::kFeaturesPerObject),
      input_(static_cast<std::size_t>(max_objects) * static_cast<std::size_t>(model_.window) * features::kFeaturesPerObject),
      scores_(static_cast<std::size_t>(max_objects)) {}

void LstmPredictor::reset(int num_objects) {
  if (num_objects < 1 || num_objects > max_objects_)
    throw std::invalid_argument("LstmPredictor: object count outside [1, max_objects]");
  n_ = num_objects;
  fx_.reset();
  window_.clear();
  engine_.resetState();
  seen_ = 0;
}

bool LstmPredictor::update(const Sample& s, double* probs) noexcept {
  auto uniform = [&] {
    for (int k = 0; k < n_; ++k) probs[k] = 1.0 / n_;
  };
  if (s.count != n_ ||
      !fx_.update(s.ee, s.has_rotation ? s.rotation : Eigen::Quaterniond::Identity(), s.objects, s.count, frame_.data())) {
    uniform();
    return false;
  }
  window_.push(frame_.data(), n_);  // streaming: a window of one sample, the normalised frame
  if (!window_.full()) {
    uniform();
    return false;
  }
  window_.read(input_.data(), model_.mean.data(), model_.stddev.data());
  const EngineStatus status = model_.streaming ? engine_.step(input_.data(), n_, scores_.data())
                                               : engine_.forward(input_.data(), n_, model_.window, scores_.data());
  // Streaming: every sample advances the carried state; predictions count from the warm-up on.
  if (status != EngineStatus::Ok || (model_.streaming && ++seen_ < model_.window)) {
    uniform();
    return false;
  }
  if (model_.scores == IntentModel::Scores::Softmax) {  // logits → softmax across the candidates
    float mx = scores_[0];
    for (int k = 1; k < n_; ++k) mx = std::max(mx, scores_[static_cast<std::size_t>(k)]);
    double z = 0;
    for (int k = 0; k < n_; ++k) z += (probs[k] = std::exp(static_cast<double>(scores_[static_cast<std::size_t>(k)] - mx)));
    for (int k = 0; k < n_; ++k) probs[k] /= z;
    return true;
  }
  double sum = 0;
  for (int k = 0; k < n_; ++k) sum += std::max(static_cast<double>(scores_[static_cast<std::size_t>(k)]), 1e-9);
  for (int k = 0; k < n_; ++k) probs[k] = std::max(static_cast<double>(scores_[static_cast<std::size_t>(k)]), 1e-9) / sum;
  return true;
}

}  // namespace intentguide::intent
