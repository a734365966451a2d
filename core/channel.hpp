// SPDX-License-Identifier: Apache-2.0
// Channel: one producer, one consumer, over boost::lockfree::spsc_queue (DESIGN §3). A full
// queue never blocks: the push fails and the drop is counted. Memory is allocated once, at
// wiring. Consumers wanting "latest value" use pop_latest(). Messages must be trivially
// destructible and carry no heap memory; Eigen fixed-size members are fine (they are not
// *trivially copyable* in Eigen 3.4, which DESIGN asked for, but copying them is a plain memberwise
// copy with no allocation, which is what matters for the real-time path).
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <type_traits>

#include <boost/lockfree/spsc_queue.hpp>

#include "core/wakeup.hpp"

namespace swiftlet {

class ChannelBase {
 public:
  explicit ChannelBase(std::string name) : name_(std::move(name)) {}
  virtual ~ChannelBase() = default;
  ChannelBase(const ChannelBase&) = delete;
  ChannelBase& operator=(const ChannelBase&) = delete;

  const std::string& name() const { return name_; }
  uint64_t pushed() const { return pushed_.load(std::memory_order_relaxed); }
  uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  virtual size_t capacity() const = 0;
  // A message lost before it reached the queue (e.g. no buffer for a frame copy): counted as a drop.
  void note_dropped() { dropped_.fetch_add(1, std::memory_order_relaxed); }
  // Wakes `w` on every successful push; set at wiring, before any task runs.
  void set_wakeup(Wakeup* w) { wakeup_ = w; }

 protected:
  void count_push(bool ok) {
    if (ok) {
      pushed_.fetch_add(1, std::memory_order_relaxed);
      if (wakeup_ != nullptr) wakeup_->notify();
    } else {
      dropped_.fetch_add(1, std::memory_order_relaxed);
    }
  }

 private:
  std::string name_;
  std::atomic<uint64_t> pushed_{0};
  std::atomic<uint64_t> dropped_{0};
  Wakeup* wakeup_ = nullptr;
};

template <class T>
class Channel final : public ChannelBase {
  static_assert(std::is_trivially_destructible_v<T>, "channel messages must not own resources");
  static_assert(std::is_copy_assignable_v<T> && std::is_default_constructible_v<T>, "channel messages are values");

 public:
  Channel(std::string name, size_t capacity) : ChannelBase(std::move(name)), queue_(capacity), capacity_(capacity) {}

  // Producer side. Returns false (and counts a drop) when the consumer has fallen behind.
  bool push(const T& msg) {
    const bool ok = queue_.push(msg);
    count_push(ok);
    return ok;
  }

  // Consumer side.
  bool pop(T& out) { return queue_.pop(out); }
  bool empty() const { return queue_.read_available() == 0; }
  // Drains the queue and keeps the newest message; false if nothing was waiting.
  bool pop_latest(T& out) {
    bool any = false;
    while (queue_.pop(out)) any = true;
    return any;
  }
  size_t capacity() const override { return capacity_; }

 private:
  boost::lockfree::spsc_queue<T> queue_;
  size_t capacity_;
};

}  // namespace swiftlet
