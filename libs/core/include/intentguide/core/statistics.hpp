#pragma once
// Bootstrap intervals for figures computed over items (trials, trial pairs): how much of a
// measured difference the choice of items can explain.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace intentguide {

/// A statistic and its 95 % interval.
struct Interval {
  double value{0.0};  ///< the statistic on the items as they are
  double lo{0.0};     ///< 2.5 % percentile of the bootstrap draws
  double hi{0.0};     ///< 97.5 % percentile
  /// +1 if the interval lies above 0, −1 if below, 0 if it holds 0.
  [[nodiscard]] int sign() const noexcept { return lo > 0 ? 1 : hi < 0 ? -1 : 0; }
};

/// Percentile bootstrap over `items` items: `statistic(counts)` computes the figure from how
/// many times each item is drawn (counts[i]; all 1 for the items as they are), so paired data
/// (two methods on the same trial, a trial with and without guidance) stay paired. `resamples`
/// draws of `items` items with replacement; deterministic for a seed (core/rng.hpp). With no
/// items or no resamples the interval is the value itself.
[[nodiscard]] Interval bootstrapInterval(std::size_t items,
                                         const std::function<double(const std::vector<int>& counts)>& statistic,
                                         int resamples = 2000, std::uint64_t seed = 1);

/// Σ counts[i]·num[i] / Σ counts[i]·den[i] (0 when the denominator is 0): a pooled ratio over items.
[[nodiscard]] double pooledRatio(const std::vector<int>& counts, const std::vector<double>& num, const std::vector<double>& den);

}  // namespace intentguide
