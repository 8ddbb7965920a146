#include "intentguide/session/realtime.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <system_error>
#include <thread>

namespace intentguide::session {

RealtimeStatus enableRealtime(const RealtimeConfig& config) {
  RealtimeStatus s;
  std::string fallback;
  if (config.lock_memory) {
    s.memory_locked = ::mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    if (!s.memory_locked) fallback += fmt::format("mlockall: {}; ", std::system_category().message(errno));
  }
  if (config.fifo) {
    sched_param p{};
    p.sched_priority = config.priority;
    const int err = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &p);
    s.fifo = err == 0;
    if (!s.fifo) fallback += fmt::format("SCHED_FIFO {}: {}; ", config.priority, std::system_category().message(err));
  }
  s.message = fmt::format("real-time: {}{}", s.fifo ? fmt::format("SCHED_FIFO priority {}", config.priority) : "normal scheduler",
                          s.memory_locked ? ", memory locked" : "");
  if (!fallback.empty())
    s.message += fmt::format(
        " (not permitted here: {}run as root, with CAP_SYS_NICE / CAP_IPC_LOCK, or raise rtprio and "
        "memlock in /etc/security/limits.conf)",
        fallback);
  return s;
}

void waitUntil(std::chrono::steady_clock::time_point deadline, double spin_us) noexcept {
  const auto spin =
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double, std::micro>(spin_us));
  if (deadline - std::chrono::steady_clock::now() > spin) std::this_thread::sleep_until(deadline - spin);
  while (std::chrono::steady_clock::now() < deadline) {
  }
}

PeriodicWait::PeriodicWait(double period_s, double spin_us)
    : period_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s))),
      spin_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::micro>(spin_us))),
      stats_(1 << 17) {}

double PeriodicWait::wait() noexcept {
  const Clock::time_point called = Clock::now();
  if (!started_) {
    started_ = true;
    next_ = called;
    woke_ = called;
    return 0.0;
  }
  const double compute_us = std::chrono::duration<double, std::micro>(called - woke_).count();
  next_ += period_;
  if (called > next_) next_ = called;  // overrun: restart the schedule, no burst
  if (next_ - called > spin_) std::this_thread::sleep_until(next_ - spin_);
  while (Clock::now() < next_) {  // waitUntil, with the spin already converted
  }
  woke_ = Clock::now();
  const double late_us = std::chrono::duration<double, std::micro>(woke_ - next_).count();
  stats_.record(compute_us, late_us);
  return late_us;
}

}  // namespace intentguide::session
