// SPDX-License-Identifier: Apache-2.0
// Potential-field avoidance (D.3.2): with no obstacle the command flies to the goal at k_a,
// saturated at v_max and slowing within e_0 (D.23); an obstacle on a collision course pushes
// perpendicular to its velocity and the heading, never down, with the D.15/D.19 magnitude; an
// unseen obstacle's push decays as D.20 and vanishes after the decay time; the D.24/D.25 modes
// integrate. Closed loop: a point mass tracking the command dodges a ball thrown at 7 m/s at its
// hover point, and is hit with the repulsive field off.
#include "pipelines/planning/potential_field.hpp"

#include <array>
#include <cmath>
#include <initializer_list>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/msg/gravity.hpp"
#include "pipelines/planning/min_volume_ellipsoid.hpp"

namespace swiftlet::planning {
namespace {

Obstacle ball(const Eigen::Vector3d& c, double radius, const Eigen::Vector3d& v, double age_s = 0.0) {
  return {Ellipsoid{c, Eigen::Matrix3d::Identity() / (radius * radius)}, v, age_s};
}

PotentialFieldInput hover_input(std::span<const Obstacle> obstacles) {
  PotentialFieldInput in;
  in.p_WB = Eigen::Vector3d(0, 0, 1.5);
  in.p_goal_W = in.p_WB;
  in.heading_W = Eigen::Vector3d::UnitX();
  in.obstacles = obstacles;
  return in;
}

TEST(PotentialField, NoObstacleFliesToTheGoalSaturated) {
  PotentialFieldParams p;
  PotentialField field(p);
  PotentialFieldInput in;
  in.p_goal_W = Eigen::Vector3d(10, -5, 2);
  PotentialFieldOutput out = field.step(in, 0.01);
  const Eigen::Vector3d dir = in.p_goal_W.normalized();
  EXPECT_LT((out.v_cmd_W - p.k_a_mps * dir).norm(), 1e-12);  // conical part: ‖ẋ‖ = k_a = ‖v_des‖
  EXPECT_FALSE(out.saturated);
  EXPECT_EQ(out.n_terms, 0);
  EXPECT_EQ(out.F_r_W, Eigen::Vector3d::Zero());

  p.k_a_mps = 9.0;  // above v_max: the command is clipped to v_max along the same direction
  PotentialField fast(p);
  out = fast.step(in, 0.01);
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.v_cmd_W.norm(), p.v_max_mps, 1e-12);
  EXPECT_LT((out.v_cmd_W.normalized() - dir).norm(), 1e-12);
  EXPECT_LT((out.F_total_W - 9.0 * dir).norm(), 1e-12);  // the unsaturated force, for the log

