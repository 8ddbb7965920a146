#pragma once
// The intent model file: versioned, self-describing, checksummed.
//
//   line 1   "intentguide-model 1"
//   line 2   one JSON object: architecture (layers, sizes, activations), window, rate,
//            feature mode, normalisation, provenance, and the payload's float count and
//            FNV-1a 64 checksum
//   rest     the payload: every weight as little-endian float32, layer by layer
//            (LSTM: kernel, recurrent, bias; Dense: kernel, bias), Keras layouts.
// A truncated, corrupted or mismatched file is rejected with a message naming the file.
// The Robot Trajectron-style baseline's model (intent/trajectron.hpp) is the same container
// with "kind": "trajectron" and its constants under "trajectron" (units in the key names);
// each reader refuses the other kind by name.
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "intentguide/features/features.hpp"
#include "intentguide/intent/network.hpp"
#include "intentguide/intent/trajectron.hpp"

namespace intentguide::intent {

struct IntentModel {
  std::shared_ptr<const Network> network;
  int window{40};         ///< samples per prediction window; streaming: warm-up samples before the first prediction
  bool streaming{false};  ///< true: per-sample network (state carried from sample to sample, one engine step each)
  /// How the per-object outputs become P(goal): Independent, the network ends in a sigmoid per
  /// object (trained with binary cross-entropy), normalised over the objects; Softmax, it ends
  /// in a linear logit per object (trained with cross-entropy across the candidates), softmaxed
  /// over the objects. File key "scores": "independent" (default) | "softmax".
  enum class Scores { Independent, Softmax } scores{Scores::Independent};
  double rate{100.0};  ///< Hz the model was trained at
  features::FeatureMode feature_mode{features::FeatureMode::EeAxis};
  std::array<float, 2> mean{0.0f, 0.0f};  ///< per feature (distance m, angle rad)
  std::array<float, 2> stddev{1.0f, 1.0f};
  std::vector<std::pair<std::string, std::string>> provenance;  ///< e.g. data, seed, epochs, val_loss
};

/// Writes atomically; refuses to replace an existing file unless `overwrite`.
void saveModel(const std::string& path, const IntentModel& model, bool overwrite = false);
/// Throws InputError naming the file for anything wrong.
[[nodiscard]] IntentModel loadModel(const std::string& path);

/// Serialisation to/from memory (the file's bytes); `source` names it in errors.
[[nodiscard]] std::string serialiseModel(const IntentModel& model);
[[nodiscard]] IntentModel parseModel(const std::string& bytes, const std::string& source);

/// The trajectron model file: as saveModel / loadModel / serialiseModel / parseModel.
void saveTrajectron(const std::string& path, const TrajectronModel& model, bool overwrite = false);
[[nodiscard]] TrajectronModel loadTrajectron(const std::string& path);
[[nodiscard]] std::string serialiseTrajectron(const TrajectronModel& model);
[[nodiscard]] TrajectronModel parseTrajectron(const std::string& bytes, const std::string& source);

}  // namespace intentguide::intent
