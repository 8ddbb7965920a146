#include "intentguide/core/statistics.hpp"

#include <algorithm>
#include <cmath>

#include "intentguide/core/rng.hpp"

namespace intentguide {

Interval bootstrapInterval(std::size_t items, const std::function<double(const std::vector<int>& counts)>& statistic,
                           int resamples, std::uint64_t seed) {
  std::vector<int> counts(items, 1);
  Interval out;
  out.value = out.lo = out.hi = statistic(counts);
  if (items == 0 || resamples < 1) return out;
  Rng rng(seed);
  std::vector<double> draws(static_cast<std::size_t>(resamples));
  for (auto& d : draws) {
    std::fill(counts.begin(), counts.end(), 0);
    for (std::size_t i = 0; i < items; ++i) ++counts[static_cast<std::size_t>(rng.index(static_cast<int>(items)))];
    d = statistic(counts);
  }
  std::sort(draws.begin(), draws.end());
  const auto at = [&](double q) { return draws[static_cast<std::size_t>(std::lround(q * static_cast<double>(resamples - 1)))]; };
  out.lo = at(0.025);
  out.hi = at(0.975);
  return out;
}

double pooledRatio(const std::vector<int>& counts, const std::vector<double>& num, const std::vector<double>& den) {
  double n = 0, d = 0;
  for (std::size_t i = 0; i < counts.size() && i < num.size() && i < den.size(); ++i) {
    n += counts[i] * num[i];
    d += counts[i] * den[i];
  }
  return d != 0 ? n / d : 0.0;
}

}  // namespace intentguide
