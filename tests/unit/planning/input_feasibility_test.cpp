// SPDX-License-Identifier: Apache-2.0
// Soundness of the primitive feasibility tests against dense sampling (DESIGN §8).
#include "pipelines/planning/input_feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "core/msg/gravity.hpp"

namespace swiftlet::planning {
namespace {

const Eigen::Vector3d kG = gravity_W();
// 2049 samples on the dyadic grid s = k / 2048: it contains every section end the recursion can
// create (depth ≤ 11), i.e. every point where check_inputs can find a witness of infeasibility.
constexpr int kGrid = 2048;

AxisState3 random_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> p(-2.0, 2.0);
  AxisState3 s;
  s.p = {p(rng), p(rng), p(rng)};
  s.v = {p(rng), p(rng), p(rng)};
  s.a = {p(rng), p(rng), p(rng)};
  return s;
}

// Largest violation over the grid of the constraints check_inputs decides (> 0: violated),
// scaled to be comparable: thrust in m/s², rate bound ‖j‖/f in rad/s.
double sampled_violation(const MinJerkPrimitive& m, const InputLimits& lim) {
  double worst = -1e300;
  for (int k = 0; k <= kGrid; ++k) {
    const double t = m.duration_s() * k / kGrid;
    const double f = (m.acceleration(t) - kG).norm();
    const double w = m.jerk(t).norm() / f;
    worst = std::max({worst, lim.f_min_mps2 - f, f - lim.f_max_mps2, w - lim.omega_max_radps});
  }
  return worst;
}

TEST(InputFeasibility, RandomPrimitivesAreNeverAcceptedWhenSamplingShowsAViolation) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> dur(0.2, 4.0);
  const InputLimits lim;
  int n_feasible = 0, n_infeasible = 0, n_indeterminate = 0, bad_feasible = 0, infeasible_no_witness = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const AxisState3 a = random_state(rng), b = random_state(rng);
    const MinJerkPrimitive m(a, b, dur(rng));
    const Feasibility r = check_inputs(m, lim);
    const double viol = sampled_violation(m, lim);
    switch (r) {
      case Feasibility::Feasible:
        ++n_feasible;
        if (viol > 0.0) ++bad_feasible;
        break;
      case Feasibility::Infeasible:
        ++n_infeasible;
        if (viol < -1e-9) ++infeasible_no_witness;
        break;
      case Feasibility::Indeterminate:
        ++n_indeterminate;
        break;
    }
  }
  std::cout << "feasible " << n_feasible << ", infeasible " << n_infeasible << ", indeterminate "
            << n_indeterminate << " (" << 100.0 * n_indeterminate / n << " %)\n";
  EXPECT_EQ(bad_feasible, 0);
  EXPECT_EQ(infeasible_no_witness, 0);
  // Both outcomes occur in this range, and undecided ones are rare.
  EXPECT_GT(n_feasible, n / 20);
  EXPECT_GT(n_infeasible, n / 20);
  EXPECT_LT(n_indeterminate, n / 100);
}

TEST(InputFeasibility, FreeEndPrimitivesAreNeverAcceptedWhenSamplingShowsAViolation) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> dur(0.2, 4.0);
  const InputLimits lim;
  int bad = 0, feasible = 0;
  for (int i = 0; i < 3000; ++i) {
    const AxisState3 a = random_state(rng), b = random_state(rng);
    EndState e;
    e.p = b.p;
    if (i % 3 != 0) e.v = b.v;
    if (i % 3 != 1) e.a = b.a;
    const MinJerkPrimitive m(a, e, dur(rng));
    if (check_inputs(m, lim) == Feasibility::Feasible) {
      ++feasible;
      if (sampled_violation(m, lim) > 0.0) ++bad;
    }
  }
  EXPECT_EQ(bad, 0);
  EXPECT_GT(feasible, 100);
}

TEST(InputFeasibility, TightLimitsAreRespectedToo) {
  // Limits close to hover make the recursion work hard; the answer must still be sound.
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> dur(1.0, 4.0);
  InputLimits lim;
  lim.f_min_mps2 = 9.0;
  lim.f_max_mps2 = 11.0;
  lim.omega_max_radps = 1.0;
  int bad = 0, feasible = 0;
  for (int i = 0; i < 3000; ++i) {
    AxisState3 a = random_state(rng), b = random_state(rng);
    a.v *= 0.2;
    b.v *= 0.2;
    a.a *= 0.2;
    b.a *= 0.2;
    const MinJerkPrimitive m(a, b, dur(rng));
    if (check_inputs(m, lim) == Feasibility::Feasible) {
      ++feasible;
      if (sampled_violation(m, lim) > 0.0) ++bad;
    }
  }
  EXPECT_EQ(bad, 0);
  EXPECT_GT(feasible, 10);
}

