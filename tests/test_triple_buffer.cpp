// core::TripleBuffer: the reader always sees a whole, newest-or-recent value, never a torn one.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "core/triple_buffer.hpp"

using flowsculpt::core::TripleBuffer;

TEST(TripleBuffer, ReaderGetsNewestPublishedValue) {
  TripleBuffer<int> buf;
  EXPECT_FALSE(buf.acquire());
  buf.back() = 1;
  buf.publish();
  buf.back() = 2;
  buf.publish();
  ASSERT_TRUE(buf.acquire());
  EXPECT_EQ(buf.front(), 2);
  EXPECT_FALSE(buf.acquire());  // nothing new
  EXPECT_EQ(buf.front(), 2);
  buf.back() = 3;
  buf.publish();
  ASSERT_TRUE(buf.acquire());
  EXPECT_EQ(buf.front(), 3);
}

TEST(TripleBuffer, ConcurrentFramesAreNeverTornAndNeverGoBack) {
  // Each published frame is a vector filled with its sequence number.
  TripleBuffer<std::vector<int>> buf;
  constexpr int kFrames = 20000;
  std::thread writer([&] {
    for (int n = 1; n <= kFrames; ++n) {
      buf.back().assign(64, n);
      buf.publish();
    }
  });
  int last = 0;
  while (last < kFrames) {
    if (!buf.acquire()) continue;
    const std::vector<int>& f = buf.front();
    ASSERT_EQ(f.size(), 64u);
    for (int v : f) ASSERT_EQ(v, f[0]) << "torn frame";
    ASSERT_GT(f[0], last) << "went back in time";
    last = f[0];
  }
  writer.join();
  EXPECT_EQ(last, kFrames);
}
