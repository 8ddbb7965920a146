#pragma once
// Every intent method by name: the one registry behind `evaluate --method`, `plot --method`,
// the experiments, the demo and the nodes. And where the shipped models are.
#include <memory>
#include <string>
#include <vector>

#include "intentguide/intent/model_file.hpp"
#include "intentguide/intent/predictor.hpp"
#include "intentguide/intent/trajectron.hpp"

namespace intentguide::intent {

/// fusion (the shipped method), lstm, lstm+filter, fusion-lstm, bayes, javdani, hmm, closing,
/// nearest, heading, angle, trajectron.
[[nodiscard]] const std::vector<std::string>& methodNames();
/// True for the methods that run an LSTM model (lstm, lstm+filter, fusion-lstm).
[[nodiscard]] bool methodNeedsModel(const std::string& name);
/// True for the one that runs a Robot Trajectron-style model (trajectron).
[[nodiscard]] bool methodNeedsTrajectron(const std::string& name);

/// fusion-lstm: a product of experts (makeProduct), fusion · P̃_lstm^weight, where P̃_lstm is the
/// LSTM's output with its log-probabilities low-passed over `tau` s. The defaults were fixed on
/// tuning suites apart from the leave-one-family-out report, not tuned on it.
struct FusionLstmConfig {
  double weight{0.5};  ///< exponent of the LSTM's probabilities in the product (0: fusion alone)
  double tau{0.3};     ///< s, causal low-pass of the LSTM's log-probabilities (0: none)
};

struct MethodOptions {
  const IntentModel* model{nullptr};           ///< required by lstm, lstm+filter and fusion-lstm (copied)
  const TrajectronModel* trajectron{nullptr};  ///< required by trajectron (copied)
  int max_objects{16};                         ///< buffers of the LSTM methods
  FusionConfig fusion{};                       ///< fusion's parameters
  FusionLstmConfig fusion_lstm{};              ///< fusion-lstm's product
};

/// The predictor of method `name`; std::invalid_argument for an unknown name or a missing model.
[[nodiscard]] std::unique_ptr<Predictor> makeMethod(const std::string& name, const MethodOptions& options = {});

/// The shipped model for input with (EE-axis model) or without (heading model) orientation,
/// from the first of these folders that holds it: $INTENTGUIDE_MODELS;
/// ../share/intentguide/models from the running executable's folder (an installed tree); the models/
/// folder of the source tree this library was built from; the configured install prefix's
/// share/intentguide/models. InputError naming the folders searched and `option` otherwise (an empty
/// `option`: a command that has none, the error names INTENTGUIDE_MODELS alone).
[[nodiscard]] std::string shippedModel(bool has_orientation, const std::string& option = "--model");
/// The shipped Robot Trajectron-style model (trajectron.igm, trained on the same trials as the
/// LSTMs: scripts/train_default_models.sh), from the same folders.
[[nodiscard]] std::string shippedTrajectronModel(const std::string& option = "--trajectron-model");

}  // namespace intentguide::intent
