#pragma once
// An immutable, validated recurrent network: LSTM, Dense and Activation layers in a chain
// (the Model half of the Model/Data split; the InferenceEngine holds the Data).
//
// Weight layouts are Keras's, row-major float32:
//   LSTM  kernel [input][4·units], recurrent [units][4·units], bias [4·units]; gate order
//         i, f, c, o (PyTorch's i, f, g, o is the same order; its two biases are summed).
//   Dense kernel [input][units], bias [units].
// Activations act on the sequence element-wise; Dense applies to every time step.
#include <cstdint>
#include <string>
#include <variant>

#include <vector>
#include "intentguide/core/rng.hpp"

namespace intentguide::intent {

enum class Activation { Linear, Tanh, Sigmoid, HardSigmoid, Relu, Softmax };

/// Keras names: "linear", "tanh", "sigmoid", "hard_sigmoid", "relu", "softmax".
[[nodiscard]] const char* toString(Activation a) noexcept;
/// Throws std::invalid_argument naming the unknown activation.
[[nodiscard]] Activation activationFromString(const std::string& name);

struct LstmLayer {
  int input{0}, units{0};
  std::vector<float> kernel;                             ///< [input][4·units]
  std::vector<float> recurrent;                          ///< [units][4·units]
  std::vector<float> bias;                               ///< [4·units]
  Activation activation{Activation::Tanh};               ///< cell and output activation
  Activation recurrent_activation{Activation::Sigmoid};  ///< gates; Keras < 2.3 default: hard_sigmoid
  bool return_sequences{false};                          ///< false: only the last step goes on
};

struct DenseLayer {
  int input{0}, units{0};
  std::vector<float> kernel;  ///< [input][units]
  std::vector<float> bias;    ///< [units]
  Activation activation{Activation::Linear};
};

struct ActivationLayer {
  Activation activation{Activation::Linear};
};

using Layer = std::variant<LstmLayer, DenseLayer, ActivationLayer>;

/// A chain of layers on sequences of `input_size` features.
class Network {
 public:
  /// Validates shapes (each layer's input equals the previous output; weight sizes) and
  /// throws std::invalid_argument naming the layer and the mismatch.
  Network(int input_size, std::vector<Layer> layers);

  [[nodiscard]] int inputSize() const noexcept { return input_size_; }
  [[nodiscard]] const std::vector<Layer>& layers() const noexcept { return layers_; }
  /// Features per output step.
  [[nodiscard]] int outputSize() const noexcept { return output_size_; }
  /// Output steps for an input window of `window` steps (1 unless the last LSTM returns sequences).
  [[nodiscard]] int outputSteps(int window) const noexcept;
  /// Multiply-adds of one forward pass over `batch` sequences of `window` steps.
  [[nodiscard]] std::int64_t multiplyAdds(int window, int batch) const noexcept;
  /// Largest feature width of any layer (scratch sizing).
  [[nodiscard]] int maxWidth() const noexcept { return max_width_; }

 private:
  int input_size_;
  std::vector<Layer> layers_;
  int output_size_{0};
  int max_width_{0};
};

/// The thesis architecture, LSTM(100) → LSTM(50) → Dense(20, tanh) → Dense(1, sigmoid), with
/// uniform random weights from `rng` (benchmarks and tests; not a trained model).
[[nodiscard]] Network randomThesisNetwork(Rng& rng, int features = 2);

}  // namespace intentguide::intent
