#pragma once
// Index-parallel loops for batch work (simulating trials, scoring methods): never on the
// real-time path.
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace intentguide {

/// Calls fn(i) for every i in [0, count) on up to `threads` threads, the caller's among them
/// (threads <= 1: in order on the caller's). Indices are handed out one at a time in
/// increasing order, so results written to slot i do not depend on the thread count. fn must
/// be safe to call concurrently for different i. The first exception stops the handing out;
/// it is rethrown here once every thread has finished.
template <class F>
void parallelFor(int count, int threads, F&& fn) {
  std::atomic<int> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  auto worker = [&] {
    for (int i = next++; i < count; i = next++) {
      try {
        fn(i);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = count;
      }
    }
  };
  const int n = std::max(1, std::min(threads, count));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n - 1));
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
}

/// The hardware's thread count (at least 1).
inline int hardwareThreads() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

}  // namespace intentguide
