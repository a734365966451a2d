// SPDX-License-Identifier: Apache-2.0
// Fixed-memory log-linear histogram of non-negative int64 values (ns): 16 sub-buckets per power
// of two, so quantiles are within ~6% relative error; exact min/max/count/sum. record() is
// allocation-free and lock-free-friendly (one writer); readers take a snapshot after the run.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

namespace swiftlet {

class Histogram {
 public:
  static constexpr int kSubBits = 4;
  static constexpr int kSub = 1 << kSubBits;
  static constexpr int kOctaves = 40;  // up to ~2^43 ns ≈ 2.4 h
  static constexpr int kBuckets = kSub * (kOctaves + 1);

  void record(int64_t value);
  uint64_t count() const { return count_; }
  int64_t max() const { return count_ ? max_ : 0; }
  int64_t min() const { return count_ ? min_ : 0; }
  double mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  // Value at quantile q in [0, 1] (upper edge of the bucket, clamped to the exact max).
  int64_t quantile(double q) const;
  void merge(const Histogram& other);
  void clear() { *this = Histogram{}; }

  uint64_t bucket_count(int bucket) const { return buckets_[static_cast<std::size_t>(bucket)]; }
  static int bucket_of(int64_t value);
  static int64_t bucket_upper(int bucket);

 private:
  std::array<uint64_t, kBuckets> buckets_{};
  uint64_t count_ = 0;
  double sum_ = 0.0;  // double: an int64 sum of ns values could overflow in a long run
  int64_t min_ = 0;
  int64_t max_ = 0;
};

}  // namespace swiftlet
