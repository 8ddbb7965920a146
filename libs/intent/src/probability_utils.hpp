#pragma once
// Helpers shared by the intent methods (private to the module). Real-time safe.
#include <algorithm>
#include <cmath>

#include "intentguide/intent/predictor.hpp"

namespace intentguide::intent::detail {

/// v ∝ exp(v), in place, stable.
inline void softmaxInPlace(double* v, int n) noexcept {
  double mx = v[0];
  for (int i = 1; i < n; ++i) mx = std::max(mx, v[i]);
  double s = 0;
  for (int i = 0; i < n; ++i) s += (v[i] = std::exp(v[i] - mx));
  for (int i = 0; i < n; ++i) v[i] /= s;
}

inline void uniform(double* v, int n) noexcept {
  for (int i = 0; i < n; ++i) v[i] = 1.0 / n;
}

/// The sample has `expected` objects and finite positions.
inline bool validSample(const Sample& s, int expected) noexcept {
  if (s.count != expected || s.count < 1 || !s.ee.allFinite()) return false;
  for (int k = 0; k < s.count; ++k)
    if (!s.objects[k].allFinite()) return false;
  return true;
}

/// The guard every method starts with: an invalid sample gives uniform probabilities and false.
inline bool acceptSample(const Sample& s, int expected, double* p) noexcept {
  if (validSample(s, expected)) return true;
  uniform(p, std::max(expected, 1));
  return false;
}

}  // namespace intentguide::intent::detail
