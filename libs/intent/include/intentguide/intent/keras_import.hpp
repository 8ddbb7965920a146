#pragma once
// Keras 2 HDF5 import: a Sequential model or a functional chain of InputLayer, LSTM,
// Dropout (dropped at inference), Dense and Activation layers, with activations read from
// `model_config` (hard_sigmoid included). Weights: kernel (in, 4u), recurrent_kernel
// (u, 4u), bias (4u), gate order i, f, c, o.
#include <cstddef>
#include <string>

#include "intentguide/intent/model_file.hpp"

namespace intentguide::intent {

/// Where the bounded import runs: a child process (memory and time bounded, the default), or
/// this process with its address space bounded for the call (no time bound; for fuzzing and
/// callers that cannot fork: the soft RLIMIT_AS is process-wide while it runs).
enum class KerasIsolation { ChildProcess, InProcess };

struct KerasImportOptions {
  int window{0};       ///< 0: from the model's input shape (or 40 when unspecified)
  double rate{100.0};  ///< Hz the model expects
  features::FeatureMode feature_mode{features::FeatureMode::EeAxis};
  /// HDF5 trusts sizes written in the file: a crafted 4 KB file made it allocate 2.1 GB and
  /// spend 16 s before failing. The import therefore runs in a child process whose address
  /// space may grow by at most `memory_limit_mb` (RLIMIT_AS) and that is killed after
  /// `time_limit_s`; the model comes back through a pipe in the model-file format.
  /// memory_limit_mb 0: import in this process, unbounded; time_limit_s 0 (or
  /// KerasIsolation::InProcess): in this process with the memory bound only.
  std::size_t memory_limit_mb{512};
  double time_limit_s{10.0};
  KerasIsolation isolation{KerasIsolation::ChildProcess};
};

/// Reads `path`; throws InputError naming the file and, where known, the layer or key, and
/// naming the bound when the import exceeds the memory or time limit.
[[nodiscard]] IntentModel importKeras(const std::string& path, const KerasImportOptions& options = {});

}  // namespace intentguide::intent
