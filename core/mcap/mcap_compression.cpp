// SPDX-License-Identifier: Apache-2.0
// MCAP chunk compression (see mcap_compression.hpp) with libzstd and liblz4's frame API.
#include "core/mcap/mcap_compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <memory>

namespace swiftlet::mcap {
namespace {

// First output allocation: the declared size (+1 to see a stream that decodes to more), but no
// more than a generous multiple of the input, so a garbage size costs nothing until data shows up.
size_t initial_capacity(size_t in_size, uint64_t limit) {
  const uint64_t guess = std::max<uint64_t>(static_cast<uint64_t>(in_size) * 16, 1u << 20);
  return static_cast<size_t>(std::min(limit, guess));
}

// Doubles `out` towards `limit`; false once it is there (the stream holds more than declared).
bool grow(std::vector<uint8_t>& out, uint64_t limit) {
  if (out.size() >= limit) return false;
  out.resize(static_cast<size_t>(std::min<uint64_t>(limit, static_cast<uint64_t>(out.size()) * 2)));
  return true;
}

std::string too_large(uint64_t uncompressed_size) {
  return "decompresses to more than its uncompressed_size of " + std::to_string(uncompressed_size) + " bytes";
}

bool decompress_zstd(const uint8_t* in, size_t size, uint64_t limit, std::vector<uint8_t>& out, std::string& error) {
  std::unique_ptr<ZSTD_DCtx, size_t (*)(ZSTD_DCtx*)> d(ZSTD_createDCtx(), ZSTD_freeDCtx);
  if (!d) {
    error = "zstd: cannot create a decompression context";
    return false;
  }
  ZSTD_inBuffer ib{in, size, 0};
  ZSTD_outBuffer ob{out.data(), out.size(), 0};
  for (;;) {
    ob.dst = out.data();
    ob.size = out.size();
    const size_t in_before = ib.pos, out_before = ob.pos;
    const size_t ret = ZSTD_decompressStream(d.get(), &ob, &ib);
    if (ZSTD_isError(ret)) {
      error = std::string("zstd: ") + ZSTD_getErrorName(ret);
      return false;
    }
    if (ret == 0 && ib.pos == ib.size) break;  // every frame decoded and flushed
    if (ob.pos == ob.size) {
      if (!grow(out, limit)) {
        error = too_large(limit - 1);
        return false;
      }
    } else if (ib.pos == ib.size) {
      error = "zstd: the compressed data ends inside a frame";
      return false;
    } else if (ib.pos == in_before && ob.pos == out_before) {
      error = "zstd: no progress";
      return false;
    }
  }
  out.resize(ob.pos);
  return true;
}

bool decompress_lz4(const uint8_t* in, size_t size, uint64_t limit, std::vector<uint8_t>& out, std::string& error) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
    error = "lz4: cannot create a decompression context";
    return false;
  }
  std::unique_ptr<LZ4F_dctx, LZ4F_errorCode_t (*)(LZ4F_dctx*)> d(raw, LZ4F_freeDecompressionContext);
  size_t in_pos = 0, out_pos = 0;
  for (;;) {
    size_t src_n = size - in_pos, dst_n = out.size() - out_pos;
    const size_t ret = LZ4F_decompress(d.get(), out.data() + out_pos, &dst_n, in + in_pos, &src_n, nullptr);
    if (LZ4F_isError(ret)) {
      error = std::string("lz4: ") + LZ4F_getErrorName(ret);
      return false;
    }
    in_pos += src_n;
    out_pos += dst_n;
    if (ret == 0 && in_pos == size) break;  // frame complete, nothing after it
    if (ret == 0) continue;                 // another frame follows
    if (out_pos == out.size()) {
      if (!grow(out, limit)) {
        error = too_large(limit - 1);
        return false;
      }
    } else if (in_pos == size) {
      error = "lz4: the compressed data ends inside a frame";
      return false;
    } else if (src_n == 0 && dst_n == 0) {
      error = "lz4: no progress";
      return false;
    }
  }
  out.resize(out_pos);
  return true;
}

}  // namespace

