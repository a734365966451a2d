// SPDX-License-Identifier: Apache-2.0
// Histogram: quantiles against the exact order statistic of random data (upper bucket edge, so
// within [exact, exact * (1 + 1/16)]), exact min/max/count/mean, merge, and the bucket map.
#include "core/histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace swiftlet {
namespace {

// The order statistic quantile() is defined against: the ceil(q n)-th smallest (1-based).
int64_t exact_quantile(std::vector<int64_t> sorted, double q) {
  std::sort(sorted.begin(), sorted.end());
  const auto n = static_cast<uint64_t>(sorted.size());
  auto rank = static_cast<uint64_t>(std::ceil(q * static_cast<double>(n)));
  rank = std::clamp<uint64_t>(rank, 1, n);
  return sorted[rank - 1];
}

void expect_quantiles_close(const std::vector<int64_t>& values, const char* what) {
  Histogram h;
  for (int64_t v : values) h.record(v);
  for (double q : {0.0, 0.001, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99, 0.999, 1.0}) {
    const int64_t exact = exact_quantile(values, q);
    const int64_t got = h.quantile(q);
    EXPECT_GE(got, exact) << what << " q=" << q;
    EXPECT_LE(static_cast<double>(got), static_cast<double>(exact) * (1.0 + 1.0 / 16.0))
        << what << " q=" << q << " exact=" << exact;
  }
}

TEST(HistogramTest, EmptyHistogramReportsZeros) {
  Histogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.min(), 0);
  EXPECT_EQ(h.max(), 0);
  EXPECT_EQ(h.mean(), 0.0);
  EXPECT_EQ(h.quantile(0.5), 0);
}

TEST(HistogramTest, SmallValuesAreExact) {
  // 0..15 each get their own bucket, so every quantile is an exact sample value.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int64_t> dist(0, 15);
  std::vector<int64_t> values(5000);
  for (auto& v : values) v = dist(rng);
  Histogram h;
  for (int64_t v : values) h.record(v);
  for (double q : {0.0, 0.05, 0.3, 0.5, 0.77, 0.95, 1.0}) EXPECT_EQ(h.quantile(q), exact_quantile(values, q)) << q;
  EXPECT_EQ(h.min(), *std::min_element(values.begin(), values.end()));
  EXPECT_EQ(h.max(), *std::max_element(values.begin(), values.end()));
}

TEST(HistogramTest, QuantilesUniformWithinOneSixteenth) {
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<int64_t> dist(0, 2'000'000);
  std::vector<int64_t> values(20000);
  for (auto& v : values) v = dist(rng);
  expect_quantiles_close(values, "uniform");
}

TEST(HistogramTest, QuantilesLogNormalWithinOneSixteenth) {
  std::mt19937_64 rng(2);
  std::lognormal_distribution<double> dist(10.0, 2.0);  // spans many octaves
  std::vector<int64_t> values(20000);
  for (auto& v : values) v = static_cast<int64_t>(dist(rng));
  expect_quantiles_close(values, "lognormal");
}

