#include <gtest/gtest.h>

#include <thread>

#include "intentguide/runtime/spsc_ring.hpp"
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

TEST(SpscRing, EveryValueArrivesOnceInOrderAndAFullRingCountsWhatItDrops) {
  SpscRing<long, 1024> ring;
  constexpr long kCount = 200000;
  long pushed_ok = 0;
  std::thread producer([&] {
    for (long i = 1; i <= kCount; ++i)
      while (!ring.push(i)) std::this_thread::yield();  // retried: nothing may be lost here
    pushed_ok = kCount;
  });
  long expect = 1, v = 0;
  while (expect <= kCount)
    if (ring.pop(v)) {
      ASSERT_EQ(v, expect) << "out of order or duplicated";
      ++expect;
    }
  producer.join();
  EXPECT_EQ(pushed_ok, kCount);
  EXPECT_FALSE(ring.pop(v));
  SpscRing<int, 4> small;
  for (int i = 0; i < 6; ++i) (void)small.push(i);
  EXPECT_EQ(small.dropped(), 2);
  int x = -1;
  ASSERT_TRUE(small.pop(x));
  EXPECT_EQ(x, 0) << "the oldest stays; the newest are refused";
}
