// SPDX-License-Identifier: Apache-2.0
// MCAP chunk compression, as the specification names it in a Chunk's `compression` field: ""
// (none), "zstd" (a Zstandard stream) and "lz4" (the LZ4 *frame* format). The chunk's
// uncompressed_size and uncompressed_crc describe the records before compression. libzstd and
// liblz4 do the work; decompression takes every size from the file as untrusted.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

struct ZSTD_CCtx_s;
struct LZ4F_cctx_s;

namespace swiftlet::mcap {

enum class Compression : uint8_t { None, Zstd, Lz4 };

// zstd level used when Writer::Options::compression_level is 0: fast enough for the recorder's
// low-priority thread (see BM_McapChunk in tests/bench/bench_mcap.cpp).
inline constexpr int kDefaultZstdLevel = 1;

// The chunk `compression` field for `c`: "", "zstd" or "lz4".
std::string_view compression_name(Compression c);
// The inverse; false for a name this reader does not know.
bool compression_from_name(std::string_view name, Compression& c);

// Compresses chunk records, keeping its codec contexts from one chunk to the next.
class Compressor {
 public:
  Compressor() = default;
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;
  ~Compressor();

  // Appends `in` compressed with `c` (one zstd frame or one LZ4 frame, both carrying the content
  // size) to `out`. `level`: 0 for the codec's fast default (zstd kDefaultZstdLevel, lz4 fast),
  // otherwise the zstd level or the LZ4 frame compression level (>= 3: LZ4 HC). None appends `in`.
  bool compress(Compression c, int level, std::string_view in, std::string& out, std::string& error);

 private:
  ZSTD_CCtx_s* zstd_ = nullptr;
  LZ4F_cctx_s* lz4_ = nullptr;
};

// Decompresses `in` (`size` bytes) into `out`, which must come out exactly `uncompressed_size`
// bytes long. The size comes from the file and is not trusted: `out` grows only as the codec
// produces data, so a garbage size cannot make it allocate more than the data holds. false with
// a message (no offset: the caller knows where the chunk is) for a damaged or truncated stream,
// trailing bytes, or a size mismatch. None is not accepted here (there is nothing to decode).
bool decompress(Compression c, const uint8_t* in, size_t size, uint64_t uncompressed_size, std::vector<uint8_t>& out,
                std::string& error);

}  // namespace swiftlet::mcap
