#pragma once
// The real-time side of a driver's device loop: SCHED_FIFO and locked memory where the
// process may use them (root, CAP_SYS_NICE, or an rtprio limit), with a stated fallback where
// it may not; and a periodic wait that sleeps to just before each deadline and spins the
// rest, so the period does not inherit the scheduler's wake-up latency.
#include <chrono>
#include <string>

#include "intentguide/runtime/loop_stats.hpp"

namespace intentguide::session {

struct RealtimeConfig {
  bool fifo{true};         ///< SCHED_FIFO for the calling thread
  int priority{80};        ///< 1-99 (SCHED_FIFO priority)
  bool lock_memory{true};  ///< mlockall(MCL_CURRENT | MCL_FUTURE): no page faults on the loop
  double spin_us{150.0};   ///< µs before each deadline spent spinning instead of sleeping
};

/// What enableRealtime could do; `message` says it in words (for the log), fallback included.
struct RealtimeStatus {
  bool fifo{false};
  bool memory_locked{false};
  std::string message;
};

/// Applies `config` to the calling thread (and mlockall to the process). Never throws: what
/// the process may not do is reported, and the loop runs on the normal scheduler.
RealtimeStatus enableRealtime(const RealtimeConfig& config);

/// Sleeps until `spin_us` before `deadline`, then spins to it. Real-time safe.
void waitUntil(std::chrono::steady_clock::time_point deadline, double spin_us) noexcept;

/// Deadlines every `period` from the first wait() on. wait() returns how late it woke (µs);
/// after an overrun the schedule restarts from now (no burst of catch-up periods).
class PeriodicWait {
 public:
  PeriodicWait(double period_s, double spin_us);
  double wait() noexcept;
  /// Lateness and compute time of each period (compute = from one wait()'s return to the next call).
  [[nodiscard]] const runtime::LoopStats& stats() const noexcept { return stats_; }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::duration period_, spin_;
  Clock::time_point next_{}, woke_{};
  bool started_{false};
  runtime::LoopStats stats_;
};

}  // namespace intentguide::session
