#pragma once
// The runtime's settings as config/intentguide.yaml states them: the shared control, the
// device (guidance) rate and the intent method, and the factory of the chosen predictor.
// The loop that runs them is session::Session (libs/session).
#include <memory>

#include "intentguide/intent/model_file.hpp"
#include "intentguide/runtime/shared_control.hpp"

namespace intentguide::runtime {

/// Which intent method drives the guidance. Fusion is the shipped default: it leads the
/// leave-one-family-out harness (`intentguide experiment generalization`); the LSTM needs a
/// model file and is kept for comparison and for in-distribution use.
enum class IntentMethod { Fusion, Lstm };
[[nodiscard]] const char* toString(IntentMethod m) noexcept;

struct IntentSettings {
  IntentMethod method{IntentMethod::Fusion};
  intent::FusionConfig fusion{};
};

struct RuntimeConfig {
  SharedControlConfig control{};
  double guidance_rate{1000.0};  ///< Hz (thesis: 100)
  IntentSettings intent{};
};

/// The predictor `settings` select; `model` is required for IntentMethod::Lstm (throws
/// std::invalid_argument without one). Buffers sized for `max_objects`.
[[nodiscard]] std::unique_ptr<intent::Predictor> makeIntentPredictor(const IntentSettings& settings,
                                                                     const intent::IntentModel* model, int max_objects);

}  // namespace intentguide::runtime
