// SPDX-License-Identifier: Apache-2.0
// Camera frames between a producer (a camera driver, or the sim's renderer) and a consumer (a
// detector task) without copying or allocating: kSlots image buffers allocated once, and two SPSC
// channels of slot indices — free slots back to the producer, filled frames to the consumer. A
// producer with no free slot drops the frame (counted on the filled channel); a consumer that
// takes only the newest frame hands every older one straight back.
#pragma once
#include <cstdint>
#include <vector>

#include "core/channel.hpp"
#include "core/msg/header.hpp"

namespace swiftlet {

namespace msg {
// A filled frame: which slot holds it, stamped with its capture (mid-exposure) time.
struct CameraFrame {
  Header header;
  uint32_t slot = 0;
  int32_t width = 0;
  int32_t height = 0;
  int32_t stride = 0;
};
}  // namespace msg

class FramePool {
 public:
  static constexpr uint32_t kSlots = 4;

  FramePool(int width, int height)
      : width_(width), height_(height), free_("frames:free", kSlots), filled_("frames:filled", kSlots) {
    for (auto& b : buffers_) b.assign(static_cast<size_t>(width) * static_cast<size_t>(height), 0);
    for (uint32_t i = 0; i < kSlots; ++i) free_.push(i);
  }
  int width() const { return width_; }
  int height() const { return height_; }
  uint8_t* data(uint32_t slot) { return buffers_[slot].data(); }
  const uint8_t* data(uint32_t slot) const { return buffers_[slot].data(); }

  // Producer side.
  bool acquire(uint32_t& slot) {
    if (free_.pop(slot)) return true;
    ++dropped_no_slot_;
    return false;
  }
  void publish(const msg::CameraFrame& frame) { filled_.push(frame); }

  // Consumer side: the newest filled frame; older ones are released unseen.
  bool take_latest(msg::CameraFrame& out) {
    msg::CameraFrame f;
    bool any = false;
    while (filled_.pop(f)) {
      if (any) release(out.slot);
      out = f;
      any = true;
    }
    return any;
  }
  // Consumer side, every frame in order (the recorder's copies).
  bool take_next(msg::CameraFrame& out) { return filled_.pop(out); }
  void release(uint32_t slot) { free_.push(slot); }

  bool empty() const { return filled_.empty(); }
  const ChannelBase& filled_channel() const { return filled_; }
  Channel<msg::CameraFrame>& filled() { return filled_; }
  uint64_t dropped_no_slot() const { return dropped_no_slot_; }

 private:
  int width_, height_;
  std::vector<uint8_t> buffers_[kSlots];
  Channel<uint32_t> free_;
  Channel<msg::CameraFrame> filled_;
  uint64_t dropped_no_slot_ = 0;
};

}  // namespace swiftlet
