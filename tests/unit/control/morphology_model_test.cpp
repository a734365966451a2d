// SPDX-License-Identifier: Apache-2.0
#include "pipelines/control/morphology_model.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "test_vehicle.hpp"

namespace swiftlet::control {
namespace {

using test::foldable_vehicle;

struct PointMass {
  double m;
  Eigen::Vector3d r;
};

// Coordinate of cell i of n on [-1/2, 1/2], scaled so that the n points have the exact second
// moment of the uniform distribution (1/12), which is all the inertia depends on.
double grid(int i, int n) {
  return ((i + 0.5) / n - 0.5) * std::sqrt(static_cast<double>(n * n) / (n * n - 1));
}

// Uniform solid box of extents (ex, ey, ez), rotated by yaw psi, centred at c: n^3-ish point grid.
void add_box(std::vector<PointMass>& pts, double m, const Eigen::Vector3d& c, double ex, double ey,
             double ez, double psi, int nx, int ny, int nz) {
  const double dm = m / (nx * ny * nz);
  const double cp = std::cos(psi);
  const double sp = std::sin(psi);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        const double x = grid(i, nx) * ex;
        const double y = grid(j, ny) * ey;
        const double z = grid(k, nz) * ez;
        pts.push_back({dm, c + Eigen::Vector3d(cp * x - sp * y, sp * x + cp * y, z)});
      }
    }
  }
}

// Uniform solid cylinder (axis z), polar grid with mass proportional to the ring area.
void add_cylinder(std::vector<PointMass>& pts, double m, const Eigen::Vector3d& c, double radius,
                  double h, int nr, int nt, int nz) {
  for (int i = 0; i < nr; ++i) {
    const double r0 = radius * i / nr;
    const double r1 = radius * (i + 1) / nr;
    const double ring_mass = m * (r1 * r1 - r0 * r0) / (radius * radius);
    // Radius giving the ring's exact second moment: r^2 = (r0^2 + r1^2)/2.
    const double rr = std::sqrt(0.5 * (r0 * r0 + r1 * r1));
    for (int j = 0; j < nt; ++j) {
      const double a = 2.0 * test::kPi * (j + 0.5) / nt;
      for (int k = 0; k < nz; ++k) {
        const double z = grid(k, nz) * h;
        pts.push_back({ring_mass / (nt * nz), c + Eigen::Vector3d(rr * std::cos(a), rr * std::sin(a), z)});
      }
    }
  }
}

