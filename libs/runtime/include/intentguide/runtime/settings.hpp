#pragma once
// The runtime's settings as config/intentguide.yaml states them: the shared control, the
// device (guidance) rate and the intent method, and the factory of the chosen predictor.
// The loop that runs them is session::Session (libs/session).
#include <memory>
#include <string>
#include <vector>

#include "intentguide/intent/methods.hpp"
#include "intentguide/intent/model_file.hpp"
#include "intentguide/runtime/shared_control.hpp"

namespace intentguide::runtime {

/// Which intent method drives the guidance (the registry's names: intent/methods.hpp). Fusion
/// is the shipped default (see the leave-one-family-out harness, `intentguide experiment
/// generalization`). Lstm, LstmFilter and FusionLstm (fusion × the low-passed LSTM) need a model
/// file; the baselines (MaxEnt `bayes`, `javdani`, `hmm`, `closing`, `nearest`, `heading`,
/// `angle`, and the Robot Trajectron-style `trajectron`, which runs its own model file) run as
/// they do in `evaluate`, so an experimenter can drive the guidance and the nodes with the
/// method a study compares against.
enum class IntentMethod {
  Fusion,
  Lstm,
  LstmFilter,
  FusionLstm,
  Bayes,
  Javdani,
  Hmm,
  Closing,
  Nearest,
  Heading,
  Angle,
  Trajectron
};
/// Every IntentMethod, in the registry's order.
[[nodiscard]] const std::vector<IntentMethod>& intentMethods();
/// The method's name in intent::makeMethod ("fusion", "lstm+filter", "bayes", ...).
[[nodiscard]] const char* toString(IntentMethod m) noexcept;
/// The method named `name`; std::invalid_argument naming the valid ones otherwise.
[[nodiscard]] IntentMethod intentMethodFromString(const std::string& name);
/// True for the methods that run an LSTM model.
[[nodiscard]] bool needsModel(IntentMethod m);
/// True for the method that runs a Robot Trajectron-style model (Trajectron).
[[nodiscard]] bool needsTrajectronModel(IntentMethod m);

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

/// The predictor `settings` select; `model` (an LSTM) or `trajectron` is required by the methods
/// that need one (throws std::invalid_argument without it). Buffers sized for `max_objects`.
[[nodiscard]] std::unique_ptr<intent::Predictor> makeIntentPredictor(const IntentSettings& settings,
                                                                     const intent::IntentModel* model, int max_objects,
                                                                     const intent::TrajectronModel* trajectron = nullptr);

/// The model the chosen method runs: the file at `path`, else the shipped EE-axis model (the
/// runtime has the EE pose); null for a method without one. `option` names the setting that
/// gives the path in errors ("--model", "~model", ...); `loaded`, if given, receives the file read.
[[nodiscard]] std::unique_ptr<intent::IntentModel> loadIntentModel(const IntentSettings& settings, const std::string& path,
                                                                   const std::string& option, std::string* loaded = nullptr);
/// The same for the Trajectron method: the file at `path`, else the shipped trajectron.igm; null
/// for every other method.
[[nodiscard]] std::unique_ptr<intent::TrajectronModel> loadTrajectronModel(const IntentSettings& settings,
                                                                           const std::string& path, const std::string& option,
                                                                           std::string* loaded = nullptr);

}  // namespace intentguide::runtime
