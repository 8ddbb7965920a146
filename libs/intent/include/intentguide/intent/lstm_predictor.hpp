#pragma once
// The learned predictor: per-object features → fixed window → one batched engine forward
// over all objects each sample → per-object sigmoid scores → normalised probabilities.
// A streaming model skips the window: one engine step per sample, state carried per object.
#include <memory>
#include <vector>

#include "intentguide/features/features.hpp"
#include "intentguide/intent/engine.hpp"
#include "intentguide/intent/model_file.hpp"
#include "intentguide/intent/predictor.hpp"

namespace intentguide::intent {

class LstmPredictor final : public Predictor {
 public:
  /// `max_objects`: buffers are sized for this many objects. Throws std::invalid_argument
  /// when the model is not an intent model (2 features in, 1 score out per window).
  LstmPredictor(IntentModel model, int max_objects = 16);
  /// "lstm" (windowed) or "lstm-stream" (streaming model).
  [[nodiscard]] std::string name() const override { return model_.streaming ? "lstm-stream" : "lstm"; }
  void reset(int num_objects) override;
  bool update(const Sample& sample, double* probs) noexcept override;
  [[nodiscard]] const IntentModel& model() const noexcept { return model_; }
  /// The raw per-object scores of the last prediction.
  [[nodiscard]] const std::vector<float>& scores() const noexcept { return scores_; }

 private:
  IntentModel model_;
  int max_objects_;
  int n_{0};
  int seen_{0};  ///< samples since reset (streaming warm-up)
  features::FeatureExtractor fx_;
  features::WindowBuffer window_;
  InferenceEngine engine_;
  std::vector<float> frame_, input_, scores_;
};

}  // namespace intentguide::intent