// Independent model: positions written from E.12 literally, parts discretized into point masses.
void brute_force(const msg::VehicleDescription& v, const std::array<double, 4>& t,
                 Eigen::Vector3d& cog, Eigen::Matrix3d& J) {
  const double l = v.l_pivot_m;
  const double b = v.b_arm_m;
  // Arm unit directions from the E.12 rotor positions r_i = pivot_i + b * dir_i.
  const Eigen::Vector3d pivot[4] = {{l, l, 0}, {l, -l, 0}, {-l, -l, 0}, {-l, l, 0}};
  const Eigen::Vector3d dir[4] = {{std::cos(t[0]), std::sin(t[0]), 0},
                                  {std::sin(t[1]), -std::cos(t[1]), 0},
                                  {-std::cos(t[2]), -std::sin(t[2]), 0},
                                  {-std::sin(t[3]), std::cos(t[3]), 0}};
  const double z_rot[4] = {v.rotor_z_offset_m, -v.rotor_z_offset_m, v.rotor_z_offset_m,
                           -v.rotor_z_offset_m};
  std::vector<PointMass> pts;
  add_box(pts, v.m_body_kg, v.r_body_m, v.l_body_m, v.l_body_m, v.h_body_m, 0.0, 12, 12, 6);
  for (int i = 0; i < 4; ++i) {
    const double psi = std::atan2(dir[i].y(), dir[i].x());
    add_box(pts, v.m_arm_kg, pivot[i] + 0.5 * b * dir[i], b, v.w_arm_m, v.h_arm_m, psi, 60, 4, 4);
    const Eigen::Vector3d tip = pivot[i] + b * dir[i];
    const Eigen::Vector3d c_rot = tip + Eigen::Vector3d(0, 0, z_rot[i]);
    const Eigen::Vector3d c_mot = c_rot - Eigen::Vector3d(0, 0, 0.5 * (v.h_rot_m + v.h_mot_m));
    add_cylinder(pts, v.m_mot_kg, c_mot, v.r_mot_m, v.h_mot_m, 12, 36, 8);
    add_cylinder(pts, v.m_rot_kg, c_rot, v.r_rot_m, v.h_rot_m, 12, 36, 8);
  }
  double m = 0.0;
  cog.setZero();
  for (const auto& p : pts) {
    m += p.m;
    cog += p.m * p.r;
  }
  cog /= m;
  J.setZero();
  for (const auto& p : pts) {
    const Eigen::Vector3d d = p.r - cog;
    J += p.m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
}

TEST(MorphologyModel, XConfigurationIsSymmetric) {
  msg::VehicleDescription v = foldable_vehicle();
  const MorphologyModel m = compute_morphology(v, test::kThetaX);
  EXPECT_NEAR(m.mass_kg, v.total_mass_kg(), 1e-12);
  EXPECT_NEAR(m.r_CoG_B.x(), 0.0, 1e-12);
  EXPECT_NEAR(m.r_CoG_B.y(), 0.0, 1e-12);
  const double j_scale = m.J_B.norm();
  EXPECT_NEAR(m.J_B(0, 0), m.J_B(1, 1), 1e-12 * j_scale);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i != j) {
        EXPECT_NEAR(m.J_B(i, j), 0.0, 1e-12 * j_scale) << i << "," << j;
      }
    }
  }
  EXPECT_GT(m.J_B(2, 2), m.J_B(0, 0));  // planar mass distribution: J_zz ~ J_xx + J_yy
  // Rotor 1 front-left at (l + b/sqrt2, l + b/sqrt2).
  const double d = v.l_pivot_m + v.b_arm_m / std::sqrt(2.0);
  EXPECT_NEAR(m.r_rotor_B[0].x(), d, 1e-12);
  EXPECT_NEAR(m.r_rotor_B[0].y(), d, 1e-12);
  EXPECT_NEAR(m.r_rotor_B[2].x(), -d, 1e-12);
  EXPECT_NEAR(m.r_rotor_B[1].y(), -d, 1e-12);
}

TEST(MorphologyModel, CogInXIsTheBodyOffsetOnly) {
  msg::VehicleDescription v = foldable_vehicle();
  v.r_body_m = Eigen::Vector3d(0.006, -0.004, 0.0);
  const MorphologyModel m = compute_morphology(v, test::kThetaX);
  EXPECT_NEAR(m.r_CoG_B.x(), v.m_body_kg * 0.006 / m.mass_kg, 1e-12);
  EXPECT_NEAR(m.r_CoG_B.y(), v.m_body_kg * -0.004 / m.mass_kg, 1e-12);
}

TEST(MorphologyModel, MatchesBruteForcePointMassesForAsymmetricArms) {
  msg::VehicleDescription v = foldable_vehicle();
  v.r_body_m = Eigen::Vector3d(0.004, 0.002, -0.003);
  for (const auto& theta : {std::array<double, 4>{0.3, 1.9, 2.7, 0.8}, test::kThetaT,
                            std::array<double, 4>{3.0, 0.1, 1.2, 2.2}}) {
    const MorphologyModel m = compute_morphology(v, theta);
    Eigen::Vector3d cog;
    Eigen::Matrix3d J;
    brute_force(v, theta, cog, J);
    EXPECT_LT((m.r_CoG_B - cog).norm(), 1e-9);
    EXPECT_LT((m.J_B - J).norm(), 1e-9 * J.norm()) << "model\n" << m.J_B << "\nbrute\n" << J;
    // Asymmetric: the products of inertia are exercised (not only the diagonal).
    EXPECT_GT(std::abs(J(0, 1)) + std::abs(J(0, 2)) + std::abs(J(1, 2)), 1e-6);
  }
}

