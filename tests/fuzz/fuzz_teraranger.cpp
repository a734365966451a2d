// SPDX-License-Identifier: Apache-2.0
// The TeraRanger Evo's binary output (drivers/rangefinder/teraranger_evo.hpp): any bytes from
// the serial port into EvoParser. Each reading must be the four input bytes that end where the
// parser says: 'T', the big-endian distance it reports, their CRC-8; and the reading's kind is
// the distance's (the reserved values).
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/rangefinder/teraranger_evo.hpp"
#include "tests/fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace swiftlet::drivers::rangefinder;
  const std::span<const uint8_t> bytes(data, size);
  EvoParser parser;
  uint64_t readings = 0;
  size_t last_end = 0;
  parser.feed(bytes, [&](const EvoReading& r, size_t i) {
    FUZZ_CHECK(i + 1 >= kEvoFrameLength && i + 1 - kEvoFrameLength >= last_end);
    const auto frame = bytes.subspan(i + 1 - kEvoFrameLength, kEvoFrameLength);
    FUZZ_CHECK(frame[0] == kEvoHeader && evo_crc8(frame.first(3)) == frame[3]);
    FUZZ_CHECK(r.distance_mm == ((frame[1] << 8) | frame[2]));
    FUZZ_CHECK(r.kind == evo_reading(r.distance_mm).kind);
    FUZZ_CHECK(evo_frame(r.distance_mm)[3] == frame[3]);
    last_end = i + 1;
    ++readings;
  });
  const EvoParser::Stats& s = parser.stats();
  FUZZ_CHECK(s.frames == readings && s.frames * kEvoFrameLength + s.bytes_skipped <= size);
  return 0;
}
