// SPDX-License-Identifier: Apache-2.0
// Channel and Wakeup: FIFO order, exact push/drop accounting at a full queue, pop_latest, the
// wake-up generation, and a two-thread stress in which the consumer must see exactly the
// messages whose push succeeded, in order (DESIGN §3: a full queue drops, never blocks).
#include "core/channel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "core/msg/header.hpp"
#include "core/msg/imu_sample.hpp"
#include "core/wakeup.hpp"

namespace swiftlet {
namespace {

struct SeqMsg {
  msg::Header header;
  double payload = 0.0;
};

SeqMsg make(uint64_t seq) {
  SeqMsg m;
  m.header.seq = seq;
  m.payload = static_cast<double>(seq) * 0.5;
  return m;
}

TEST(ChannelTest, NameAndCapacity) {
  Channel<SeqMsg> ch("imu->ekf", 7);
  EXPECT_EQ(ch.name(), "imu->ekf");
  EXPECT_EQ(ch.capacity(), 7u);
  EXPECT_TRUE(ch.empty());
  EXPECT_EQ(ch.pushed(), 0u);
  EXPECT_EQ(ch.dropped(), 0u);
}

TEST(ChannelTest, PopReturnsMessagesInPushOrder) {
  Channel<SeqMsg> ch("c", 8);
  for (uint64_t i = 0; i < 5; ++i) ASSERT_TRUE(ch.push(make(10 + i)));
  EXPECT_FALSE(ch.empty());
  SeqMsg out;
  for (uint64_t i = 0; i < 5; ++i) {
    ASSERT_TRUE(ch.pop(out));
    EXPECT_EQ(out.header.seq, 10 + i);
    EXPECT_DOUBLE_EQ(out.payload, static_cast<double>(10 + i) * 0.5);
  }
  EXPECT_FALSE(ch.pop(out));
  EXPECT_TRUE(ch.empty());
}

TEST(ChannelTest, FullQueueDropsAndCountsExactly) {
  constexpr size_t kCap = 4;
  Channel<SeqMsg> ch("c", kCap);
  // Exactly `capacity` messages fit.
  for (uint64_t i = 0; i < kCap; ++i) EXPECT_TRUE(ch.push(make(i))) << "push " << i;
  for (uint64_t i = 0; i < 3; ++i) EXPECT_FALSE(ch.push(make(100 + i)));
  EXPECT_EQ(ch.pushed(), kCap);
  EXPECT_EQ(ch.dropped(), 3u);
  // The dropped messages never appear; the queued ones are intact.
  SeqMsg out;
  for (uint64_t i = 0; i < kCap; ++i) {
    ASSERT_TRUE(ch.pop(out));
    EXPECT_EQ(out.header.seq, i);
  }
  EXPECT_FALSE(ch.pop(out));
  // Space again after draining.
  EXPECT_TRUE(ch.push(make(7)));
  EXPECT_EQ(ch.pushed(), kCap + 1);
  EXPECT_EQ(ch.dropped(), 3u);
}

TEST(ChannelTest, PopLatestReturnsNewestAndDrains) {
  Channel<SeqMsg> ch("c", 16);
  SeqMsg out = make(999);
  EXPECT_FALSE(ch.pop_latest(out));
  EXPECT_EQ(out.header.seq, 999u);  // untouched when nothing waited
  for (uint64_t i = 1; i <= 6; ++i) ASSERT_TRUE(ch.push(make(i)));
  ASSERT_TRUE(ch.pop_latest(out));
  EXPECT_EQ(out.header.seq, 6u);
  EXPECT_TRUE(ch.empty());
  EXPECT_FALSE(ch.pop(out));
  ASSERT_TRUE(ch.push(make(42)));
  ASSERT_TRUE(ch.pop_latest(out));
  EXPECT_EQ(out.header.seq, 42u);
}

// Every message in core/msg has Eigen members (whose copies are not noexcept in Eigen 3.4).
TEST(ChannelTest, CarriesEigenMessages) {
  Channel<msg::ImuSample> ch("imu", 2);
  msg::ImuSample s;
  s.header.seq = 3;
  s.f_B = Eigen::Vector3d(0.1, -0.2, 9.81);
  s.omega_B = Eigen::Vector3d(1.0, 2.0, 3.0);
  ASSERT_TRUE(ch.push(s));
  msg::ImuSample out;
  ASSERT_TRUE(ch.pop(out));
  EXPECT_EQ(out.header.seq, 3u);
  EXPECT_EQ(out.f_B, s.f_B);
  EXPECT_EQ(out.omega_B, s.omega_B);
}

TEST(ChannelTest, WakeupGenerationCountsSuccessfulPushesOnly) {
  Wakeup w;
  Channel<SeqMsg> ch("c", 2);
  EXPECT_TRUE(ch.push(make(0)));  // before wiring: no wakeup attached
  EXPECT_EQ(w.generation(), 0u);
  ch.set_wakeup(&w);
  EXPECT_TRUE(ch.push(make(1)));
  EXPECT_EQ(w.generation(), 1u);
  EXPECT_FALSE(ch.push(make(2)));  // full: a drop must not wake the consumer
  EXPECT_EQ(w.generation(), 1u);
  SeqMsg out;
  ASSERT_TRUE(ch.pop(out));
  EXPECT_EQ(w.generation(), 1u);  // popping does not notify
  EXPECT_TRUE(ch.push(make(3)));
  EXPECT_EQ(w.generation(), 2u);
}

TEST(ChannelTest, TwoChannelsShareOneWakeup) {
  Wakeup w;
  Channel<SeqMsg> a("a", 4);
  Channel<SeqMsg> b("b", 4);
  a.set_wakeup(&w);
  b.set_wakeup(&w);
  a.push(make(1));
  b.push(make(2));
  b.push(make(3));
  EXPECT_EQ(w.generation(), 3u);
}

TEST(WakeupTest, WaitReturnsAtOnceWhenGenerationMoved) {
  Wakeup w;
  const uint32_t seen = w.generation();
  w.notify();
  w.wait(seen);  // must not block
  EXPECT_EQ(w.generation(), seen + 1);
}

TEST(WakeupTest, NotifyFromAnotherThreadWakesWaiter) {
  Wakeup w;
  std::atomic<bool> woke{false};
  const uint32_t seen = w.generation();
  std::thread waiter([&] {
    while (w.generation() == seen) w.wait(seen);
    woke.store(true);
  });
  w.notify();
  waiter.join();
  EXPECT_TRUE(woke.load());
  EXPECT_EQ(w.generation(), seen + 1);
}

// Producer pushes seq 0..N-1 and remembers which pushes failed; the consumer must receive
// exactly the successful ones, strictly increasing, with every gap made of dropped seqs.
TEST(ChannelTest, TwoThreadStressAccountsForEveryMessage) {
  constexpr uint64_t kAttempts = 200'000;
  constexpr size_t kCap = 64;
  Channel<SeqMsg> ch("stress", kCap);
  Wakeup w;
  ch.set_wakeup(&w);
  std::vector<char> push_ok(kAttempts, 0);
  std::vector<uint64_t> received;
  received.reserve(kAttempts);
  std::atomic<bool> consumer_go{false};
  std::atomic<bool> producer_done{false};

  std::thread consumer([&] {
    while (!consumer_go.load(std::memory_order_acquire)) std::this_thread::yield();
    SeqMsg m;
    for (;;) {
      const bool done = producer_done.load(std::memory_order_acquire);
      bool any = false;
      while (ch.pop(m)) {
        received.push_back(m.header.seq);
        any = true;
      }
      if (done && !any) break;
      if (!any) std::this_thread::yield();
    }
  });

  uint64_t seq = 0;
  // Overfill before the consumer starts so the drop path is always exercised.
  for (; seq < kCap + 10; ++seq) push_ok[seq] = ch.push(make(seq)) ? 1 : 0;
  consumer_go.store(true, std::memory_order_release);
  for (; seq < kAttempts; ++seq) {
    push_ok[seq] = ch.push(make(seq)) ? 1 : 0;
    if (seq % 4096 == 0) std::this_thread::yield();  // let the consumer catch up at times
  }
  producer_done.store(true, std::memory_order_release);
  consumer.join();

  uint64_t ok_count = 0;
  for (char c : push_ok) ok_count += c ? 1 : 0;
  EXPECT_EQ(ch.pushed() + ch.dropped(), kAttempts);
  EXPECT_EQ(ch.pushed(), ok_count);
  EXPECT_GE(ch.dropped(), 10u);
  EXPECT_EQ(received.size(), ch.pushed());
  EXPECT_EQ(w.generation(), static_cast<uint32_t>(ch.pushed()));

  // Strictly increasing, and the seqs skipped between consecutive receipts are all drops.
  uint64_t gaps = 0;
  uint64_t expected_next = 0;
  bool order_ok = true;
  bool gaps_are_drops = true;
  for (uint64_t s : received) {
    if (s < expected_next) {
      order_ok = false;
      break;
    }
    for (uint64_t g = expected_next; g < s; ++g) gaps_are_drops = gaps_are_drops && push_ok[g] == 0;
    gaps += s - expected_next;
    if (push_ok[s] == 0) gaps_are_drops = false;  // a failed push must never be delivered
    expected_next = s + 1;
  }
  for (uint64_t g = expected_next; g < kAttempts; ++g) gaps_are_drops = gaps_are_drops && push_ok[g] == 0;
  gaps += kAttempts - expected_next;
  EXPECT_TRUE(order_ok);
  EXPECT_TRUE(gaps_are_drops);
  EXPECT_EQ(gaps, ch.dropped());
}

}  // namespace
}  // namespace swiftlet
