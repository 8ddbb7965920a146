#include "intentguide/runtime/loop_stats.hpp"

#include <algorithm>
#include <cmath>

namespace intentguide::runtime {

LoopStats::LoopStats(std::size_t capacity)
    : compute_(std::max<std::size_t>(capacity, 1)), jitter_(std::max<std::size_t>(capacity, 1)) {}

void LoopStats::record(double compute_us, double jitter_us) noexcept {
  const std::size_t i = count_ % compute_.size();
  compute_[i] = compute_us;
  jitter_[i] = std::abs(jitter_us);
  ++count_;
}

namespace {
TimingSummary summarise(std::vector<double> v) {
  TimingSummary s;
  s.samples = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(std::llround(q * static_cast<double>(v.size() - 1))))];
  };
  s.p50_us = at(0.5);
  s.p99_us = at(0.99);
  s.max_us = v.back();
  return s;
}
}  // namespace

TimingSummary LoopStats::compute() const {
  return summarise({compute_.begin(), compute_.begin() + static_cast<std::ptrdiff_t>(std::min(count_, compute_.size()))});
}
TimingSummary LoopStats::jitter() const {
  return summarise({jitter_.begin(), jitter_.begin() + static_cast<std::ptrdiff_t>(std::min(count_, jitter_.size()))});
}

}  // namespace intentguide::runtime
