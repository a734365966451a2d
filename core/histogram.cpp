// SPDX-License-Identifier: Apache-2.0
#include "core/histogram.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace swiftlet {

int Histogram::bucket_of(int64_t value) {
  if (value < kSub) return static_cast<int>(std::max<int64_t>(value, 0));
  const auto v = static_cast<uint64_t>(value);
  const int msb = 63 - std::countl_zero(v);           // >= kSubBits
  const int octave = msb - kSubBits + 1;               // 1..
  const int sub = static_cast<int>((v >> (msb - kSubBits)) & (kSub - 1));
  return std::min(octave * kSub + sub, kBuckets - 1);
}

int64_t Histogram::bucket_upper(int bucket) {
  if (bucket < kSub) return bucket;
  const int octave = bucket / kSub;
  const int sub = bucket % kSub;
  const int shift = octave - 1;
  // Bucket covers [(kSub + sub) << shift, (kSub + sub + 1) << shift).
  return ((static_cast<int64_t>(kSub + sub + 1)) << shift) - 1;
}

void Histogram::record(int64_t value) {
  value = std::max<int64_t>(value, 0);
  ++buckets_[static_cast<size_t>(bucket_of(value))];
  if (count_ == 0) {
    min_ = max_ = value;
  } else {
    min_ = std::min(min_, value);
    max_ = std::max(max_, value);
  }
  ++count_;
  sum_ += static_cast<double>(value);
}

int64_t Histogram::quantile(double q) const {
  if (count_ == 0) return 0;
  q = std::clamp(q, 0.0, 1.0);
  const auto rank = static_cast<uint64_t>(std::ceil(q * static_cast<double>(count_)));
  uint64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += buckets_[static_cast<size_t>(b)];
    if (seen >= std::max<uint64_t>(rank, 1)) {
      // The top bucket is open-ended: everything beyond the last octave lands there.
      return b == kBuckets - 1 ? max_ : std::clamp(bucket_upper(b), min_, max_);
    }
  }
  return max_;
}

void Histogram::merge(const Histogram& other) {
  if (other.count_ == 0) return;
  for (size_t b = 0; b < buckets_.size(); ++b) buckets_[b] += other.buckets_[b];
  if (count_ == 0) {
    min_ = other.min_;
    max_ = other.max_;
  } else {
    min_ = std::min(min_, other.min_);
    max_ = std::max(max_, other.max_);
  }
  count_ += other.count_;
  sum_ += other.sum_;
}

}  // namespace swiftlet
