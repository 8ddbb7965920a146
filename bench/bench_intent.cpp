// Intent engine benchmarks: one prediction of the thesis network (LSTM100-LSTM50-Dense20-
// Dense1) over N objects x 40 samples, plus the measured single-core FMA peak so the
// compute bound 2·macs/peak can be compared with the measured time.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "intentguide/intent/engine.hpp"
#include "intentguide/intent/fma_peak.hpp"

using namespace intentguide;
using namespace intentguide::intent;

namespace {

void BM_EngineForward(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Rng rng(1);
  auto net = std::make_shared<const Network>(randomThesisNetwork(rng, 2));
  InferenceEngine engine(net, n, 40);
  enableFlushToZero();
  std::vector<float> in(static_cast<std::size_t>(n) * 80), out(static_cast<std::size_t>(n));
  for (auto& v : in) v = static_cast<float>(rng.uniform(-1, 1));
  for (auto _ : state) {
    engine.forward(in.data(), n, 40, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  const double macs = static_cast<double>(net->multiplyAdds(40, n));
  state.counters["macs"] = macs;
  state.counters["GFMA/s"] = benchmark::Counter(macs, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_EngineForward)->Arg(1)->Arg(7)->Arg(50)->Unit(benchmark::kMicrosecond);

void BM_FmaPeak(benchmark::State& state) {
  double gflops = 0;
  for (auto _ : state) gflops = intent::measureFmaPeakGflops();
  state.counters["fma_peak_gflops"] = gflops;
}
BENCHMARK(BM_FmaPeak)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