std::string_view compression_name(Compression c) {
  switch (c) {
    case Compression::None: return "";
    case Compression::Zstd: return "zstd";
    case Compression::Lz4: return "lz4";
  }
  return "";
}

bool compression_from_name(std::string_view name, Compression& c) {
  for (Compression k : {Compression::None, Compression::Zstd, Compression::Lz4}) {
    if (name == compression_name(k)) {
      c = k;
      return true;
    }
  }
  return false;
}

Compressor::~Compressor() {
  ZSTD_freeCCtx(zstd_);
  LZ4F_freeCompressionContext(lz4_);
}

bool Compressor::compress(Compression c, int level, std::string_view in, std::string& out, std::string& error) {
  const size_t at = out.size();
  switch (c) {
    case Compression::None:
      out.append(in);
      return true;
    case Compression::Zstd: {
      if (zstd_ == nullptr && (zstd_ = ZSTD_createCCtx()) == nullptr) {
        error = "zstd: cannot create a compression context";
        return false;
      }
      out.resize(at + ZSTD_compressBound(in.size()));
      // ZSTD_compressCCtx writes the content size into the frame header.
      const size_t n = ZSTD_compressCCtx(zstd_, out.data() + at, out.size() - at, in.data(), in.size(),
                                         level == 0 ? kDefaultZstdLevel : level);
      if (ZSTD_isError(n)) {
        out.resize(at);
        error = std::string("zstd: ") + ZSTD_getErrorName(n);
        return false;
      }
      out.resize(at + n);
      return true;
    }
    case Compression::Lz4: {
      if (lz4_ == nullptr && LZ4F_isError(LZ4F_createCompressionContext(&lz4_, LZ4F_VERSION))) {
        lz4_ = nullptr;
        error = "lz4: cannot create a compression context";
        return false;
      }
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.contentSize = in.size();
      prefs.compressionLevel = level;
      out.resize(at + LZ4F_HEADER_SIZE_MAX + LZ4F_compressBound(in.size(), &prefs));
      char* dst = out.data() + at;
      size_t cap = out.size() - at, used = 0;
      auto step = [&](size_t r) {
        if (LZ4F_isError(r)) {
          error = std::string("lz4: ") + LZ4F_getErrorName(r);
          return false;
        }
        used += r;
        return true;
      };
      const bool ok = step(LZ4F_compressBegin(lz4_, dst, cap, &prefs)) &&
                      step(LZ4F_compressUpdate(lz4_, dst + used, cap - used, in.data(), in.size(), nullptr)) &&
                      step(LZ4F_compressEnd(lz4_, dst + used, cap - used, nullptr));
      out.resize(ok ? at + used : at);
      return ok;
    }
  }
  error = "unknown compression";
  return false;
}

bool decompress(Compression c, const uint8_t* in, size_t size, uint64_t uncompressed_size, std::vector<uint8_t>& out,
                std::string& error) {
  out.clear();
  if (c == Compression::None) {
    error = "decompress called for an uncompressed chunk";
    return false;
  }
  if (uncompressed_size >= UINT64_MAX / 2) {
    error = "uncompressed_size " + std::to_string(uncompressed_size) + " is not a size";
    return false;
  }
  const uint64_t limit = uncompressed_size + 1;  // room for one byte too many, to detect it
  out.resize(initial_capacity(size, limit));
  const bool ok = c == Compression::Zstd ? decompress_zstd(in, size, limit, out, error)
                                         : decompress_lz4(in, size, limit, out, error);
  if (!ok) {
    out.clear();
    return false;
  }
  if (out.size() != uncompressed_size) {
    error = "decompresses to " + std::to_string(out.size()) + " bytes, its uncompressed_size says " +
            std::to_string(uncompressed_size);
    out.clear();
    return false;
  }
  return true;
}

}  // namespace swiftlet::mcap
