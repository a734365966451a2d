// SPDX-License-Identifier: Apache-2.0
// Input and position feasibility of a min-jerk primitive (DESIGN §8, thesis A.5.1, F.2.4).
// Work is done in normalized time s = t / T ∈ [0, 1] so coefficients stay well scaled.
#include "pipelines/planning/input_feasibility.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/msg/gravity.hpp"

namespace swiftlet::planning {
namespace {

constexpr int kDeg = 6;  // degree of f²(s) and of the padded ‖j(s)‖²
using Bern = std::array<double, kDeg + 1>;

// kToBernstein[k][i] = C(k, i) / C(6, i): Bernstein coefficient b_k = Σ_{i≤k} kToBernstein[k][i] m_i
// for monomial coefficients m_i on [0, 1].
constexpr std::array<std::array<double, kDeg + 1>, kDeg + 1> make_to_bernstein() {
  std::array<std::array<double, kDeg + 1>, kDeg + 1> m{};
  double binom[kDeg + 1][kDeg + 1] = {};
  for (int n = 0; n <= kDeg; ++n) {
    binom[n][0] = 1.0;
    for (int k = 1; k <= n; ++k) binom[n][k] = binom[n - 1][k - 1] + (k <= n - 1 ? binom[n - 1][k] : 0.0);
  }
  for (int k = 0; k <= kDeg; ++k)
    for (int i = 0; i <= k; ++i) m[k][i] = binom[k][i] / binom[kDeg][i];
  return m;
}
constexpr auto kToBernstein = make_to_bernstein();

Bern to_bernstein(const Bern& mono) {
  Bern b{};
  for (int k = 0; k <= kDeg; ++k) {
    double s = 0.0;
    for (int i = 0; i <= k; ++i) s += kToBernstein[k][i] * mono[i];
    b[k] = s;
  }
  return b;
}

// de Casteljau at s = 1/2: the Bernstein coefficients of both halves.
void split_half(const Bern& b, Bern& left, Bern& right) {
  Bern w = b;
  left[0] = w[0];
  right[kDeg] = w[kDeg];
  for (int r = 1; r <= kDeg; ++r) {
    for (int i = 0; i <= kDeg - r; ++i) w[i] = 0.5 * (w[i] + w[i + 1]);
    left[r] = w[0];
    right[kDeg - r] = w[kDeg - r];
  }
}

enum class Sign { Nonneg, Negative, Unknown };

// Bernstein coefficients bound the polynomial on the section (convex hull property); the end
// coefficients are its exact end values, which makes a negative one a witness of violation.
Sign classify(const Bern& b) {
  if (b[0] < 0.0 || b[kDeg] < 0.0) return Sign::Negative;
  for (double c : b)
    if (c < 0.0) return Sign::Unknown;
  return Sign::Nonneg;
}

// Everything the recursion needs, in normalized time.
struct Problem {
  double q[3][4];  // a_i(s) − g_i, monomial, per axis
  double r[3][3];  // j_i(s), monomial, per axis (in m/s³, not scaled by T)
  double roots[3][2];
  int n_roots[3];
  double f_min2, f_max2, w2;
  double min_width;  // min_section_s / T
};

inline double cubic(const double* c, double s) { return ((c[3] * s + c[2]) * s + c[1]) * s + c[0]; }
inline double quadratic(const double* c, double s) { return (c[2] * s + c[1]) * s + c[0]; }

// Roots in (0, 1) of the jerk quadratic of one axis: the acceleration extrema.
int jerk_roots(const double* r, double* out) {
  const double a = r[2], b = r[1], c = r[0];
  int n = 0;
  const double scale = std::abs(a) + std::abs(b) + std::abs(c);
  if (std::abs(a) <= 1e-14 * scale) {
    if (std::abs(b) > 1e-14 * scale) out[n++] = -c / b;
  } else {
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0.0) {
      const double qq = -0.5 * (b + std::copysign(std::sqrt(disc), b));
      out[n++] = qq / a;
      if (qq != 0.0) out[n++] = c / qq;
    }
  }
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (out[i] > 0.0 && out[i] < 1.0) out[m++] = out[i];
  return m;
}

// DESIGN §8 per-axis-extrema bound on [s0, s1]: acceleration extrema (endpoints + jerk roots)
// bound f, jerk extrema (endpoints + vertex) bound ‖j‖. Returns whether thrust / rates hold.
void box_bounds(const Problem& pb, double s0, double s1, bool& thrust_ok, bool& rate_ok) {
  double lo2 = 0.0, hi2 = 0.0, j2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    double amin = cubic(pb.q[i], s0), amax = amin;
    const double a1 = cubic(pb.q[i], s1);
    amin = std::min(amin, a1);
    amax = std::max(amax, a1);
    for (int k = 0; k < pb.n_roots[i]; ++k) {
      const double s = pb.roots[i][k];
      if (s > s0 && s < s1) {
        const double a = cubic(pb.q[i], s);
        amin = std::min(amin, a);
        amax = std::max(amax, a);
      }
    }
    const double d = amin > 0.0 ? amin : (amax < 0.0 ? amax : 0.0);
    lo2 += d * d;
    hi2 += std::max(amin * amin, amax * amax);
    double jm = std::max(std::abs(quadratic(pb.r[i], s0)), std::abs(quadratic(pb.r[i], s1)));
    if (pb.r[i][2] != 0.0) {
      const double sv = -pb.r[i][1] / (2.0 * pb.r[i][2]);
      if (sv > s0 && sv < s1) jm = std::max(jm, std::abs(quadratic(pb.r[i], sv)));
    }
    j2 += jm * jm;
  }
  thrust_ok = lo2 >= pb.f_min2 && hi2 <= pb.f_max2;
  rate_ok = lo2 > 0.0 && j2 <= pb.w2 * lo2;
}

