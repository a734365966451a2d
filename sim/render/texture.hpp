// SPDX-License-Identifier: Apache-2.0
// A grayscale texture with a box-filtered mip pyramid, sampled by the camera renderer over each
// pixel's footprint so that far-away patterns (tags at 10 m, the ground at the horizon) average
// instead of aliasing.
//
// Filtering: the footprint is a box of (fs, ft) level-0 texels along s and t (the span of the
// pixel on the surface). Minification picks the mip level where the larger side is at most one
// texel; at that level the value is either the exact area average over the box of the texels it
// overlaps (Magnify::Box: texels are uniform squares, so a tag with one texel per cell renders
// with edges one pixel wide at any distance) or bilinear interpolation (Magnify::Bilinear: smooth
// images such as the ground noise).
//
// Texel (i, j) covers [i, i+1) x [j, j+1) in texture coordinates (s, t); row 0 is the top.
#pragma once
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/render/simd4.hpp"

namespace swiftlet::sim {

class Texture {
 public:
  enum class Wrap { Repeat, Fill };  // Repeat tiles the plane (power-of-two sizes); Fill is constant outside
  enum class Magnify { Box, Bilinear };

  // texels: row-major, width*height values. Throws std::invalid_argument on bad sizes (start-up).
  Texture(int width, int height, std::vector<uint8_t> texels, Wrap wrap, Magnify magnify, float fill_dn = 0.0f);

  int width() const { return levels_[0].w; }
  int height() const { return levels_[0].h; }
  int levels() const { return static_cast<int>(levels_.size()); }
  Wrap wrap() const { return wrap_; }
  float fill_dn() const { return fill_; }
  // Level-0 texel value (Fill outside for Wrap::Fill), for tests and texture builders.
  float texel(int i, int j) const { return fetch(levels_[0], i, j); }

  // Radiance at (s, t) (level-0 texel units) averaged over a footprint of fs x ft texels.
  float sample(float s, float t, float fs, float ft) const {
    if (wrap_ == Wrap::Repeat) {
      return magnify_ == Magnify::Bilinear ? sample_impl<true, true>(s, t, fs, ft) : sample_impl<true, false>(s, t, fs, ft);
    }
    return magnify_ == Magnify::Bilinear ? sample_impl<false, true>(s, t, fs, ft) : sample_impl<false, false>(s, t, fs, ft);
  }
  // out[i] += sample(s[i], t[i], fs[i], ft[i]) for a run of n pixels (one dispatch).
  void sample_run(const float* s, const float* t, const float* fs, const float* ft, float* out, int n) const {
    if (wrap_ == Wrap::Repeat) {
      if (magnify_ == Magnify::Bilinear) {
        run_impl<true, true>(s, t, fs, ft, out, n);
      } else {
        run_impl<true, false>(s, t, fs, ft, out, n);
      }
    } else if (magnify_ == Magnify::Bilinear) {
      run_impl<false, true>(s, t, fs, ft, out, n);
    } else {
      run_impl<false, false>(s, t, fs, ft, out, n);
    }
  }

 private:
  struct Level {
    int w = 0, h = 0;
    float scale = 1.0f;  // level texels per level-0 texel, 2^-l
    std::vector<uint8_t> v;
  };

  static int ceil_log2(float x) {  // x > 1
    const uint32_t bits = std::bit_cast<uint32_t>(x);
    const int e = static_cast<int>((bits >> 23) & 0xffu) - 127;
    return (bits & 0x7fffffu) != 0u ? e + 1 : e;
  }
  static int floor_int(float x) {
    const int i = static_cast<int>(x);
    return i - static_cast<int>(x < static_cast<float>(i));
  }
  static void split(float x, int& i, float& frac) {
    i = floor_int(x);
    frac = x - static_cast<float>(i);
  }
  // The footprint [x - fp/2, x + fp/2] (fp <= 1) overlaps texels i and i + 1; w is i + 1's share.
  static void box_weight(float x, float fp, int& i, float& w) {
    if (fp < 1e-3f) fp = 1e-3f;
    const float x0 = x - 0.5f * fp;
    i = floor_int(x0);
    const float over = x0 + fp - static_cast<float>(i + 1);
    w = over <= 0.0f ? 0.0f : over / fp;
  }
  // Four pixels at a time when they sample the same mip level (almost always: neighbours have
  // nearly the same footprint), pixel by pixel otherwise.
  template <bool kRepeat, bool kBilinear>
  void run_impl(const float* s, const float* t, const float* fs, const float* ft, float* out, int n) const {
    using namespace simd4;
    int i = 0;
    for (; i + 4 <= n; i += 4) {
      const f4 vfs = load(fs + i), vft = load(ft + i);
      const f4 fp = max(vfs, vft);
      // Level ceil(log2 fp) from the float's exponent, 0 for fp <= 1.
      const i4 bits = std::bit_cast<i4>(fp);
      const i4 e = ((bits >> 23) & 0xff) - 127 - ((bits & 0x7fffff) != 0);  // mask -1: round up
      const i4 l = fp > splat(1.0f) ? e : splat(0);
      if (l[0] == l[1] && l[0] == l[2] && l[0] == l[3]) {
        const Level& lv = levels_[static_cast<size_t>(std::min(static_cast<int>(l[0]), levels() - 1))];
        store(out + i, load(out + i) + sample4<kRepeat, kBilinear>(lv, load(s + i), load(t + i), vfs, vft));
      } else {
        for (int k = i; k < i + 4; ++k) out[k] += sample_impl<kRepeat, kBilinear>(s[k], t[k], fs[k], ft[k]);
      }
    }
    for (; i < n; ++i) out[i] += sample_impl<kRepeat, kBilinear>(s[i], t[i], fs[i], ft[i]);
  }

