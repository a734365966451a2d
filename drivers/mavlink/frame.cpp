// SPDX-License-Identifier: Apache-2.0
#include "drivers/mavlink/frame.hpp"

#include <algorithm>
#include <cstring>

namespace swiftlet::drivers::mavlink {

namespace {

uint16_t frame_crc(const uint8_t* frame, size_t len, uint8_t extra) {
  return crc_accumulate(extra, crc_accumulate(std::span<const uint8_t>(frame + 1, kHeaderLength - 1 + len), kCrcInit));
}

}  // namespace

size_t serialize(const Frame& f, std::span<uint8_t, kMaxFrame> out, Signer* signer, int64_t unix_ns) {
  const MessageInfo* info = find_message(f.msgid);
  if (info == nullptr) return 0;
  const bool sign = signer != nullptr;
  out[0] = kStx;
  out[1] = f.len;
  out[2] = static_cast<uint8_t>(sign ? (f.incompat_flags | kIncompatSigned) : (f.incompat_flags & ~kIncompatSigned));
  out[3] = f.compat_flags;
  out[4] = f.seq;
  out[5] = f.sysid;
  out[6] = f.compid;
  out[7] = static_cast<uint8_t>(f.msgid);
  out[8] = static_cast<uint8_t>(f.msgid >> 8);
  out[9] = static_cast<uint8_t>(f.msgid >> 16);
  std::memcpy(out.data() + kHeaderLength, f.payload.data(), f.len);
  const uint16_t crc = frame_crc(out.data(), f.len, info->crc_extra);
  out[kHeaderLength + f.len] = static_cast<uint8_t>(crc);
  out[kHeaderLength + f.len + 1] = static_cast<uint8_t>(crc >> 8);
  size_t n = kHeaderLength + f.len + kCrcLength;
  if (sign) {
    n += kSignatureBlock;
    signer->sign(out.first(n), unix_ns);
  }
  return n;
}

size_t Parser::push(std::span<const uint8_t> bytes) {
  const size_t n = std::min(bytes.size(), buf_.size() - size_);
  std::memcpy(buf_.data() + size_, bytes.data(), n);
  size_ += n;
  return n;
}

void Parser::drop(size_t n) {
  std::memmove(buf_.data(), buf_.data() + n, size_ - n);
  size_ -= n;
}

bool Parser::next(Frame& out, bool final) {
  while (size_ > 0) {
    if (buf_[0] != kStx) {
      const auto* stx = std::find(buf_.data(), buf_.data() + size_, kStx);
      const size_t skip = static_cast<size_t>(stx - buf_.data());
      stats_.bytes_skipped += skip;
      drop(skip);
      continue;
    }
    const auto give_up = [&](uint64_t& counter) {
      ++counter;
      ++stats_.bytes_skipped;
      drop(1);  // only the STX: a real frame may start right after it
    };
    if (size_ < kHeaderLength) {
      if (!final) return false;
      stats_.bytes_skipped += size_;
      size_ = 0;
      return false;
    }
    const uint8_t len = buf_[1], incompat = buf_[2];
    const bool is_signed = (incompat & kIncompatSigned) != 0;
    const size_t total = kHeaderLength + len + kCrcLength + (is_signed ? kSignatureBlock : 0);
    if ((incompat & ~kIncompatSigned) != 0) {
      give_up(stats_.unknown_incompat);
      continue;
    }
    const uint32_t msgid = buf_[7] | (uint32_t{buf_[8]} << 8) | (uint32_t{buf_[9]} << 16);
    const MessageInfo* info = find_message(msgid);
    if (info == nullptr) {
      give_up(stats_.unknown_msgid);
      continue;
    }
    if (size_ < total) {
      if (!final) return false;
      ++stats_.bytes_skipped;  // never completes: not a frame
      drop(1);
      continue;
    }
    const uint16_t crc = frame_crc(buf_.data(), len, info->crc_extra);
    if ((crc & 0xFF) != buf_[kHeaderLength + len] || (crc >> 8) != buf_[kHeaderLength + len + 1]) {
      give_up(stats_.bad_crc);
      continue;
    }
    // A real frame (its CRC checks): signing failures drop it whole.
    if (verifier_ != nullptr) {
      const Verifier::Result r = verifier_->check(std::span<const uint8_t>(buf_.data(), total));
      if (r != Verifier::Result::Ok) {
        if (r == Verifier::Result::Unsigned) ++stats_.unsigned_rejected;
        else if (r == Verifier::Result::BadSignature) ++stats_.bad_signature;
        else ++stats_.replayed;
        drop(total);
        continue;
      }
    }
    out.seq = buf_[4];
    out.sysid = buf_[5];
    out.compid = buf_[6];
    out.incompat_flags = incompat;
    out.compat_flags = buf_[3];
    out.msgid = msgid;
    out.len = len;
    std::memcpy(out.payload.data(), buf_.data() + kHeaderLength, len);
    std::memset(out.payload.data() + len, 0, kMaxPayload - len);
    out.link_id = 0;
    out.timestamp = 0;
    if (is_signed) {
      const uint8_t* block = buf_.data() + kHeaderLength + len + kCrcLength;
      out.link_id = block[0];
      for (int i = 5; i >= 0; --i) out.timestamp = (out.timestamp << 8) | block[1 + i];
    }
    drop(total);
    ++stats_.frames;
    return true;
  }
  return false;
}

}  // namespace swiftlet::drivers::mavlink
