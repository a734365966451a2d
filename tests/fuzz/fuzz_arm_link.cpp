// SPDX-License-Identifier: Apache-2.0
// The arm link (drivers/servo/arm_link_protocol.hpp): any bytes from the servo microcontroller's
// UART into ArmLinkParser. Every frame it gives must stand in the input as it would be sent
// (serialize() of its type, seq and payload), in order and not overlapping the previous one; the
// two messages decode only at their own type and length and re-serialize to the same frame.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/servo/arm_link_protocol.hpp"
#include "tests/fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace swiftlet::drivers::servo;
  const std::span<const uint8_t> bytes(data, size);
  ArmLinkParser parser;
  uint64_t frames = 0;
  size_t from = 0;  // the previous frame ended at or after this
  parser.feed(bytes, [&](const ArmFrame& f) {
    FUZZ_CHECK(f.len <= kMaxPayload);
    std::array<uint8_t, kMaxFrame> wire{};
    const size_t n = serialize(f.type, f.seq, std::span<const uint8_t>(f.payload.data(), f.len), wire);
    FUZZ_CHECK(n == kHeaderLength + f.len + kCrcLength);
    const auto at = std::search(bytes.begin() + static_cast<std::ptrdiff_t>(from), bytes.end(), wire.begin(),
                                wire.begin() + static_cast<std::ptrdiff_t>(n));
    FUZZ_CHECK(at != bytes.end());
    from = static_cast<size_t>(at - bytes.begin()) + n;

    std::array<uint8_t, kMaxFrame> again{};
    ArmTarget target;
    ArmFeedback feedback;
    const bool is_target = decode(f, target), is_feedback = decode(f, feedback);
    FUZZ_CHECK(is_target == (f.type == kTypeArmTarget && f.len == kArmTargetLength));
    FUZZ_CHECK(is_feedback == (f.type == kTypeArmFeedback && f.len == kArmFeedbackLength));
    if (is_target) FUZZ_CHECK(serialize(target, f.seq, again) == n && std::equal(wire.begin(), wire.begin() + n, again.begin()));
    if (is_feedback) FUZZ_CHECK(serialize(feedback, f.seq, again) == n && std::equal(wire.begin(), wire.begin() + n, again.begin()));
    ++frames;
  });
  FUZZ_CHECK(parser.stats().frames == frames);
  return 0;
}