TEST(InputFeasibility, SlowLongTrajectoriesAreFeasibleAndViolentOnesAreNot) {
  const InputLimits lim;
  AxisState3 a, b;
  b.p = {1.0, -0.5, 0.3};
  EXPECT_EQ(check_inputs(MinJerkPrimitive(a, b, 4.0), lim), Feasibility::Feasible);
  EXPECT_EQ(check_inputs(MinJerkPrimitive(a, a, 1.0), lim), Feasibility::Feasible);  // hover
  // 2 m in 0.3 s needs far more than 30 m/s².
  b.p = {2.0, 0.0, 0.0};
  EXPECT_EQ(check_inputs(MinJerkPrimitive(a, b, 0.3), lim), Feasibility::Infeasible);
  // Commanded free fall at the start violates f_min immediately.
  a.a = kG;
  EXPECT_EQ(check_inputs(MinJerkPrimitive(a, b, 3.0), lim), Feasibility::Infeasible);
  // Thrust fine everywhere, but the rate bound is not: a fast lateral jerk at low speed.
  AxisState3 c, d;
  d.p = {0.3, 0.0, 0.0};
  InputLimits slow_rates = lim;
  slow_rates.omega_max_radps = 0.5;
  EXPECT_EQ(check_inputs(MinJerkPrimitive(c, d, 1.0), slow_rates), Feasibility::Infeasible);
}

// Minimum over a dense grid of a scalar function of position.
template <class F>
double sampled_min(const MinJerkPrimitive& m, F f) {
  double lo = 1e300;
  for (int k = 0; k <= 2000; ++k) lo = std::min(lo, f(m.position(m.duration_s() * k / 2000.0)));
  return lo;
}

TEST(PositionFeasibility, HalfspaceAgreesWithDenseSampling) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> dur(0.2, 4.0), u(-1.0, 1.0);
  int bad_accept = 0, bad_reject = 0, accepted = 0, rejected = 0;
  for (int i = 0; i < 5000; ++i) {
    AxisState3 a = random_state(rng), b = random_state(rng);
    a.p.z() = 1.0 + u(rng);  // above the ground at both ends: the interesting case
    b.p.z() = 1.0 + u(rng);
    const MinJerkPrimitive m(a, b, dur(rng));
    const Eigen::Vector3d point(u(rng), u(rng), 0.2 * u(rng));
    const Eigen::Vector3d normal = i % 2 ? Eigen::Vector3d(0.0, 0.0, 1.0) : Eigen::Vector3d(u(rng), u(rng), 1.0);
    const double smin = sampled_min(m, [&](const Eigen::Vector3d& p) { return normal.dot(p - point); });
    if (check_position_halfspace(m, point, normal)) {
      ++accepted;
      if (smin < 0.0) ++bad_accept;
    } else {
      ++rejected;
      if (smin > 1e-3) ++bad_reject;  // the grid can miss a shallow dip, not a deep one
    }
  }
  EXPECT_EQ(bad_accept, 0);
  EXPECT_EQ(bad_reject, 0);
  EXPECT_GT(accepted, 500);
  EXPECT_GT(rejected, 500);
}

TEST(PositionFeasibility, BoxAgreesWithDenseSampling) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> dur(0.2, 4.0), u(0.0, 1.5);
  int bad_accept = 0, bad_reject = 0, accepted = 0, rejected = 0;
  for (int i = 0; i < 5000; ++i) {
    AxisState3 a = random_state(rng), b = random_state(rng);
    a.p *= 0.5;
    b.p *= 0.5;
    const MinJerkPrimitive m(a, b, dur(rng));
    const Eigen::Vector3d lo = -Eigen::Vector3d(1.0 + u(rng), 1.0 + u(rng), 1.0 + u(rng));
    const Eigen::Vector3d hi = Eigen::Vector3d(1.0 + u(rng), 1.0 + u(rng), 1.0 + u(rng));
    const double smin = sampled_min(m, [&](const Eigen::Vector3d& p) {
      return std::min((p - lo).minCoeff(), (hi - p).minCoeff());
    });
    if (check_position_box(m, lo, hi)) {
      ++accepted;
      if (smin < 0.0) ++bad_accept;
    } else {
      ++rejected;
      if (smin > 1e-3) ++bad_reject;
    }
  }
  EXPECT_EQ(bad_accept, 0);
  EXPECT_EQ(bad_reject, 0);
  EXPECT_GT(accepted, 500);
  EXPECT_GT(rejected, 500);
}

TEST(PositionFeasibility, GroundTouchingTrajectoryIsRejected) {
  // Starts and ends 0.5 m up but dives: a(0) points down hard.
  AxisState3 a, b;
  a.p = {0.0, 0.0, 0.5};
  a.v = {0.0, 0.0, -3.0};
  b.p = {1.0, 0.0, 0.5};
  const MinJerkPrimitive m(a, b, 1.0);
  ASSERT_LT(sampled_min(m, [](const Eigen::Vector3d& p) { return p.z(); }), 0.0);
  EXPECT_FALSE(check_position_halfspace(m, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(check_position_halfspace(m, Eigen::Vector3d(0.0, 0.0, -2.0), Eigen::Vector3d::UnitZ()));
}

}  // namespace
}  // namespace swiftlet::planning
