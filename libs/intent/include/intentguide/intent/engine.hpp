#pragma once
// The real-time inference engine (the Data half): batched forward of a Network over N
// sequences at once, float32, with every buffer sized at construction.
//
// Why hand-written (the project's one planned exception to "use the library"): Eigen's
// general matrix product may allocate its blocking workspace on the heap for these shapes
// and ran at ~31 % of the FMA peak on them; LibTorch allocates on every call. This kernel
// packs [x_t; h_{t-1}] against a concatenated, zero-padded [kernel; recurrent] matrix and
// accumulates a register-blocked tile of the batch, so each weight row is loaded once per
// step for the whole batch.
#include <memory>
#include <vector>

#include "intentguide/intent/network.hpp"

namespace intentguide::intent {

enum class EngineStatus {
  Ok,
  BadBatch,   ///< batch < 1 or > the constructed maximum
  BadWindow,  ///< window < 1 or > the constructed maximum
};

class InferenceEngine {
 public:
  /// Sizes every buffer for up to `max_batch` sequences of up to `max_window` steps.
  InferenceEngine(std::shared_ptr<const Network> network, int max_batch, int max_window);

  /// Forward pass. `input`: [batch][window][inputSize] row-major. `output`:
  /// [batch][outputSteps(window)][outputSize]. Each call starts from zero LSTM state.
  /// Real-time safe: no allocation, no exceptions, no locks.
  EngineStatus forward(const float* input, int batch, int window, float* output) noexcept;

  /// Streaming: one time step of `batch` sequences, sequence n continuing from the LSTM state
  /// carried in slot n (h and c of every LSTM layer, zero after construction or resetState).
  /// `input`: [batch][inputSize]; `output`: [batch][outputSize]. T calls equal one forward
  /// over the T steps (with return_sequences on the last LSTM, its last step).
  /// Real-time safe: no allocation, no exceptions, no locks.
  EngineStatus step(const float* input, int batch, float* output) noexcept;
  /// Zeroes the carried state of slot `slot`, or of every slot when `slot` < 0.
  void resetState(int slot = -1) noexcept;

  [[nodiscard]] const Network& network() const noexcept { return *net_; }
  [[nodiscard]] int maxBatch() const noexcept { return max_batch_; }
  [[nodiscard]] int maxWindow() const noexcept { return max_window_; }

 private:
  struct LstmPlan {
    int input, units, k, m_pad;  // k = input + units; m_pad = 4·units rounded up to the row block
    std::vector<float> w;        // [k][m_pad]: kernel rows then recurrent rows, zero padded
    std::vector<float> bias;     // [m_pad]
  };
  struct DensePlan {
    int input, units, m_pad;
    std::vector<float> w;     // [input][m_pad]
    std::vector<float> bias;  // [m_pad]
  };
  std::shared_ptr<const Network> net_;
  int max_batch_, max_window_;
  std::vector<LstmPlan> lstm_;
  std::vector<DensePlan> dense_;
  std::vector<float> seq_a_, seq_b_;                   // [T][B][width] ping-pong sequences
  std::vector<float> xh_, z_, c_;                      // LSTM scratch: [B][k], [B][m_pad], [B][units]
  std::vector<std::vector<float>> state_h_, state_c_;  // streaming state per LSTM layer: [max_batch][units]

  void run(const float* input, int batch, int window, float* output, bool carry) noexcept;
};

/// Sets flush-to-zero and denormals-are-zero for the calling thread (x86; no-op elsewhere).
void enableFlushToZero() noexcept;

}  // namespace intentguide::intent
