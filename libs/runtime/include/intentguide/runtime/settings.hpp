#pragma once
// The runtime's settings as config/intentguide.yaml states them: the shared control, the
// device (guidance) rate and the intent method, and the factory of the chosen predictor.
// The loop that runs them is session::Session (libs/session).
#include <memory>
#include <string>

#include "intentguide/intent/methods.hpp"
#include "intentguide/intent/model_file.hpp"
#include "intentguide/runtime/shared_control.hpp"

namespace intentguide::runtime {

/// Which intent method drives the guidance (the registry's names: intent/methods.hpp). Fusion
/// is the shipped default (see the leave-one-family-out harness, `intentguide experiment
/// generalization`). FusionLstm (fusion × the low-passed LSTM) and Lstm need a model file.
enum class IntentMethod { Fusion, Lstm, FusionLstm };
/// "fusion", "lstm", "fusion-lstm": the method's name in intent::makeMethod.
[[nodiscard]] const char* toString(IntentMethod m) noexcept;
/// True for the methods that run an LSTM model.
[[nodiscard]] bool needsModel(IntentMethod m);

struct IntentSettings {
  IntentMethod method{IntentMethod::Fusion};
  intent::FusionConfig fusion{};
  intent::FusionLstmConfig fusion_lstm{};  ///< used by IntentMethod::FusionLstm
};

struct RuntimeConfig {
  SharedControlConfig control{};
  double guidance_rate{1000.0};  ///< Hz (thesis: 100)
  IntentSettings intent{};
};

/// The predictor `settings` select; `model` is required by the methods that need one (throws
/// std::invalid_argument without one). Buffers sized for `max_objects`.
[[nodiscard]] std::unique_ptr<intent::Predictor> makeIntentPredictor(const IntentSettings& settings,
                                                                     const intent::IntentModel* model, int max_objects);

/// The model the chosen method runs: the file at `path`, else the shipped EE-axis model (the
/// runtime has the EE pose); null for a method without one. `option` names the setting that
/// gives the path in errors ("--model", "~model", ...); `loaded`, if given, receives the file read.
[[nodiscard]] std::unique_ptr<intent::IntentModel> loadIntentModel(const IntentSettings& settings, const std::string& path,
                                                                   const std::string& option, std::string* loaded = nullptr);

}  // namespace intentguide::runtime
