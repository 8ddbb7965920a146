#include "intentguide/runtime/threaded_runtime.hpp"

#include <chrono>

#include "intentguide/intent/engine.hpp"

namespace intentguide::runtime {
namespace {
using Clock = std::chrono::steady_clock;
std::int64_t nowNs() { return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count(); }
}  // namespace

ThreadedRuntime::ThreadedRuntime(std::unique_ptr<intent::Predictor> predictor, const RuntimeConfig& config)
    : config_(config), prediction_(std::move(predictor), config.control.estimate), guidance_(config.control) {}

ThreadedRuntime::~ThreadedRuntime() { stop(); }

double ThreadedRuntime::now() const noexcept { return static_cast<double>(nowNs() - start_ns_) * 1e-9; }

void ThreadedRuntime::start(int num_objects) {
  stop();
  prediction_.reset(num_objects);
  guidance_.reset();
  start_ns_ = nowNs();
  running_ = true;
  prediction_thread_ = std::thread([this] { predictionLoop(); });
  guidance_thread_ = std::thread([this] { guidanceLoop(); });
}

void ThreadedRuntime::stop() {
  running_ = false;
  if (guidance_thread_.joinable()) guidance_thread_.join();
  if (prediction_thread_.joinable()) prediction_thread_.join();
}

void ThreadedRuntime::setInputs(const InputSnapshot& in) noexcept {
  to_guidance_.write(in);
  to_prediction_.write(in);
}

const ControlOutput& ThreadedRuntime::latestOutput() noexcept {
  outputs_.update();
  return outputs_.latest();
}

void ThreadedRuntime::predictionLoop() {
  intent::enableFlushToZero();
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(config_.control.prediction_period * 1e9));
  auto next = Clock::now();
  while (running_.load(std::memory_order_relaxed)) {
    std::this_thread::sleep_until(next);
    const auto woke = Clock::now();
    to_prediction_.update();
    const InputSnapshot& in = to_prediction_.latest();
    const double t = now();
    if (in.count > 0 && t - in.ee_stamp <= config_.control.ee_timeout) {
      PredictionResult& slot = predictions_.writeSlot();
      if (prediction_.predict(t, in, slot)) predictions_.publish();
    }
    const auto done = Clock::now();
    prediction_stats_.record(std::chrono::duration<double, std::micro>(done - woke).count(),
                             std::chrono::duration<double, std::micro>(woke - next).count());
    next += period;
    if (done > next) next = done;  // overrun: skip, do not burst
  }
}

void ThreadedRuntime::guidanceLoop() {
  const double dt = 1.0 / config_.guidance_rate;
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(dt * 1e9));
  auto next = Clock::now();
  while (running_.load(std::memory_order_relaxed)) {
    std::this_thread::sleep_until(next);
    const auto woke = Clock::now();
    to_guidance_.update();
    predictions_.update();
    outputs_.write(guidance_.guide(now(), dt, to_guidance_.latest(), predictions_.latest()));
    const auto done = Clock::now();
    guidance_stats_.record(std::chrono::duration<double, std::micro>(done - woke).count(),
                           std::chrono::duration<double, std::micro>(woke - next).count());
    next += period;
    if (done > next) next = done;
  }
}

}  // namespace intentguide::runtime