  // Within e_0 the polynomial part: ‖F_a‖ = k_a (‖e‖ / e_0)^γ_a, continuous at e_0, zero at the goal.
  p = PotentialFieldParams{};
  p.gamma_a = 2.0;
  for (double e : {0.0, 0.1, 0.5, 0.999999, 1.0, 1.5}) {
    const Eigen::Vector3d F = attractive_force(Eigen::Vector3d(0, e, 0), p);
    EXPECT_NEAR(F.norm(), p.k_a_mps * std::pow(std::min(e / p.e0_m, 1.0), 2.0), 1e-5) << e;
    if (e > 0) {
      EXPECT_NEAR(F.normalized().y(), 1.0, 1e-12);
    }
  }
}

TEST(PotentialField, RepulsiveProfileIsD15) {
  for (double gamma : {-3.0, 0.0, 1e-12, 1.0, 3.0, 8.0}) {
    EXPECT_DOUBLE_EQ(repulsive_profile(0.0, 1.5, gamma), 1.0);
    EXPECT_DOUBLE_EQ(repulsive_profile(-0.2, 1.5, gamma), 1.0);  // touching: the full k_r
    EXPECT_EQ(repulsive_profile(1.5, 1.5, gamma), 0.0);
    EXPECT_EQ(repulsive_profile(2.0, 1.5, gamma), 0.0);
    double prev = 1.0;
    for (double eta = 0.05; eta < 1.5; eta += 0.05) {
      const double f = repulsive_profile(eta, 1.5, gamma);
      EXPECT_LT(f, prev);
      prev = f;
      const double ramp = 1.0 - eta / 1.5;
      if (gamma > 1e-6) {
        EXPECT_GT(f, ramp);   // Fig. D.15b: stays high, drops near η_0
      }
      if (gamma < -1e-6) {
        EXPECT_LT(f, ramp);  // the slowly growing shape of D.14
      }
      if (std::abs(gamma) < 1e-6) {
        EXPECT_NEAR(f, ramp, 1e-9);
      }
      const double expected = 1.0 - (1.0 - std::exp(gamma * eta)) / (1.0 - std::exp(gamma * 1.5));
      if (std::abs(gamma) > 1e-6) {
        EXPECT_NEAR(f, expected, 1e-12);
      }
    }
  }
}

TEST(PotentialField, CollisionCoursePushesPerpendicularAndNeverDown) {
  const PotentialFieldParams p;
  // A 10 cm ball 1.2 m ahead, a little above and to the left, coming straight along −x at 7 m/s.
  const Eigen::Vector3d c(1.2, 0.1, 1.7);
  const std::array<Obstacle, 1> obs = {ball(c, 0.1, Eigen::Vector3d(-7, 0, 0))};
  PotentialField field(p);
  const PotentialFieldOutput out = field.step(hover_input(obs), 0.001);
  ASSERT_EQ(out.n_terms, 1);
  const ObstacleTerm& t = out.terms[0];
  const Eigen::Vector3d p_WB(0, 0, 1.5);
  EXPECT_NEAR(t.eta_m, (p_WB - c).norm() - 0.1 - p.vehicle_radius_m, 1e-12);
  EXPECT_FALSE(t.cross_fallback);
  EXPECT_FALSE(t.expired);
  EXPECT_NEAR(t.F_r_W.dot(Eigen::Vector3d::UnitX()), 0.0, 1e-12);  // ⟂ the obstacle's velocity and the heading
  EXPECT_GE(t.F_r_W.z(), 0.0);
  // θ = ∇η × ẋ̂ is unit and already ⟂ the heading: ‖F‖ = ‖ẋ‖ k_r (D.15 profile) (D.19).
  EXPECT_NEAR(t.F_r_W.norm(), 7.0 * p.k_r0 * repulsive_profile(t.eta_m, p.eta0_m, p.gamma_per_m), 1e-12);
  // ∇η = n points from the ball to the vehicle; n × (−x̂) = (0, −n_z, n_y): with the ball above and
  // to the left the push is to the left and, its z flipped up, upwards.
  const Eigen::Vector3d n = (p_WB - c).normalized();
  const Eigen::Vector3d dir = Eigen::Vector3d(0.0, -n.z(), std::abs(n.y())).normalized();
  EXPECT_LT((t.F_r_W.normalized() - dir).norm(), 1e-12);
  EXPECT_LT((out.F_total_W - t.F_r_W).norm(), 1e-12);  // at the goal: no attraction

  // Random geometry: never down, never along the heading, and zero out of range or at rest.
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int pushed = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d ci = p_WB + 2.5 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d vi = 8.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double yaw = 3.14 * u(rng);
    const Eigen::Vector3d h(std::cos(yaw), std::sin(yaw), 0.0);
    const ObstacleTerm ti = repulsive_force(ball(ci, 0.15, vi), p_WB, h, p);
    EXPECT_GE(ti.F_r_W.z(), 0.0);
    EXPECT_NEAR(ti.F_r_W.dot(h), 0.0, 1e-12);
    EXPECT_LE(ti.F_r_W.norm(), vi.norm() * p.k_r0 + 1e-12);
    if (ti.eta_m >= p.eta0_m) {
      EXPECT_EQ(ti.F_r_W, Eigen::Vector3d::Zero());
    }
    pushed += ti.F_r_W.norm() > 0.0;
    EXPECT_EQ(repulsive_force(ball(ci, 0.15, Eigen::Vector3d::Zero()), p_WB, h, p).F_r_W, Eigen::Vector3d::Zero());
  }
  EXPECT_GT(pushed, 500);

