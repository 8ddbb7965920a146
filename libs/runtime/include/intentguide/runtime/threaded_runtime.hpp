#pragma once
// The shared-control loop on two threads: prediction every `prediction_period` and
// guidance at `guidance_rate`, handing data over through lock-free triple buffers, each loop
// timing itself. Inputs come from one producer (the robot/device driver) via setInputs();
// the newest handle force is read with latestForce().
#include <atomic>
#include <memory>
#include <thread>

#include "intentguide/intent/model_file.hpp"
#include "intentguide/runtime/loop_stats.hpp"
#include "intentguide/runtime/shared_control.hpp"
#include "intentguide/runtime/triple_buffer.hpp"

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

class ThreadedRuntime {
 public:
  ThreadedRuntime(std::unique_ptr<intent::Predictor> predictor, const RuntimeConfig& config);
  ~ThreadedRuntime();
  ThreadedRuntime(const ThreadedRuntime&) = delete;
  ThreadedRuntime& operator=(const ThreadedRuntime&) = delete;

  /// Starts both threads for a scene of `num_objects` objects.
  void start(int num_objects);
  /// Stops and joins both threads (idempotent).
  void stop();

  /// Producer side (one thread). Real-time safe: no allocation, no exceptions, no locks.
  void setInputs(const InputSnapshot& in) noexcept;
  /// Consumer side (one thread): newest output of the guidance loop.
  /// Real-time safe: no allocation, no exceptions, no locks.
  const ControlOutput& latestOutput() noexcept;

  /// Seconds since start() on the runtime's clock (stamp inputs with it).
  [[nodiscard]] double now() const noexcept;
  [[nodiscard]] const LoopStats& guidanceStats() const noexcept { return guidance_stats_; }
  [[nodiscard]] const LoopStats& predictionStats() const noexcept { return prediction_stats_; }

 private:
  void guidanceLoop();
  void predictionLoop();
  RuntimeConfig config_;
  PredictionStage prediction_;
  GuidanceStage guidance_;
  TripleBuffer<InputSnapshot> to_guidance_, to_prediction_;
  TripleBuffer<PredictionResult> predictions_;
  TripleBuffer<ControlOutput> outputs_;
  LoopStats guidance_stats_, prediction_stats_;
  std::atomic<bool> running_{false};
  std::thread guidance_thread_, prediction_thread_;
  std::int64_t start_ns_{0};
};

}  // namespace intentguide::runtime