TEST(HistogramTest, QuantilesExponentialWithHeavyTailWithinOneSixteenth) {
  std::mt19937_64 rng(3);
  std::exponential_distribution<double> dist(1.0 / 50'000.0);
  std::vector<int64_t> values(20000);
  for (auto& v : values) v = static_cast<int64_t>(dist(rng));
  values.push_back(3'000'000'000);  // one 3 s outlier
  expect_quantiles_close(values, "exponential");
}

TEST(HistogramTest, MinMaxCountMeanExact) {
  std::mt19937_64 rng(4);
  std::uniform_int_distribution<int64_t> dist(17, 123'456'789);
  Histogram h;
  int64_t lo = std::numeric_limits<int64_t>::max();
  int64_t hi = 0;
  int64_t sum = 0;
  constexpr int kN = 10007;
  for (int i = 0; i < kN; ++i) {
    const int64_t v = dist(rng);
    h.record(v);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    sum += v;
  }
  EXPECT_EQ(h.count(), static_cast<uint64_t>(kN));
  EXPECT_EQ(h.min(), lo);
  EXPECT_EQ(h.max(), hi);
  EXPECT_DOUBLE_EQ(h.mean(), static_cast<double>(sum) / kN);
  EXPECT_EQ(h.quantile(1.0), hi);  // upper edge clamped to the exact max
  EXPECT_EQ(h.quantile(0.0), std::clamp(Histogram::bucket_upper(Histogram::bucket_of(lo)), lo, hi));
}

TEST(HistogramTest, NegativeValuesCountAsZero) {
  Histogram h;
  h.record(-5);
  h.record(10);
  EXPECT_EQ(h.count(), 2u);
  EXPECT_EQ(h.min(), 0);
  EXPECT_EQ(h.max(), 10);
  EXPECT_DOUBLE_EQ(h.mean(), 5.0);
  EXPECT_EQ(h.quantile(0.5), 0);
}

TEST(HistogramTest, MergeEqualsRecordingBothSets) {
  std::mt19937_64 rng(5);
  std::lognormal_distribution<double> dist(8.0, 1.5);
  Histogram a;
  Histogram b;
  Histogram both;
  for (int i = 0; i < 3000; ++i) {
    const auto v = static_cast<int64_t>(dist(rng));
    (i % 3 == 0 ? a : b).record(v);
    both.record(v);
  }
  Histogram merged = a;
  merged.merge(b);
  EXPECT_EQ(merged.count(), both.count());
  EXPECT_EQ(merged.min(), both.min());
  EXPECT_EQ(merged.max(), both.max());
  EXPECT_DOUBLE_EQ(merged.mean(), both.mean());
  for (int k = 0; k <= 1000; ++k) {
    const double q = k / 1000.0;
    ASSERT_EQ(merged.quantile(q), both.quantile(q)) << q;
  }
}

TEST(HistogramTest, MergeWithEmptySides) {
  Histogram a;
  a.record(100);
  a.record(300);
  Histogram empty;
  Histogram m1 = a;
  m1.merge(empty);
  EXPECT_EQ(m1.count(), 2u);
  EXPECT_EQ(m1.min(), 100);
  EXPECT_EQ(m1.max(), 300);
  Histogram m2;
  m2.merge(a);  // the empty side's min of 0 must not leak into the result
  EXPECT_EQ(m2.count(), 2u);
  EXPECT_EQ(m2.min(), 100);
  EXPECT_EQ(m2.max(), 300);
  EXPECT_DOUBLE_EQ(m2.mean(), 200.0);
}

TEST(HistogramTest, ClearResets) {
  Histogram h;
  h.record(5);
  h.record(50'000);
  h.clear();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.max(), 0);
  h.record(7);
  EXPECT_EQ(h.min(), 7);
  EXPECT_EQ(h.max(), 7);
  EXPECT_EQ(h.quantile(0.5), 7);
}

TEST(HistogramTest, BucketMapMonotoneAndConsistent) {
  // Every value up to the documented range (2^43 ns) lies in a bucket whose upper edge is >= the
  // value and < value * (1 + 1/16) + 1; bucket indices never decrease.
  std::vector<int64_t> probes;
  for (int64_t v = 0; v < 4096; ++v) probes.push_back(v);
  for (int e = 12; e <= 43; ++e) {
    const int64_t p = int64_t{1} << e;
    for (int64_t d : {int64_t{-1}, int64_t{0}, int64_t{1}, p / 3, p / 2, p - 2}) probes.push_back(p + d);
  }
  std::sort(probes.begin(), probes.end());
  int prev_bucket = -1;
  for (int64_t v : probes) {
    const int b = Histogram::bucket_of(v);
    ASSERT_GE(b, 0);
    ASSERT_LT(b, Histogram::kBuckets);
    ASSERT_GE(b, prev_bucket) << v;
    const int64_t upper = Histogram::bucket_upper(b);
    ASSERT_LE(v, upper) << v;
    ASSERT_LE(static_cast<double>(upper), static_cast<double>(v) * (1.0 + 1.0 / 16.0) + 1.0) << v;
    // The upper edge belongs to the same bucket, and the next value starts the next bucket.
    ASSERT_EQ(Histogram::bucket_of(upper), b) << v;
    if (b + 1 < Histogram::kBuckets) {
      ASSERT_EQ(Histogram::bucket_of(upper + 1), b + 1) << v;
    }
    prev_bucket = b;
  }
  // bucket_upper is strictly increasing over all buckets.
  for (int b = 1; b < Histogram::kBuckets; ++b) ASSERT_GT(Histogram::bucket_upper(b), Histogram::bucket_upper(b - 1)) << b;
}

// Values beyond the top octave share the last bucket; quantile(1) must still be the exact max
// (the header promises "clamped to the exact max"), so the last bucket must be open-ended.
TEST(HistogramTest, QuantileOneIsMaxBeyondTopOctave) {
  Histogram h;
  h.record(int64_t{1} << 50);
  h.record(int64_t{1} << 55);
  EXPECT_EQ(h.max(), int64_t{1} << 55);
  EXPECT_EQ(h.quantile(1.0), h.max());
}

}  // namespace
}  // namespace swiftlet
