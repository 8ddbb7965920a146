#pragma once
// A small, portable random number generator: the same seed gives the same stream on every
// compiler and standard library (std::*_distribution does not promise that), so simulated
// trial files are byte-identical across machines.
#include <cmath>
#include <cstdint>

namespace intentguide {

// 2 pi, spelled out: this header is also compiled as C++17 (the ROS node; ROS 1 messages need it).
inline constexpr double kTwoPi = 6.283185307179586476925;

/// SplitMix64 step, used to expand seeds and to derive independent per-trial seeds.
[[nodiscard]] constexpr std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

/// xoshiro256** (Blackman & Vigna) with Box-Muller normals. Real-time safe: no allocation,
/// no exceptions, no locks.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) noexcept {
    std::uint64_t s = seed;
    for (auto& w : state_) {
      s = splitmix64(s);
      w = s;
    }
  }

  [[nodiscard]] std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(state_[1] * 5U, 7) * 9U;
    const std::uint64_t t = state_[1] << 17U;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  /// Uniform in [0, 1).
  [[nodiscard]] double uniform() noexcept { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  [[nodiscard]] double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n) (n > 0).
  [[nodiscard]] int index(int n) noexcept { return static_cast<int>(uniform() * static_cast<double>(n)) % (n > 0 ? n : 1); }
  /// True with probability p.
  [[nodiscard]] bool bernoulli(double p) noexcept { return uniform() < p; }
  /// Normal(mean, stddev) by Box-Muller.
  [[nodiscard]] double normal(double mean = 0.0, double stddev = 1.0) noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return mean + stddev * spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(kTwoPi * u2);
    has_spare_ = true;
    return mean + stddev * r * std::cos(kTwoPi * u2);
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
  }
  std::uint64_t state_[4]{};
  double spare_{0.0};
  bool has_spare_{false};
};

}  // namespace intentguide
