#pragma once
// Keras 2 HDF5 import: a Sequential model or a functional chain of InputLayer, LSTM,
// Dropout (dropped at inference), Dense and Activation layers, with activations read from
// `model_config` (hard_sigmoid included). Weights: kernel (in, 4u), recurrent_kernel
// (u, 4u), bias (4u), gate order i, f, c, o.
#include <string>

#include "intentguide/intent/model_file.hpp"

namespace intentguide::intent {

struct KerasImportOptions {
  int window{0};       ///< 0: from the model's input shape (or 40 when unspecified)
  double rate{100.0};  ///< Hz the model expects
  features::FeatureMode feature_mode{features::FeatureMode::EeAxis};
};

/// Reads `path`; throws InputError naming the file and, where known, the layer or key.
[[nodiscard]] IntentModel importKeras(const std::string& path, const KerasImportOptions& options = {});

}  // namespace intentguide::intent
