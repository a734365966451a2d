// SPDX-License-Identifier: Apache-2.0
#include "pipelines/planning/min_jerk_primitive.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/msg/reference_sampling.hpp"
#include "core/msg/time.hpp"

namespace swiftlet::planning {
namespace {

AxisState3 random_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  AxisState3 s;
  s.p = {u(rng), u(rng), u(rng)};
  s.v = {u(rng), u(rng), u(rng)};
  s.a = {u(rng), u(rng), u(rng)};
  return s;
}

TEST(MinJerkPrimitive, MeetsBoundaryConditionsExactly) {
  std::mt19937_64 rng(42);
  for (int i = 0; i < 100; ++i) {
    const AxisState3 a = random_state(rng), b = random_state(rng);
    const double T = 0.3 + 0.05 * i;
    const MinJerkPrimitive m(a, b, T);
    EXPECT_LT((m.position(0) - a.p).norm(), 1e-12);
    EXPECT_LT((m.velocity(0) - a.v).norm(), 1e-12);
    EXPECT_LT((m.acceleration(0) - a.a).norm(), 1e-12);
    const double scale = 1.0 + b.p.norm() + b.v.norm() + b.a.norm();
    EXPECT_LT((m.position(T) - b.p).norm(), 1e-9 * scale);
    EXPECT_LT((m.velocity(T) - b.v).norm(), 1e-9 * scale);
    EXPECT_LT((m.acceleration(T) - b.a).norm(), 1e-9 * scale);
  }
}

TEST(MinJerkPrimitive, DerivativesAreConsistentAndCostIsMeanSquaredJerk) {
  std::mt19937_64 rng(7);
  const AxisState3 a = random_state(rng), b = random_state(rng);
  const double T = 1.7;
  const MinJerkPrimitive m(a, b, T);
  const double h = 1e-5;
  for (double t = 0.1; t < T; t += 0.2) {
    EXPECT_NEAR(((m.position(t + h) - m.position(t - h)) / (2 * h) - m.velocity(t)).norm(), 0.0, 1e-6);
    EXPECT_NEAR(((m.velocity(t + h) - m.velocity(t - h)) / (2 * h) - m.acceleration(t)).norm(), 0.0, 1e-6);
    EXPECT_NEAR(((m.acceleration(t + h) - m.acceleration(t - h)) / (2 * h) - m.jerk(t)).norm(), 0.0, 1e-5);
  }
  // J of DESIGN §8 is the time integral of the squared jerk divided by T... check against quadrature.
  const int n = 20000;
  double integral = 0.0;
  for (int i = 0; i < n; ++i) integral += m.jerk((i + 0.5) * T / n).squaredNorm() * T / n;
  EXPECT_NEAR(m.jerk_cost(), integral / T, 1e-6 * integral);
}

TEST(MinJerkPrimitive, SegmentSamplingMatchesPrimitive) {
  std::mt19937_64 rng(3);
  const AxisState3 a = random_state(rng), b = random_state(rng);
  const MinJerkPrimitive m(a, b, 2.0);
  const int64_t t0 = 5'000'000'000;
  const msg::ReferenceSegment seg = to_segment(m, t0, 0.1, 0.5, true);
  for (double t = 0.0; t <= 2.0; t += 0.25) {
    const msg::ReferenceState r = msg::sample(seg, t0 + s_to_ns(t));
    EXPECT_LT((r.p_W - m.position(t)).norm(), 1e-9);
    EXPECT_LT((r.v_W - m.velocity(t)).norm(), 1e-9);
    EXPECT_LT((r.a_W - m.acceleration(t)).norm(), 1e-9);
    EXPECT_LT((r.j_W - m.jerk(t)).norm(), 1e-8);
    EXPECT_NEAR(r.yaw_rad, 0.1 + 0.4 * t / 2.0, 1e-12);
  }
  // Past the end the end point is held at rest.
  const msg::ReferenceState after = msg::sample(seg, t0 + 3'000'000'000);
  EXPECT_LT((after.p_W - m.position(2.0)).norm(), 1e-9);
  EXPECT_EQ(after.v_W.norm(), 0.0);
}


// The three free-end variants: which derivatives are free at T.
struct FreeCase {
  bool v_free, a_free;
};

EndState end_state(const AxisState3& b, FreeCase c) {
  EndState e;
  e.p = b.p;
  if (!c.v_free) e.v = b.v;
  if (!c.a_free) e.a = b.a;
  return e;
}

TEST(MinJerkPrimitive, EndStateWithEverythingFixedMatchesAxisStateConstructor) {
  std::mt19937_64 rng(11);
  const AxisState3 a = random_state(rng), b = random_state(rng);
  const MinJerkPrimitive m1(a, b, 1.3);
  const MinJerkPrimitive m2(a, end_state(b, {false, false}), 1.3);
  EXPECT_LT((m1.monomial_coeffs() - m2.monomial_coeffs()).norm(), 1e-12);
}

TEST(MinJerkPrimitive, FreeEndMeetsBoundaryAndTransversalityConditions) {
  std::mt19937_64 rng(5);
  for (const FreeCase c : {FreeCase{true, false}, FreeCase{false, true}, FreeCase{true, true}}) {
    for (int i = 0; i < 100; ++i) {
      const AxisState3 a = random_state(rng), b = random_state(rng);
      const double T = 0.2 + 0.04 * i;
      const MinJerkPrimitive m(a, end_state(b, c), T);
      const double scale = 1.0 + b.p.norm() + b.v.norm() + b.a.norm() + a.p.norm() + a.v.norm() + a.a.norm();
      EXPECT_LT((m.position(0) - a.p).norm(), 1e-12);
      EXPECT_LT((m.velocity(0) - a.v).norm(), 1e-12);
      EXPECT_LT((m.acceleration(0) - a.a).norm(), 1e-12);
      EXPECT_LT((m.position(T) - b.p).norm(), 1e-9 * scale) << "T " << T;
      // Free velocity: its costate λ_v ∝ snap vanishes at T; free acceleration: λ_a ∝ jerk does.
      // Both are compared against the size of the polynomial's own terms at T.
      const double snap_scale = scale * (1.0 + m.alpha().norm() * T + m.beta().norm());
      const double jerk_scale = scale * (1.0 + m.alpha().norm() * T * T + m.beta().norm() * T + m.gamma().norm());
      if (c.v_free) {
        EXPECT_LT(m.snap(T).norm(), 1e-12 * snap_scale);
      } else {
        EXPECT_LT((m.velocity(T) - b.v).norm(), 1e-9 * scale);
      }
      if (c.a_free) {
        EXPECT_LT(m.jerk(T).norm(), 1e-12 * jerk_scale);
      } else {
        EXPECT_LT((m.acceleration(T) - b.a).norm(), 1e-9 * scale);
      }
    }
  }
}

TEST(MinJerkPrimitive, FreeEndCostIsNoMoreThanAnyFixedChoice) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const FreeCase c : {FreeCase{true, false}, FreeCase{false, true}, FreeCase{true, true}}) {
    for (int i = 0; i < 50; ++i) {
      const AxisState3 a = random_state(rng), b = random_state(rng);
      const double T = 0.5 + 0.05 * i;
      const MinJerkPrimitive free(a, end_state(b, c), T);
      // Fixing the free quantities at the values the free optimum reaches gives the same cost...
      AxisState3 at_opt = b;
      at_opt.v = c.v_free ? free.velocity(T) : b.v;
      at_opt.a = c.a_free ? free.acceleration(T) : b.a;
      const double J = free.jerk_cost();
      EXPECT_NEAR(MinJerkPrimitive(a, at_opt, T).jerk_cost(), J, 1e-9 * (1.0 + J));
      // ... and any other fixed choice costs at least as much.
      for (int k = 0; k < 20; ++k) {
        AxisState3 other = at_opt;
        const double size = 0.01 * std::pow(10.0, k % 4);
        if (c.v_free) other.v += size * Eigen::Vector3d(n(rng), n(rng), n(rng));
        if (c.a_free) other.a += size * Eigen::Vector3d(n(rng), n(rng), n(rng));
        EXPECT_GE(MinJerkPrimitive(a, other, T).jerk_cost(), J - 1e-9 * (1.0 + J));
      }
    }
  }
}

TEST(MinJerkPrimitive, FullyFreeEndFromRestIsTheKnownClosedForm) {
  // From rest with v, a free: α = 20Δp/T⁵, so p(T/2) = p0 + Δp·(20/3840 − 20/384 + 10/48) exactly.
  AxisState3 a;
  EndState e;
  e.p = {1.0, -2.0, 0.5};
  const double T = 2.0;
  const MinJerkPrimitive m(a, e, T);
  const double frac = 20.0 / 3840.0 - 20.0 / 384.0 + 10.0 / 48.0;
  EXPECT_LT((m.position(T / 2) - frac * e.p).norm(), 1e-12);
  EXPECT_LT(m.jerk(T).norm(), 1e-12);
  EXPECT_LT(m.snap(T).norm(), 1e-12);
}

}  // namespace
}  // namespace swiftlet::planning
