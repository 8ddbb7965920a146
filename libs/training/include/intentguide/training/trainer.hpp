#pragma once
// LibTorch trainer of the thesis network (LSTM(100) → LSTM(50) → Dropout 0.25 →
// Dense(20, tanh) → Dropout 0.25 → Dense(1, sigmoid)), binary cross-entropy, Adam, best
// validation checkpoint, early stopping, fixed seeds, 1 thread. LibTorch stays inside
// trainer.cpp: this header has none of it.
#include <cstdint>
#include <string>
#include <vector>

#include "intentguide/intent/model_file.hpp"
#include "intentguide/intent/trajectron.hpp"
#include "intentguide/training/dataset.hpp"

namespace intentguide::training {

/// What the network is trained to say about each object.
enum class Objective {
  Independent,  ///< the thesis: a sigmoid per object, binary cross-entropy, objects scored apart
  Softmax,      ///< one logit per object, cross-entropy across the candidates of the same instant (any N)
};

struct TrainConfig {
  int epochs{40};  ///< maximum epochs
  Objective objective{Objective::Independent};
  int batch{256};
  double learning_rate{1e-3};
  int patience{6};  ///< epochs without validation improvement before stopping
  std::uint64_t seed{1};
  int lstm1{100}, lstm2{50}, dense{20};
  double dropout{0.25};
  bool progress{true};  ///< progress bar (epoch, loss, val loss, ETA) on a terminal
  // Streaming model (trainStreaming) only:
  int tbptt{50};         ///< samples per truncated-BPTT chunk (state carried across chunks, gradient not)
  int stream_batch{32};  ///< object sequences trained side by side
};

struct TrainReport {
  int epochs_run{0};
  int best_epoch{0};
  double best_val_loss{0.0};
  double best_val_accuracy{0.0};  ///< independent: window-level, threshold 0.5; softmax: the goal ranked first
  std::vector<double> train_loss, val_loss;
  double seconds{0.0};
};

/// Trains on `data` and returns the best-validation model, ready to save. With
/// Objective::Softmax the batches are whole groups (Windows::groups) and the model's scores are
/// IntentModel::Scores::Softmax.
[[nodiscard]] intent::IntentModel train(const Dataset& data, const DatasetConfig& dataset_config, const TrainConfig& config,
                                        TrainReport* report = nullptr);

/// Trains the streaming variant of the same network on whole per-object sequences: per-sample
/// labels from the warm-up (dataset_config.window) on, as the windowed model's windows, the
/// state carried from chunk to chunk (truncated BPTT, `config.tbptt` samples), the
/// last LSTM returning sequences. Validation loss and accuracy count samples from the warm-up
/// (dataset_config.window) on, as evaluation does. The model's window is that warm-up.
[[nodiscard]] intent::IntentModel trainStreaming(const SequenceDataset& data, const DatasetConfig& dataset_config,
                                                 const TrainConfig& config, TrainReport* report = nullptr);

/// The Robot Trajectron-style baseline's training (intent/trajectron.hpp): LSTM(units) over the
/// history → Dense(dense, relu) → Dense(components·7), the negative log-likelihood of each
/// reach's endpoint under the predicted Gaussian mixture, Adam, best validation checkpoint
/// (every fifth trial held out), early stopping, fixed seeds, 1 thread.
struct TrajectronTrainConfig {
  int epochs{30};
  int batch{256};
  double learning_rate{1e-3};
  int patience{5};  ///< epochs without validation improvement before stopping
  std::uint64_t seed{1};
  int units{32};  ///< their enc_rnn_dim_history
  int dense{64};
  double stride_s{0.05};  ///< s between a trial's examples
  bool progress{true};
};
/// std::invalid_argument when the trials give too few examples (fewer than 20 to train on, 1 to validate on).
[[nodiscard]] intent::TrajectronModel trainTrajectron(const std::vector<const Trial*>& trials,
                                                      const intent::TrajectronConfig& config,
                                                      const TrajectronTrainConfig& train_config, TrainReport* report = nullptr);

/// LibTorch's forward of `network` (LSTM/Dense chain ending in one output) on `x`
/// ([batch][window][inputs]); returns [batch] outputs. For golden tests and benchmarks.
[[nodiscard]] std::vector<float> torchForward(const intent::Network& network, const float* x, int batch, int window);

/// Opaque LibTorch model built once from a Network, for timing repeated forwards.
class TorchReference {
 public:
  explicit TorchReference(const intent::Network& network);
  ~TorchReference();
  TorchReference(const TorchReference&) = delete;
  TorchReference& operator=(const TorchReference&) = delete;
  /// x: [batch][window][inputs]; out: [batch].
  void forward(const float* x, int batch, int window, float* out);

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace intentguide::training
