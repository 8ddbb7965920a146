// Robot kinematics benchmarks: FK, Jacobian, and IK on 1,000 random reachable poses (seeded
// near the answer as in teleoperation tracking, and from random seeds with restarts).
// Counters: success rate; time per solve is Google Benchmark's own.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <numbers>
#include <vector>

#include "intentguide/core/rng.hpp"
#include "intentguide/robot/ur5.hpp"

using namespace intentguide;
using namespace intentguide::robot;

namespace {

struct Case {
  Pose target;
  Joints near_seed, random_seed;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> c = [] {
    Ur5Kinematics kin;
    Rng rng(2024);
    std::vector<Case> out;
    while (out.size() < 1000) {
      Joints q, r;
      for (int i = 0; i < kJoints; ++i) {
        q[i] = rng.uniform(-std::numbers::pi, std::numbers::pi);
        r[i] = rng.uniform(-std::numbers::pi, std::numbers::pi);
      }
      Joints near = q;
      for (int i = 0; i < kJoints; ++i) near[i] += rng.uniform(-0.05, 0.05);
      out.push_back({kin.fk(q), near, r});
    }
    return out;
  }();
  return c;
}

void BM_Fk(benchmark::State& state) {
  Ur5Kinematics kin;
  const auto& c = cases();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(kin.fk(c[i++ % c.size()].near_seed));
}
BENCHMARK(BM_Fk);

void BM_Jacobian(benchmark::State& state) {
  Ur5Kinematics kin;
  const auto& c = cases();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(kin.manipulability(c[i++ % c.size()].near_seed));
}
BENCHMARK(BM_Jacobian);

// One iteration = one IK solve; success rate over the 1,000 poses.
void ikBench(benchmark::State& state, bool near, int restarts) {
  Ur5Kinematics kin;
  const auto& c = cases();
  std::size_t i = 0, ok = 0, n = 0;
  Joints sol;
  std::vector<double> us;
  us.reserve(c.size());
  for (auto _ : state) {
    const Case& k = c[i++ % c.size()];
    const auto t0 = std::chrono::steady_clock::now();
    ok += kin.ik(k.target, near ? k.near_seed : k.random_seed, sol, restarts) == IkResult::Success ? 1 : 0;
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    ++n;
  }
  std::nth_element(us.begin(), us.begin() + static_cast<std::ptrdiff_t>(us.size() / 2), us.end());
  state.counters["success_rate"] = static_cast<double>(ok) / static_cast<double>(n);
  state.counters["median_us"] = us[us.size() / 2];
}
void BM_IkNearSeed(benchmark::State& s) { ikBench(s, true, 0); }
void BM_IkRandomSeed(benchmark::State& s) { ikBench(s, false, 0); }
void BM_IkRandomSeed5Restarts(benchmark::State& s) { ikBench(s, false, 5); }
BENCHMARK(BM_IkNearSeed)->Iterations(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkRandomSeed)->Iterations(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkRandomSeed5Restarts)->Iterations(1000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
