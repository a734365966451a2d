// SPDX-License-Identifier: Apache-2.0
// The pixels a partial render covers, as up to kMaxRuns runs [x0, x1] of columns per row, sorted
// and disjoint: what the event camera renders where the brightness can change, and what the
// emulator then reads. Adding a rectangle merges it into each row's runs; when a row would hold
// more than kMaxRuns, the two runs with the smallest gap between them merge (the gap is covered
// too), so a region is never smaller than what was asked for. Storage is allocated once, at
// construction.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "sim/render/pixel_rect.hpp"

namespace swiftlet::sim {

class RowSpans {
 public:
  static constexpr int kMaxRuns = 4;
  struct Run {
    int x0, x1;
  };

  RowSpans() = default;
  RowSpans(int width, int height) : width_(width), height_(height), rows_(static_cast<size_t>(std::max(height, 0))) {}

  int width() const { return width_; }
  int height() const { return height_; }
  void clear() {
    for (Row& r : rows_) r.n = 0;
    bounds_ = PixelRect{};
    area_ = 0;
  }
  // Every pixel.
  void fill() {
    clear();
    add(PixelRect::full(width_, height_));
  }
  // Adds r (clipped to the image) to the rows it covers.
  void add(const PixelRect& r) {
    const PixelRect c = r.clipped(width_, height_);
    if (c.empty()) return;
    for (int y = c.y0; y <= c.y1; ++y) add_run(rows_[static_cast<size_t>(y)], c.x0, c.x1);
    bounds_ = bounds_.united(c);
  }
  // Row y's runs (y in [0, height)), left to right.
  int runs(int y) const { return rows_[static_cast<size_t>(y)].n; }
  Run run(int y, int k) const { return rows_[static_cast<size_t>(y)].run[static_cast<size_t>(k)]; }
  // The smallest rectangle holding every run.
  const PixelRect& bounds() const { return bounds_; }
  bool empty() const { return bounds_.empty(); }
  bool full() const { return area_ == static_cast<int64_t>(width_) * height_; }
  int64_t area() const { return area_; }

 private:
  struct Row {
    std::array<Run, kMaxRuns + 1> run;
    int n = 0;
  };

  static int64_t length(const Run& r) { return r.x1 - r.x0 + 1; }

  void add_run(Row& row, int x0, int x1) {
    // Take out every run that overlaps or touches [x0, x1], widening it; insert it in order.
    int k = 0;
    while (k < row.n && row.run[static_cast<size_t>(k)].x1 < x0 - 1) ++k;
    int e = k;
    while (e < row.n && row.run[static_cast<size_t>(e)].x0 <= x1 + 1) {
      const Run& o = row.run[static_cast<size_t>(e)];
      area_ -= length(o);
      x0 = std::min(x0, o.x0);
      x1 = std::max(x1, o.x1);
      ++e;
    }
    const int removed = e - k;
    auto* runs = row.run.data();
    if (removed == 0) {
      std::move_backward(runs + k, runs + row.n, runs + row.n + 1);
    } else {
      std::move(runs + e, runs + row.n, runs + k + 1);
    }
    row.n += 1 - removed;
    runs[k] = Run{x0, x1};
    area_ += length(runs[k]);
    if (row.n <= kMaxRuns) return;
    // One run too many: close the narrowest gap.
    int best = 0;
    for (int i = 1; i + 1 < row.n; ++i) {
      if (runs[i + 1].x0 - runs[i].x1 < runs[best + 1].x0 - runs[best].x1) best = i;
    }
    area_ += runs[best + 1].x0 - runs[best].x1 - 1;
    runs[best].x1 = runs[best + 1].x1;
    std::move(runs + best + 2, runs + row.n, runs + best + 1);
    --row.n;
  }

  int width_ = 0, height_ = 0;
  std::vector<Row> rows_;
  PixelRect bounds_;
  int64_t area_ = 0;
};

}  // namespace swiftlet::sim