// bf: Bernstein coefficients of f²(s) on [s0, s1]; bj: of ‖j(s)‖².
Feasibility check_section(const Problem& pb, const Bern& bf, const Bern& bj, double s0, double s1) {
  Bern p_lo, p_hi, p_w;
  for (int k = 0; k <= kDeg; ++k) {
    p_lo[k] = bf[k] - pb.f_min2;
    p_hi[k] = pb.f_max2 - bf[k];
    p_w[k] = pb.w2 * bf[k] - bj[k];
  }
  const Sign c_lo = classify(p_lo), c_hi = classify(p_hi), c_w = classify(p_w);
  if (c_lo == Sign::Negative || c_hi == Sign::Negative || c_w == Sign::Negative) return Feasibility::Infeasible;
  bool thrust_ok = c_lo == Sign::Nonneg && c_hi == Sign::Nonneg;
  bool rate_ok = c_w == Sign::Nonneg;
  if (thrust_ok && rate_ok) return Feasibility::Feasible;
  bool box_thrust = false, box_rate = false;
  box_bounds(pb, s0, s1, box_thrust, box_rate);
  thrust_ok = thrust_ok || box_thrust;
  rate_ok = rate_ok || box_rate;
  if (thrust_ok && rate_ok) return Feasibility::Feasible;
  if (0.5 * (s1 - s0) < pb.min_width) return Feasibility::Indeterminate;

  Bern fl, fr, jl, jr;
  split_half(bf, fl, fr);
  split_half(bj, jl, jr);
  const double sm = 0.5 * (s0 + s1);
  const Feasibility left = check_section(pb, fl, jl, s0, sm);
  if (left == Feasibility::Infeasible) return left;
  const Feasibility right = check_section(pb, fr, jr, sm, s1);
  if (right != Feasibility::Feasible) return right;
  return left;
}

// ---- Real roots of small polynomials on an interval (no heap) ----

template <int N>
double horner(const std::array<double, N + 1>& c, double s) {
  double y = c[N];
  for (int k = N - 1; k >= 0; --k) y = y * s + c[k];
  return y;
}

