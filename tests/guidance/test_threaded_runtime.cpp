#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "intentguide/runtime/threaded_runtime.hpp"
#include "intentguide/runtime/triple_buffer.hpp"

using namespace intentguide;
using namespace intentguide::runtime;

TEST(TripleBuffer, ReaderSeesOnlyNewerCompleteValues) {
  struct Pair {
    long a{0}, b{0};
  };
  TripleBuffer<Pair> buf;
  std::thread writer([&] {
    for (long i = 1; i <= 200000; ++i) buf.write({i, -i});
  });
  // Whatever the interleaving, every fresh read is complete and strictly newer, and the
  // last value written is eventually read.
  long last = 0, reads = 0;
  while (last < 200000) {
    if (!buf.update()) continue;
    const Pair& p = buf.latest();
    ASSERT_EQ(p.a, -p.b) << "torn value";
    ASSERT_GT(p.a, last) << "not newer than the previous read";
    last = p.a;
    ++reads;
  }
  writer.join();
  EXPECT_FALSE(buf.update()) << "nothing fresh after the last value";
  EXPECT_EQ(buf.latest().a, 200000);
  EXPECT_GE(reads, 1);
}

TEST(ThreadedRuntime, GuidesAtItsRateAndStopsPushingWhenTheEeStreamStops) {
  RuntimeConfig cfg;
  cfg.control.shaping.confidence_scaling = false;
  ThreadedRuntime rt(intent::makeBayes(), cfg);
  rt.start(3);
  InputSnapshot in;
  in.count = 3;
  in.objects[0] = {0.6, -0.2, 0.05};
  in.objects[1] = {0.6, 0.3, 0.05};
  in.objects[2] = {0.4, 0.45, 0.05};
  in.clutch = true;
  const Eigen::Vector3d start(0.25, 0.1, 0.3);
  const auto t0 = std::chrono::steady_clock::now();
  Eigen::Vector3d ee = start;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(400)) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ee = start + (in.objects[0] - start) * (s / 0.8);
    in.ee_position = ee;
    in.ee_stamp = rt.now();
    rt.setInputs(in);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const ControlOutput out = rt.latestOutput();
  EXPECT_EQ(out.goal, 0);
  EXPECT_EQ(out.fault, Fault::None);
  EXPECT_GT(out.force.normalized().dot((in.objects[0] - ee).normalized()), 0.95);
  // The EE stream stops: after the 50 ms timeout the force is zero within 10 ms.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(rt.latestOutput().force.norm(), 0.0);
  EXPECT_EQ(rt.latestOutput().fault, Fault::StaleEe);
  rt.stop();
  const std::size_t n = rt.guidanceStats().count();
  // About 1 kHz for 0.5 s; a loaded CI machine may skip periods (a skipped period is not
  // made up in a burst), so only the order of magnitude is asserted here: timing figures
  // come from `intentguide bench`.
  EXPECT_GT(n, 100u);
  EXPECT_LT(n, 600u) << "never faster than the configured rate";
  EXPECT_GT(rt.predictionStats().count(), 10u);
  EXPECT_GT(rt.guidanceStats().compute().p50_us, 0.0);
}