  // Head-on (∇η ∥ ẋ): the fallback pushes up, ⟂ the velocity.
  const ObstacleTerm head_on = repulsive_force(ball(Eigen::Vector3d(1.0, 0, 1.5), 0.1, Eigen::Vector3d(-7, 0, 0)),
                                               p_WB, Eigen::Vector3d::UnitX(), p);
  EXPECT_TRUE(head_on.cross_fallback);
  EXPECT_GT(head_on.F_r_W.z(), 0.0);
  EXPECT_NEAR(head_on.F_r_W.head<2>().norm(), 0.0, 1e-12);
}

TEST(PotentialField, AwayPushesOffTheLineOfFlight) {
  PotentialFieldParams p;
  p.direction = RepulsiveDirection::Away;
  // The ball of CollisionCoursePushesPerpendicularAndNeverDown: 1.2 m ahead, 0.1 m left, 0.2 m up,
  // along −x. The vehicle is below and to the right of its line of flight: away is −y and −z, z
  // flipped up (D.19's F_z = |F_z|).
  const Eigen::Vector3d p_WB(0, 0, 1.5), c(1.2, 0.1, 1.7);
  const ObstacleTerm t = repulsive_force(ball(c, 0.1, Eigen::Vector3d(-7, 0, 0)), p_WB, Eigen::Vector3d::UnitX(), p);
  EXPECT_FALSE(t.cross_fallback);
  const Eigen::Vector3d n = (p_WB - c).normalized();
  const Eigen::Vector3d dir = Eigen::Vector3d(0.0, n.y(), std::abs(n.z())).normalized();
  EXPECT_LT((t.F_r_W.normalized() - dir).norm(), 1e-12);
  EXPECT_NEAR(t.F_r_W.norm(), 7.0 * p.k_r0 * repulsive_profile(t.eta_m, p.eta0_m, p.gamma_per_m), 1e-12);
  // Level with the line of flight, to its right: straight right, where D.16 would push up.
  const Eigen::Vector3d side(1.2, 0.3, 1.5);
  const ObstacleTerm a = repulsive_force(ball(side, 0.1, Eigen::Vector3d(-7, 0, 0)), p_WB, Eigen::Vector3d::UnitX(), p);
  EXPECT_LT((a.F_r_W.normalized() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
  p.direction = RepulsiveDirection::Cross;
  const ObstacleTerm x = repulsive_force(ball(side, 0.1, Eigen::Vector3d(-7, 0, 0)), p_WB, Eigen::Vector3d::UnitX(), p);
  EXPECT_LT((x.F_r_W.normalized() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

TEST(PotentialField, UnseenObstacleDecaysAndExpires) {
  const PotentialFieldParams p;
  const Eigen::Vector3d c(1.2, 0.1, 1.7), v(-7, 0, 0);
  const Eigen::Vector3d p_WB(0, 0, 1.5), h = Eigen::Vector3d::UnitX();
  const double F0 = repulsive_force(ball(c, 0.1, v), p_WB, h, p).F_r_W.norm();
  ASSERT_GT(F0, 1.0);
  for (double age : {0.05, 0.2, 0.5, 1.0}) {
    const ObstacleTerm t = repulsive_force(ball(c, 0.1, v, age), p_WB, h, p);
    EXPECT_NEAR(t.k_r, p.k_r0 * std::exp(-p.lambda_decay_per_s * age), 1e-15);
    EXPECT_NEAR(t.F_r_W.norm(), F0 * std::exp(-p.lambda_decay_per_s * age), 1e-12) << age;
    EXPECT_FALSE(t.expired);
  }
  // The decay time: k_r,0 e^{−λ t} = k_r,τ.
  const double t_expire = std::log(1.0 / p.k_r_tau_ratio) / p.lambda_decay_per_s;
  EXPECT_NEAR(t_expire, 1.151, 1e-3);
  const ObstacleTerm before = repulsive_force(ball(c, 0.1, v, t_expire - 1e-6), p_WB, h, p);
  EXPECT_FALSE(before.expired);
  EXPECT_NEAR(before.F_r_W.norm(), F0 * p.k_r_tau_ratio, 1e-6);
  const ObstacleTerm after = repulsive_force(ball(c, 0.1, v, t_expire + 1e-6), p_WB, h, p);
  EXPECT_TRUE(after.expired);
  EXPECT_EQ(after.F_r_W, Eigen::Vector3d::Zero());
  EXPECT_GT(after.eta_m, 0.0);  // still reported for the log
}

TEST(PotentialField, CapacityAndSum) {
  const PotentialFieldParams p;
  std::vector<Obstacle> many;
  for (int i = 0; i < kMaxObstacles + 2; ++i) many.push_back(ball(Eigen::Vector3d(1.0, 0.2 * i - 1, 1.8), 0.1, Eigen::Vector3d(-5, 0, 0)));
  PotentialField field(p);
  const PotentialFieldOutput out = field.step(hover_input(many), 0.001);
  EXPECT_EQ(out.n_terms, kMaxObstacles);
  EXPECT_EQ(out.n_dropped, 2);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < out.n_terms; ++i) sum += out.terms[static_cast<size_t>(i)].F_r_W;
  EXPECT_LT((sum - out.F_r_W).norm(), 1e-12);  // D.21
  EXPECT_GT(out.F_r_W.norm(), 0.0);
}

TEST(PotentialField, AccelerationModesIntegrate) {
  PotentialFieldParams p;
  p.output_mode = 1;  // D.25
  PotentialFieldInput in;
  in.p_goal_W = Eigen::Vector3d(100, 0, 0);
  in.v_WB = Eigen::Vector3d(0, 0.5, 0);
  PotentialField field(p);
  PotentialFieldOutput out = field.step(in, 0.1);
  EXPECT_LT((out.v_cmd_W - Eigen::Vector3d(0.15, 0.5, 0)).norm(), 1e-12);  // v_WB + F dt
  out = field.step(in, 0.1);
  EXPECT_LT((out.v_cmd_W - Eigen::Vector3d(0.30, 0.5, 0)).norm(), 1e-12);
  for (int i = 0; i < 100; ++i) out = field.step(in, 0.1);
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.v_cmd_W.norm(), p.v_max_mps, 1e-12);
  field.reset();
  out = field.step(in, 0.1);
  EXPECT_LT((out.v_cmd_W - Eigen::Vector3d(0.15, 0.5, 0)).norm(), 1e-12);

  p.output_mode = 2;  // D.24: divided by the mass
  PotentialField per_mass(p);
  out = per_mass.step(in, 0.1);
  EXPECT_LT((out.v_cmd_W - Eigen::Vector3d(0.15 / p.mass_kg, 0.5, 0)).norm(), 1e-12);
}

// The thesis' six points (D.12) of a ball seen along W x: the corners of its bounding square at
// the centre's depth and the centre at depth ± the ball's size.
Ellipsoid perceived_ball(const Eigen::Vector3d& c, double r) {
  const std::array<Eigen::Vector3d, 6> pts = {c + Eigen::Vector3d(0, r, r),  c + Eigen::Vector3d(0, -r, r),
                                              c + Eigen::Vector3d(0, r, -r), c + Eigen::Vector3d(0, -r, -r),
                                              c + Eigen::Vector3d(r, 0, 0),  c + Eigen::Vector3d(-r, 0, 0)};
  return min_volume_ellipsoid(pts).ellipsoid;
}

struct ThrowResult {
  double min_distance_m = 1e9;  // closest approach of the vehicle's and the ball's centres
  double max_speed_mps = 0.0;   // largest vehicle speed
  double min_Fr_z = 0.0;        // most downward total repulsive force (never < 0)
};

// A ball (radius 0.1 m, thesis D.2.2) thrown from b0 at 7 m/s on the ballistic arc through the
// hover point of a vehicle facing +x. 1 kHz: the ball is perceived (six points, MVEE) while it is
// in front of the vehicle and within 3 m (D.1.4), with its true velocity (the obstacle KF is not
// under test); the vehicle is a point mass tracking the velocity command with a 0.1 s time
// constant and a 25 m/s² acceleration limit (the 860 g platform's thrust-to-weight 3.5 allows ~33).
ThrowResult throw_ball(const PotentialFieldParams& params, const Eigen::Vector3d& b0, double speed_mps = 7.0) {
  constexpr double dt = 1e-3, r_ball = 0.1, tau = 0.1, a_max = 25.0;
  const Eigen::Vector3d hover(0, 0, 1.5), g(0, 0, -kGravity_mps2);
  const Eigen::Vector3d delta = hover - b0;
  const auto launch = [&](double T) { return Eigen::Vector3d(delta / T - 0.5 * T * g); };
  double lo = 0.05, hi = 0.9;  // ‖launch(T)‖ decreases on this interval: the flatter of the two arcs
  for (int i = 0; i < 100; ++i) ((launch(0.5 * (lo + hi)).norm() > speed_mps) ? lo : hi) = 0.5 * (lo + hi);
  Eigen::Vector3d b = b0, vb = launch(lo);

  PotentialField field(params);
  Eigen::Vector3d p = hover, v = Eigen::Vector3d::Zero();
  std::array<Obstacle, 1> obs{};
  bool seen = false;
  ThrowResult res;
  for (int k = 0; k < 1500 && b.x() > -2.0; ++k) {
    const Eigen::Vector3d rel = b - p;
    if (rel.x() > 0.0 && rel.norm() < 3.0) {
      obs[0] = Obstacle{perceived_ball(b, r_ball), vb, 0.0};
      seen = true;
    } else {
      obs[0].age_s += dt;
    }
    PotentialFieldInput in;
    in.p_WB = p;
    in.v_WB = v;
    in.heading_W = Eigen::Vector3d::UnitX();
    in.p_goal_W = hover;
    in.obstacles = std::span<const Obstacle>(obs.data(), seen ? 1 : 0);
    const PotentialFieldOutput out = field.step(in, dt);
    if (out.n_terms > 0) res.min_Fr_z = std::min(res.min_Fr_z, out.F_r_W.z());
    Eigen::Vector3d a = (out.v_cmd_W - v) / tau;
    if (a.norm() > a_max) a *= a_max / a.norm();
    v += a * dt;
    p += v * dt;
    vb += g * dt;
    b += vb * dt;
    res.min_distance_m = std::min(res.min_distance_m, (p - b).norm());
    res.max_speed_mps = std::max(res.max_speed_mps, v.norm());
  }
  return res;
}

TEST(PotentialField, ClosedLoopDodgesAThrownBall) {
  const PotentialFieldParams p;
  PotentialFieldParams off = p;
  off.k_r0 = 0.0;  // the repulsive field disabled
  // Straight on from slightly below, from the left and lower, from the right and above.
  for (const Eigen::Vector3d& b0 : {Eigen::Vector3d(4.0, 0.0, 1.2), Eigen::Vector3d(4.0, 0.5, 1.5),
                                    Eigen::Vector3d(3.0, -1.0, 2.0)}) {
    const ThrowResult dodge = throw_ball(p, b0);
    // Centres apart by more than the ball's and the vehicle's radii plus 10 cm.
    EXPECT_GT(dodge.min_distance_m, 0.1 + p.vehicle_radius_m + 0.1) << b0.transpose();
    EXPECT_LE(dodge.max_speed_mps, p.v_max_mps + 1e-9);
    EXPECT_GE(dodge.min_Fr_z, 0.0);
    // The same throw with the field off hits the hovering vehicle within the ball's radius.
    const ThrowResult hit = throw_ball(off, b0);
    EXPECT_LT(hit.min_distance_m, 0.1) << b0.transpose();
    RecordProperty("min_distance_m_" + std::to_string(b0.y()), std::to_string(dodge.min_distance_m));
  }
}

struct RangeCheck {
  std::vector<std::string> names;
  template <class T> void num(const char* name, T& value, double lo, double hi, const char*) {
    names.emplace_back(name);
    EXPECT_LE(lo, static_cast<double>(value)) << name;
    EXPECT_LE(static_cast<double>(value), hi) << name;
  }
  template <class E> void choice(const char* name, E&, std::initializer_list<std::pair<const char*, E>> options, const char*) {
    names.emplace_back(name);
    EXPECT_GE(options.size(), 2u) << name;
  }
};

TEST(PotentialField, ParamsDefaultsWithinTheirRanges) {
  PotentialFieldParams p;
  RangeCheck v;
  p.visit(v);
  EXPECT_EQ(v.names.size(), 14u);
  MveeParams m;
  RangeCheck w;
  m.visit(w);
  EXPECT_EQ(w.names.size(), 3u);
}

}  // namespace
}  // namespace swiftlet::planning