// Root of a polynomial that is monotone on [a, b] with a sign change: Newton safeguarded by
// bisection, so it always converges and keeps the bracket.
template <int N>
double bracketed_root(const std::array<double, N + 1>& c, const std::array<double, N>& dc, double a, double b,
                      double fa) {
  double x = 0.5 * (a + b);
  for (int it = 0; it < 100 && b - a > 1e-15; ++it) {
    const double fx = horner<N>(c, x);
    if (fx == 0.0) return x;
    if ((fx < 0.0) == (fa < 0.0)) {
      a = x;
      fa = fx;
    } else {
      b = x;
    }
    const double d = horner<N - 1>(dc, x);
    double xn = d != 0.0 ? x - fx / d : 0.5 * (a + b);
    if (!(xn > a && xn < b)) xn = 0.5 * (a + b);
    if (std::abs(xn - x) < 1e-16) return xn;
    x = xn;
  }
  return 0.5 * (a + b);
}

// Writes the real roots of c (degree ≤ N) in (lo, hi) into out in increasing order; returns
// their count. Recursion on the derivative splits (lo, hi) into monotone pieces.
template <int N>
int roots_in(const std::array<double, N + 1>& c, double lo, double hi, double* out) {
  if constexpr (N == 1) {
    if (c[1] == 0.0) return 0;
    const double x = -c[0] / c[1];
    if (x > lo && x < hi) {
      out[0] = x;
      return 1;
    }
    return 0;
  } else {
    std::array<double, N> dc;
    for (int k = 1; k <= N; ++k) dc[k - 1] = k * c[k];
    double brk[N + 1];
    brk[0] = lo;
    const int nd = roots_in<N - 1>(dc, lo, hi, brk + 1);
    brk[nd + 1] = hi;
    int n = 0;
    double fa = horner<N>(c, brk[0]);
    for (int i = 0; i <= nd; ++i) {
      const double a = brk[i], b = brk[i + 1];
      const double fb = horner<N>(c, b);
      if (fa == 0.0 && i > 0) {
        out[n++] = a;
      } else if ((fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0)) {
        out[n++] = bracketed_root<N>(c, dc, a, b, fa);
      }
      fa = fb;
    }
    return n;
  }
}

// Minimum of a quintic on [0, 1]: ends, stationary points and (for near-tangent stationary
// points that a sign test might miss) the inflection points.
double min_on_unit(const std::array<double, 6>& c) {
  double m = std::min(c[0], horner<5>(c, 1.0));
  std::array<double, 5> d;
  for (int k = 1; k <= 5; ++k) d[k - 1] = k * c[k];
  std::array<double, 4> dd;
  for (int k = 1; k <= 4; ++k) dd[k - 1] = k * d[k];
  double s[4];
  int n = roots_in<4>(d, 0.0, 1.0, s);
  for (int i = 0; i < n; ++i) m = std::min(m, horner<5>(c, s[i]));
  n = roots_in<3>(dd, 0.0, 1.0, s);
  for (int i = 0; i < n; ++i) m = std::min(m, horner<5>(c, s[i]));
  return m;
}

// Per-axis position polynomials in s: p_i(T s) = Σ_k out[i][k] s^k.
void position_in_s(const MinJerkPrimitive& prim, std::array<std::array<double, 6>, 3>& out) {
  const double T = prim.duration_s();
  const Eigen::Matrix<double, 3, 6> c = prim.monomial_coeffs();
  for (int i = 0; i < 3; ++i) {
    double Tk = 1.0;
    for (int k = 0; k < 6; ++k) {
      out[i][k] = c(i, k) * Tk;
      Tk *= T;
    }
  }
}

}  // namespace

