#include "intentguide/intent/fma_peak.hpp"

#include <chrono>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace intentguide::intent {

double measureFmaPeakGflops() {
#if defined(__AVX512F__)
  __m512 acc[12];
  for (int i = 0; i < 12; ++i) acc[i] = _mm512_set1_ps(0.001f * static_cast<float>(i));
  const __m512 va = _mm512_set1_ps(0.999999f), vb = _mm512_set1_ps(1e-7f);
  constexpr long kN = 4'000'000;
  const auto s0 = std::chrono::steady_clock::now();
  for (long it = 0; it < kN; ++it)
    for (int i = 0; i < 12; ++i) acc[i] = _mm512_fmadd_ps(acc[i], va, vb);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  alignas(64) float lanes[16];
  float sink = 0;
  for (int i = 0; i < 12; ++i) {
    _mm512_store_ps(lanes, acc[i]);
    for (float v : lanes) sink += v;
  }
  volatile float keep = sink;  // the result must be observed
  (void)keep;
  return static_cast<double>(kN) * 12 * 16 / secs * 1e-9;
#else
  constexpr int kLanes = 16 * 12;  // 12 independent vectors of 16 floats
  alignas(64) float acc[kLanes];
  for (int i = 0; i < kLanes; ++i) acc[i] = 0.001f * static_cast<float>(i);
  const float a = 0.999999f, b = 1e-7f;
  constexpr long kIters = 2'000'000;
  const auto t0 = std::chrono::steady_clock::now();
  for (long it = 0; it < kIters; ++it) {
#pragma GCC unroll 4
    for (int i = 0; i < kLanes; ++i) acc[i] = acc[i] * a + b;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  volatile float keep = acc[0];
  (void)keep;
  return static_cast<double>(kIters) * kLanes / s * 1e-9;
#endif
}

}  // namespace intentguide::intent
