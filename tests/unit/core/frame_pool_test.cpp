// SPDX-License-Identifier: Apache-2.0
// Frames go producer → consumer through the pool without copies; the consumer's take_latest
// hands older frames back; a producer without a free slot drops and counts.
#include "core/frame_pool.hpp"

#include <gtest/gtest.h>

namespace swiftlet {
namespace {

TEST(FramePool, HandsFramesOverAndRecyclesSlots) {
  FramePool pool(8, 4);
  uint32_t slots[FramePool::kSlots];
  for (uint32_t i = 0; i < FramePool::kSlots; ++i) {
    ASSERT_TRUE(pool.acquire(slots[i]));
    pool.data(slots[i])[0] = static_cast<uint8_t>(10 + i);
    msg::CameraFrame f;
    f.header.stamp_ns = i;
    f.slot = slots[i];
    pool.publish(f);
  }
  uint32_t extra = 0;
  EXPECT_FALSE(pool.acquire(extra));
  EXPECT_EQ(pool.dropped_no_slot(), 1u);
  msg::CameraFrame latest;
  ASSERT_TRUE(pool.take_latest(latest));
  EXPECT_EQ(latest.header.stamp_ns, 3);
  EXPECT_EQ(pool.data(latest.slot)[0], 13);
  // The three older frames went back; the newest is ours until released.
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(pool.acquire(extra));
  EXPECT_FALSE(pool.acquire(extra));
  pool.release(latest.slot);
  EXPECT_TRUE(pool.acquire(extra));
  EXPECT_FALSE(pool.take_latest(latest));
}

}  // namespace
}  // namespace swiftlet
