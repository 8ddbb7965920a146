#include <gtest/gtest.h>

#include <vector>

#include "intentguide/core/statistics.hpp"

using namespace intentguide;

// The bootstrap of a share of 80 items, 20 of them 1: each draw's share is Binomial(80, 1/4)/80,
// whose 2.5 / 97.5 % quantiles are 13/80 and 28/80 (from the binomial CDF).
TEST(Statistics, BootstrapIntervalOfAShareFollowsTheBinomialLaw) {
  std::vector<double> ones(80, 0.0), all(80, 1.0);
  for (int i = 0; i < 20; ++i) ones[static_cast<std::size_t>(4 * i)] = 1.0;
  const auto share = [&](const std::vector<int>& counts) { return pooledRatio(counts, ones, all); };
  const Interval i = bootstrapInterval(80, share);
  EXPECT_DOUBLE_EQ(i.value, 0.25);
  EXPECT_NEAR(i.lo, 13.0 / 80, 1.01 / 80);
  EXPECT_NEAR(i.hi, 28.0 / 80, 1.01 / 80);
  EXPECT_EQ(i.sign(), 1);
  // Deterministic for a seed; another seed moves the ends by at most a draw or two.
  const Interval again = bootstrapInterval(80, share);
  EXPECT_EQ(again.lo, i.lo);
  EXPECT_EQ(again.hi, i.hi);
  const Interval other = bootstrapInterval(80, share, 2000, 7);
  EXPECT_NEAR(other.lo, i.lo, 2.01 / 80);
  EXPECT_NEAR(other.hi, i.hi, 2.01 / 80);
  // A statistic that no draw moves, no items, no draws: the interval is the value.
  const Interval constant = bootstrapInterval(80, [](const std::vector<int>&) { return -0.5; });
  EXPECT_EQ(constant.lo, -0.5);
  EXPECT_EQ(constant.hi, -0.5);
  EXPECT_EQ(constant.sign(), -1);
  const Interval none = bootstrapInterval(0, share);
  EXPECT_EQ(none.value, 0.0);
  EXPECT_EQ(none.sign(), 0);
  EXPECT_EQ(bootstrapInterval(80, share, 0).hi, 0.25);
  // pooledRatio weighs each item by its count; a zero denominator gives 0.
  EXPECT_DOUBLE_EQ(pooledRatio({2, 0, 1}, {1, 5, 3}, {2, 9, 4}), (2.0 + 3.0) / (4.0 + 4.0));
  EXPECT_EQ(pooledRatio({1, 1}, {1, 1}, {0, 0}), 0.0);
}
