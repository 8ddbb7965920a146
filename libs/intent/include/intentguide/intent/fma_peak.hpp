#pragma once
// Measured single-core FP32 FMA throughput: independent accumulator chains, wide enough to
// hide the FMA latency, in the widest vectors the compiler targets (-march=native).

namespace intentguide::intent {

/// Returns G multiply-adds per second (1 FMA = 1 multiply-add) on the calling core.
double measureFmaPeakGflops();

}  // namespace intentguide::intent