  static simd4::i4 floor4(simd4::f4 x) {
    const simd4::i4 i = __builtin_convertvector(x, simd4::i4);
    return i + (x < __builtin_convertvector(i, simd4::f4));  // -1 where truncation rounded up
  }

  // sample_impl() for four pixels at one level.
  template <bool kRepeat, bool kBilinear>
  simd4::f4 sample4(const Level& lv, simd4::f4 s, simd4::f4 t, simd4::f4 fs, simd4::f4 ft) const {
    using namespace simd4;
    const f4 k = splat(lv.scale);
    s *= k;
    t *= k;
    fs = min(fs * k, splat(1.0f));
    ft = min(ft * k, splat(1.0f));
    i4 i0, j0;
    f4 wx, wy;
    if constexpr (kBilinear) {
      const f4 xs = s - 0.5f, ys = t - 0.5f;
      i0 = floor4(xs);
      j0 = floor4(ys);
      wx = xs - __builtin_convertvector(i0, f4);
      wy = ys - __builtin_convertvector(j0, f4);
    } else {
      fs = max(fs, splat(1e-3f));
      ft = max(ft, splat(1e-3f));
      const f4 x0 = s - 0.5f * fs, y0 = t - 0.5f * ft;
      i0 = floor4(x0);
      j0 = floor4(y0);
      const f4 ox = x0 + fs - __builtin_convertvector(i0 + 1, f4), oy = y0 + ft - __builtin_convertvector(j0 + 1, f4);
      wx = ox <= 0.0f ? splat(0.0f) : ox / fs;
      wy = oy <= 0.0f ? splat(0.0f) : oy / ft;
    }
    f4 a, b, c, d;
    for (int q = 0; q < 4; ++q) {
      if constexpr (kRepeat) {
        const int mi = lv.w - 1, mj = lv.h - 1;
        const uint8_t* r0 = lv.v.data() + static_cast<size_t>(j0[q] & mj) * static_cast<size_t>(lv.w);
        const uint8_t* r1 = lv.v.data() + static_cast<size_t>((j0[q] + 1) & mj) * static_cast<size_t>(lv.w);
        const auto c0 = static_cast<size_t>(i0[q] & mi), c1 = static_cast<size_t>((i0[q] + 1) & mi);
        a[q] = r0[c0];
        b[q] = r0[c1];
        c[q] = r1[c0];
        d[q] = r1[c1];
      } else {
        a[q] = fetch(lv, i0[q], j0[q]);
        b[q] = fetch(lv, i0[q] + 1, j0[q]);
        c[q] = fetch(lv, i0[q], j0[q] + 1);
        d[q] = fetch(lv, i0[q] + 1, j0[q] + 1);
      }
    }
    const f4 top = a + wx * (b - a), bottom = c + wx * (d - c);
    return top + wy * (bottom - top);
  }

  template <bool kRepeat, bool kBilinear>
  float sample_impl(float s, float t, float fs, float ft) const {
    const Level* lv = &levels_[0];
    const float fp = std::max(fs, ft);
    if (fp > 1.0f) {
      const int l = std::min(ceil_log2(fp), levels() - 1);
      lv = &levels_[static_cast<size_t>(l)];
      const float k = lv->scale;
      s *= k;
      t *= k;
      fs *= k;
      ft *= k;
    }
    fs = std::min(fs, 1.0f);  // capped beyond the coarsest level
    ft = std::min(ft, 1.0f);
    int i0, j0;
    float wx, wy;  // weights of column i0 + 1 and row j0 + 1
    if constexpr (kBilinear) {
      split(s - 0.5f, i0, wx);
      split(t - 0.5f, j0, wy);
    } else {
      box_weight(s, fs, i0, wx);
      box_weight(t, ft, j0, wy);
    }
    float a, b, c, d;
    if constexpr (kRepeat) {
      const int mi = lv->w - 1, mj = lv->h - 1;
      const uint8_t* r0 = lv->v.data() + static_cast<size_t>(j0 & mj) * static_cast<size_t>(lv->w);
      const uint8_t* r1 = lv->v.data() + static_cast<size_t>((j0 + 1) & mj) * static_cast<size_t>(lv->w);
      const auto c0 = static_cast<size_t>(i0 & mi), c1 = static_cast<size_t>((i0 + 1) & mi);
      a = r0[c0];
      b = r0[c1];
      c = r1[c0];
      d = r1[c1];
    } else {
      a = fetch(*lv, i0, j0);
      b = fetch(*lv, i0 + 1, j0);
      c = fetch(*lv, i0, j0 + 1);
      d = fetch(*lv, i0 + 1, j0 + 1);
    }
    const float top = a + wx * (b - a), bottom = c + wx * (d - c);
    return top + wy * (bottom - top);
  }

  float fetch(const Level& lv, int i, int j) const {
    if (wrap_ == Wrap::Repeat) {
      i &= lv.w - 1;
      j &= lv.h - 1;
    } else if (static_cast<unsigned>(i) >= static_cast<unsigned>(lv.w) ||
               static_cast<unsigned>(j) >= static_cast<unsigned>(lv.h)) {
      return fill_;
    }
    return static_cast<float>(lv.v[static_cast<size_t>(j) * static_cast<size_t>(lv.w) + static_cast<size_t>(i)]);
  }

  std::vector<Level> levels_;
  Wrap wrap_;
  Magnify magnify_;
  float fill_;
};

}  // namespace swiftlet::sim
