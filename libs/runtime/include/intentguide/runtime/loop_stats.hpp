#pragma once
// Timing of a periodic loop: compute time and period jitter per iteration into preallocated
// rings; percentiles are computed off the hot path.
#include <cstddef>
#include <vector>

namespace intentguide::runtime {

struct TimingSummary {
  std::size_t samples{0};
  double p50_us{0}, p99_us{0}, max_us{0};
};

class LoopStats {
 public:
  explicit LoopStats(std::size_t capacity = 1 << 16);
  /// Records one iteration. Real-time safe: no allocation, no exceptions, no locks.
  void record(double compute_us, double jitter_us) noexcept;
  /// Summaries of what was recorded (allocates: call from a non-real-time thread, after stop).
  [[nodiscard]] TimingSummary compute() const;
  [[nodiscard]] TimingSummary jitter() const;
  [[nodiscard]] std::size_t count() const noexcept { return count_; }

 private:
  std::vector<double> compute_, jitter_;
  std::size_t count_{0};
};

}  // namespace intentguide::runtime
