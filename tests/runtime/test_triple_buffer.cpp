#include <gtest/gtest.h>

#include <thread>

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