TEST(MorphologyModel, AllocationRowsMatchE12) {
  msg::VehicleDescription v = foldable_vehicle();
  v.r_body_m = Eigen::Vector3d(0.003, -0.005, 0.0);
  const std::array<double, 4> t{0.2, 1.4, 2.9, 0.7};
  const MorphologyModel m = compute_morphology(v, t);
  const double l = v.l_pivot_m;
  const double b = v.b_arm_m;
  const double cx = m.r_CoG_B.x();
  const double cy = m.r_CoG_B.y();
  // M_xy of (E.12), transcribed: the thesis writes its transpose, one row per rotor.
  Eigen::Matrix<double, 4, 2> M_t;
  M_t << l + b * std::sin(t[0]) - cy, -l - b * std::cos(t[0]) + cx,
         -l - b * std::cos(t[1]) - cy, -l - b * std::sin(t[1]) + cx,
         -l - b * std::sin(t[2]) - cy, l + b * std::cos(t[2]) + cx,
         l + b * std::cos(t[3]) - cy, l + b * std::sin(t[3]) + cx;
  const Eigen::Matrix<double, 2, 4> M_xy = M_t.transpose();
  EXPECT_LT((m.allocation.middleRows<2>(1) - M_xy).norm(), 1e-12);
  EXPECT_TRUE(m.allocation.row(0).isApprox(Eigen::RowVector4d::Ones()));
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(m.allocation(3, i), -v.spin[static_cast<size_t>(i)] * v.k_drag_m);
  }
}

TEST(MorphologyModel, FoldingChangesInertiaAsExpected) {
  const msg::VehicleDescription v = foldable_vehicle();
  const MorphologyModel x = compute_morphology(v, test::kThetaX);
  const MorphologyModel h = compute_morphology(v, test::kThetaH);
  const MorphologyModel o = compute_morphology(v, test::kThetaO);
  // H stretches the rotors along x: more inertia about y (pitch), less about x (roll).
  EXPECT_GT(h.J_B(1, 1), x.J_B(1, 1));
  EXPECT_LT(h.J_B(0, 0), x.J_B(0, 0));
  // O folds everything in: smallest inertia about every axis.
  for (int i = 0; i < 3; ++i) EXPECT_LT(o.J_B(i, i), x.J_B(i, i));
}

}  // namespace
}  // namespace swiftlet::control

namespace swiftlet::control {
namespace {

// Tilted motors (A.4.1, gap_830g): 15° of tilt keeps the collective thrust within 3.4% and gives
// several times the yaw authority, with the tilt's yaw torques cancelling at equal thrusts.
TEST(MorphologyModel, TiltedMotorsAddYawAuthority) {
  msg::VehicleDescription v = test::foldable_vehicle();
  const MorphologyModel flat = compute_morphology(v, test::kThetaX);
  v.motor_tilt_rad = 15.0 * std::numbers::pi / 180.0;
  const MorphologyModel tilted = compute_morphology(v, test::kThetaX);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(tilted.allocation(0, i), std::cos(v.motor_tilt_rad), 1e-12);
    EXPECT_GT(std::abs(tilted.allocation(3, i)), 2.5 * std::abs(flat.allocation(3, i)));
    EXPECT_EQ(std::signbit(tilted.allocation(3, i)), std::signbit(flat.allocation(3, i)));  // same sense
  }
  // Equal thrusts: no net yaw torque (the tilt of CCW and CW rotors cancels), nor roll/pitch.
  const Eigen::Vector4d wrench = tilted.allocation * Eigen::Vector4d::Ones();
  EXPECT_NEAR(wrench(1), 0.0, 1e-12);
  EXPECT_NEAR(wrench(2), 0.0, 1e-12);
  EXPECT_NEAR(wrench(3), 0.0, 1e-12);
}

}  // namespace
}  // namespace swiftlet::control
