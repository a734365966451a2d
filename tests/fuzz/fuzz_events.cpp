// SPDX-License-Identifier: Apache-2.0
// Event-camera recordings (drivers/events/): any bytes as a file in memory, the format told from
// them as from a file (EVT 2.0 / 3.0 .raw behind a '%' header, AEDAT 4 behind "#!AER-DAT4.0").
// EventFile::open_memory, then read to the end or the first error in packets of odd sizes, with
// the IMU samples kept or dropped (by the input's length): a read delivers, ends or fails with an
// error inside the file (reading on past the end gives nothing); every event lies inside the
// geometry the file declares and has a polarity. Then the decoder alone, fed the same bytes in
// pieces of input-chosen sizes, as a file read in chunks or a camera link delivers them: the
// streaming contract (event_decoder.hpp) says any cut gives the same events, IMU samples, counters
// and error as one pass.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "drivers/events/aedat4_decoder.hpp"
#include "drivers/events/event_file.hpp"
#include "drivers/events/evt2_decoder.hpp"
#include "drivers/events/evt3_decoder.hpp"
#include "drivers/events/raw_header.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

using namespace swiftlet::drivers::events;
using swiftlet::msg::Event;

void read_file(std::span<const uint8_t> bytes) {
  EventFile file;
  if (!file.open_memory(bytes)) {
    FUZZ_CHECK(file.error().set() && file.error().offset <= bytes.size());
    return;
  }
  const Geometry g = file.info().geometry;
  std::array<Event, 257> events;
  std::array<CameraImuSample, 7> imu;
  const bool keep_imu = bytes.size() % 2 == 0;
  size_t total_imu = 0;
  for (;;) {
    ReadCount n;
    const bool ok = keep_imu ? file.read(events, imu, n) : file.read(events, n);
    total_imu += n.imu;  // a read that fails still hands over what it decoded before the error
    if (!ok) {
      FUZZ_CHECK(file.error().set() && file.error().offset <= bytes.size());
      break;
    }
    FUZZ_CHECK(n.events <= events.size() && n.imu <= (keep_imu ? imu.size() : 0));
    for (size_t i = 0; i < n.events; ++i) {
      if (g.width > 0) FUZZ_CHECK(events[i].x < g.width);
      if (g.height > 0) FUZZ_CHECK(events[i].y < g.height);
      FUZZ_CHECK(events[i].polarity == 1 || events[i].polarity == -1);
    }
    if (file.at_end()) break;  // what the last read gave is still to be used
    FUZZ_CHECK(n.events > 0 || n.imu > 0);  // true with nothing read only at the end
  }
  ReadCount after;
  FUZZ_CHECK(!file.at_end() || (file.read(events, after) && after.events == 0 && after.imu == 0));
  if (keep_imu) FUZZ_CHECK(total_imu == file.imu_samples());
}

// The decoder the file's first bytes call for, and where its stream starts; nullptr for none.
std::unique_ptr<EventDecoder> decoder_for(std::span<const uint8_t> bytes, size_t& start) {
  start = 0;
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (text.starts_with("#!AER-DAT4.0")) return std::make_unique<Aedat4Decoder>();
  if (!text.starts_with("%")) return nullptr;
  RawHeader header;
  EventError error;
  if (parse_raw_header(bytes, true, header, error) != HeaderParse::Done) return nullptr;
  start = header.length;
  if (header.format == EventFormat::Evt3) return std::make_unique<Evt3Decoder>(header.geometry, header.length);
  return std::make_unique<Evt2Decoder>(header.geometry, header.length);
}

struct Decoded {
  std::vector<Event> events;
  std::vector<CameraImuSample> imu;
  bool finished = false;
  bool failed = false;
  uint64_t error_offset = 0;
  DecodeCounters counters;
};

// Feeds `stream` to `d` in pieces (sizes from `cuts`, 1..256; all at once without cuts), taking
// what each piece gives with small outputs, then finish().
Decoded decode_in_pieces(EventDecoder& d, std::span<const uint8_t> stream, std::span<const uint8_t> cuts) {
  Decoded out;
  std::array<Event, 61> events;
  std::array<CameraImuSample, 5> imu;
  size_t k = 0;
  while (!d.failed()) {
    const size_t n = cuts.empty() ? stream.size() : std::min<size_t>(stream.size(), 1 + cuts[k++ % cuts.size()]);
    std::span<const uint8_t> piece = stream.first(n);
    stream = stream.subspan(n);
    for (;;) {  // until the piece is used and nothing more waits in the decoder
      const DecodeStep step = d.decode(piece, events, imu);
      piece = piece.subspan(step.consumed);
      out.events.insert(out.events.end(), events.begin(), events.begin() + static_cast<std::ptrdiff_t>(step.events));
      out.imu.insert(out.imu.end(), imu.begin(), imu.begin() + static_cast<std::ptrdiff_t>(step.imu));
      if (d.failed()) break;
      const bool progress = step.consumed > 0 || step.events > 0 || step.imu > 0;
      FUZZ_CHECK(progress || piece.empty());  // room in both outputs: the decoder must move on
      if (!progress) break;
    }
    if (stream.empty()) break;
  }
  if (!d.failed()) out.finished = d.finish();
  out.failed = d.failed();
  out.error_offset = d.error().offset;
  out.counters = d.counters();
  return out;
}

bool same_events(const std::vector<Event>& a, const std::vector<Event>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].t_ns != b[i].t_ns || a[i].x != b[i].x || a[i].y != b[i].y || a[i].polarity != b[i].polarity) return false;
  }
  return true;
}

bool same_imu(const std::vector<CameraImuSample>& a, const std::vector<CameraImuSample>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    // Bit for bit: a file's floats may be NaN.
    if (a[i].t_ns != b[i].t_ns || std::memcmp(a[i].f_I.data(), b[i].f_I.data(), 3 * sizeof(double)) != 0 ||
        std::memcmp(a[i].omega_I.data(), b[i].omega_I.data(), 3 * sizeof(double)) != 0) {
      return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> bytes(data, size);
  read_file(bytes);

  size_t start = 0;
  std::unique_ptr<EventDecoder> whole = decoder_for(bytes, start);
  if (whole == nullptr) return 0;
  std::unique_ptr<EventDecoder> cut = decoder_for(bytes, start);
  const std::span<const uint8_t> stream = bytes.subspan(start);
  const Decoded a = decode_in_pieces(*whole, stream, {});
  const Decoded b = decode_in_pieces(*cut, stream, bytes.last(std::min<size_t>(size, 16)));
  FUZZ_CHECK(same_events(a.events, b.events) && same_imu(a.imu, b.imu));
  FUZZ_CHECK(a.finished == b.finished && a.failed == b.failed && a.error_offset == b.error_offset);
  FUZZ_CHECK(a.counters.triggers == b.counters.triggers && a.counters.skipped_words == b.counters.skipped_words);
  return 0;
}