Feasibility check_inputs(const MinJerkPrimitive& prim, const InputLimits& limits) {
  const double T = prim.duration_s();
  const AxisState3& s0 = prim.start();
  const Eigen::Vector3d& al = prim.alpha();
  const Eigen::Vector3d& be = prim.beta();
  const Eigen::Vector3d& ga = prim.gamma();
  Problem pb;
  pb.f_min2 = limits.f_min_mps2 * limits.f_min_mps2;
  pb.f_max2 = limits.f_max_mps2 * limits.f_max_mps2;
  pb.w2 = limits.omega_max_radps * limits.omega_max_radps;
  pb.min_width = limits.min_section_s / T;
  const double T2 = T * T, T3 = T2 * T;
  for (int i = 0; i < 3; ++i) {
    pb.q[i][0] = s0.a[i] - (i == 2 ? -kGravity_mps2 : 0.0);
    pb.q[i][1] = ga[i] * T;
    pb.q[i][2] = be[i] * T2 * 0.5;
    pb.q[i][3] = al[i] * T3 * (1.0 / 6.0);
    pb.r[i][0] = ga[i];
    pb.r[i][1] = be[i] * T;
    pb.r[i][2] = al[i] * T2 * 0.5;
  }
  // Cheap infeasibility first: thrust at both ends.
  double f0 = 0.0, f1 = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double e = pb.q[i][0] + pb.q[i][1] + pb.q[i][2] + pb.q[i][3];
    f0 += pb.q[i][0] * pb.q[i][0];
    f1 += e * e;
  }
  if (f0 < pb.f_min2 || f0 > pb.f_max2 || f1 < pb.f_min2 || f1 > pb.f_max2) return Feasibility::Infeasible;

  // Tight analytic bound: f²(s), ‖j(s)‖² as exact degree-6 polynomials in Bernstein form; one
  // pass decides most candidates without any recursion.
  Bern mf{}, mj{};
  for (int i = 0; i < 3; ++i) {
    const double* q = pb.q[i];
    mf[0] += q[0] * q[0];
    mf[1] += 2.0 * q[0] * q[1];
    mf[2] += q[1] * q[1] + 2.0 * q[0] * q[2];
    mf[3] += 2.0 * (q[0] * q[3] + q[1] * q[2]);
    mf[4] += q[2] * q[2] + 2.0 * q[1] * q[3];
    mf[5] += 2.0 * q[2] * q[3];
    mf[6] += q[3] * q[3];
    const double* r = pb.r[i];
    mj[0] += r[0] * r[0];
    mj[1] += 2.0 * r[0] * r[1];
    mj[2] += r[1] * r[1] + 2.0 * r[0] * r[2];
    mj[3] += 2.0 * r[1] * r[2];
    mj[4] += r[2] * r[2];
  }
  const Bern bf = to_bernstein(mf), bj = to_bernstein(mj);
  for (int i = 0; i < 3; ++i) pb.n_roots[i] = jerk_roots(pb.r[i], pb.roots[i]);
  return check_section(pb, bf, bj, 0.0, 1.0);
}

bool check_position_halfspace(const MinJerkPrimitive& prim, const Eigen::Vector3d& point,
                              const Eigen::Vector3d& normal) {
  std::array<std::array<double, 6>, 3> p;
  position_in_s(prim, p);
  std::array<double, 6> h{};
  for (int k = 0; k < 6; ++k) h[k] = normal.x() * p[0][k] + normal.y() * p[1][k] + normal.z() * p[2][k];
  h[0] -= normal.dot(point);
  if (h[0] < 0.0 || horner<5>(h, 1.0) < 0.0) return false;
  return min_on_unit(h) >= 0.0;
}

bool check_position_box(const MinJerkPrimitive& prim, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::array<std::array<double, 6>, 3> p;
  position_in_s(prim, p);
  for (int i = 0; i < 3; ++i) {
    std::array<double, 6> h = p[i];
    h[0] -= lo[i];
    if (min_on_unit(h) < 0.0) return false;
    for (int k = 0; k < 6; ++k) h[k] = -p[i][k];
    h[0] += hi[i];
    if (min_on_unit(h) < 0.0) return false;
  }
  return true;
}

}  // namespace swiftlet::planning
