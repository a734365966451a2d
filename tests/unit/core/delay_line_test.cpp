// SPDX-License-Identifier: Apache-2.0
// The injected-latency FIFO: messages come back in order exactly delay after their stamp, not
// before; a full line drops its oldest, counted.
#include <gtest/gtest.h>

#include "core/delay_line.hpp"
#include "core/msg/header.hpp"

namespace swiftlet {
namespace {

struct Stamped {
  msg::Header header;
  int value = 0;
};

Stamped at(int64_t stamp_ns, int value) {
  Stamped s;
  s.header.stamp_ns = stamp_ns;
  s.value = value;
  return s;
}

TEST(DelayLine, HandsMessagesBackInOrderExactlyTheDelayAfterTheirStamp) {
  DelayLine<Stamped> line(100, 8);
  line.push(at(10, 1));
  line.push(at(20, 2));
  Stamped out;
  EXPECT_FALSE(line.pop_due(109, out));
  ASSERT_TRUE(line.pop_due(110, out));
  EXPECT_EQ(out.value, 1);
  EXPECT_FALSE(line.pop_due(119, out));
  ASSERT_TRUE(line.pop_due(500, out));
  EXPECT_EQ(out.value, 2);
  EXPECT_FALSE(line.pop_due(500, out));
  EXPECT_EQ(line.pushed(), 2u);
  EXPECT_EQ(line.dropped(), 0u);
}

TEST(DelayLine, AFullLineDropsItsOldestAndCountsIt) {
  DelayLine<Stamped> line(100, 3);
  for (int i = 0; i < 5; ++i) line.push(at(i, i));
  EXPECT_EQ(line.size(), 3u);
  EXPECT_EQ(line.dropped(), 2u);
  Stamped out;
  ASSERT_TRUE(line.pop_due(1000, out));
  EXPECT_EQ(out.value, 2);  // 0 and 1 were dropped
}

}  // namespace
}  // namespace swiftlet
