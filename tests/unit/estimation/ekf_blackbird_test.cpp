// SPDX-License-Identifier: Apache-2.0
// EKF on real data: Blackbird "clover, yaw forward, 5 m/s" (tests/data/imu_blackbird), 100 Hz
// raw IMU of a real quadrotor with motion-capture ground truth. The filter propagates with the
// real IMU and fuses ground-truth positions subsampled to 30 Hz with 1.5 cm noise, delivered
// 20 ms late; velocity and attitude (never measured after the first pose) are scored against
// the ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/msg/gravity.hpp"
#include "core/msg/time.hpp"
#include "pipelines/estimation/ekf.hpp"

namespace swiftlet::estimation {
namespace {

const char* const kCsv = SWIFTLET_DATA_DIR "/imu_blackbird/clover_yawforward_maxspeed5_val.csv";
const char* const kHeader =
    "t_s,gyro_x_radps,gyro_y_radps,gyro_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,thrust_x,"
    "thrust_y,thrust_z,p_x_m,p_y_m,p_z_m,q_w,q_x,q_y,q_z,v_x_mps,v_y_mps,v_z_mps";
const Eigen::Vector3d kGravity_W = gravity_W();

// One CSV row, in the frames of the source: I is the IMU frame, W the mocap world (z up).
struct Row {
  int64_t stamp_ns;  // relative to the first row
  Eigen::Vector3d gyro_I, acc_I, p_W, v_W;
  Eigen::Quaterniond q;  // (w,x,y,z) as stored; what it rotates is established below
};

// Seconds with 9 decimals are ~1.5e9: split them so no precision is lost in a double.
bool parse_stamp(const std::string& s, int64_t& ns) {
  const size_t dot = s.find('.');
  if (dot == std::string::npos || dot == 0) return false;
  std::string frac = s.substr(dot + 1);
  if (frac.empty() || frac.size() > 9) return false;
  for (char c : s.substr(0, dot) + frac) {
    if (c < '0' || c > '9') return false;
  }
  frac.resize(9, '0');
  ns = std::stoll(s.substr(0, dot)) * kNsPerS + std::stoll(frac);
  return true;
}

// Returns an empty string on success, else what is wrong and where.
std::string load(std::vector<Row>& rows) {
  std::ifstream in(kCsv);
  if (!in) return std::string("cannot open ") + kCsv;
  std::string line;
  if (!std::getline(in, line) || line != kHeader) return "unexpected header: " + line;
  int64_t t0_ns = 0;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    const std::string where = "line " + std::to_string(line_no) + ": ";
    if (f.size() != 20) return where + "expected 20 fields, got " + std::to_string(f.size());
    int64_t t_ns = 0;
    if (!parse_stamp(f[0], t_ns)) return where + "bad time '" + f[0] + "'";
    double v[20];
    for (int k = 1; k < 20; ++k) {
      char* end = nullptr;
      v[k] = std::strtod(f[static_cast<size_t>(k)].c_str(), &end);
      if (end == f[static_cast<size_t>(k)].c_str() || *end != '\0' || !std::isfinite(v[k])) {
        return where + "bad number '" + f[static_cast<size_t>(k)] + "' in column " +
               std::to_string(k);
      }
    }
    if (rows.empty()) t0_ns = t_ns;
    Row r;
    r.stamp_ns = t_ns - t0_ns;
    if (!rows.empty() && r.stamp_ns <= rows.back().stamp_ns) return where + "time not increasing";
    r.gyro_I = Eigen::Vector3d(v[1], v[2], v[3]);
    r.acc_I = Eigen::Vector3d(v[4], v[5], v[6]);
    r.p_W = Eigen::Vector3d(v[10], v[11], v[12]);
    r.q = Eigen::Quaterniond(v[13], v[14], v[15], v[16]);
    if (std::abs(r.q.norm() - 1.0) > 1e-3) return where + "quaternion not unit";
    r.q.normalize();
    r.v_W = Eigen::Vector3d(v[17], v[18], v[19]);
    rows.push_back(r);
  }
  if (rows.size() < 1000) return "only " + std::to_string(rows.size()) + " rows";
  return "";
}

TEST(EkfBlackbird, PositionUpdatesRecoverVelocityAndAttitude) {
  std::vector<Row> rows;
  const std::string err = load(rows);
  ASSERT_TRUE(err.empty()) << kCsv << ": " << err;

  // --- Frames, established from the data. ---
  // 1) Accelerometer z: a resting or hovering IMU reads specific force against gravity, +9.81
  //    along its up axis. The mean of acc z over the flight is strongly negative, so I has z
  //    pointing down (I = x forward, y right, z down), unlike our B (z up).
  double mean_acc_z = 0.0;
  for (const Row& r : rows) mean_acc_z += r.acc_I.z() / static_cast<double>(rows.size());
  ASSERT_LT(mean_acc_z, -8.0);
  // 2) What the mocap quaternion rotates: compare the world acceleration from differentiated
  //    ground-truth velocity with R(q) acc_I + g (q = q_WI, rotates IMU vectors into W) and with
  //    R(q)^T acc_I + g (q = q_IW). The first fits, so the ground truth is the IMU's own pose
  //    in W (the source file is "stamped_groundtruth_imu").
  double res_WI = 0.0, res_IW = 0.0;
  int n_res = 0;
  for (size_t i = 1; i + 1 < rows.size(); ++i) {
    const double dt = ns_to_s(rows[i + 1].stamp_ns - rows[i - 1].stamp_ns);
    const Eigen::Vector3d a_W = (rows[i + 1].v_W - rows[i - 1].v_W) / dt;
    res_WI += (rows[i].q * rows[i].acc_I + kGravity_W - a_W).squaredNorm();
    res_IW += (rows[i].q.conjugate() * rows[i].acc_I + kGravity_W - a_W).squaredNorm();
    ++n_res;
  }
  res_WI = std::sqrt(res_WI / n_res);
  res_IW = std::sqrt(res_IW / n_res);
  std::cout << "blackbird: mean acc_z " << mean_acc_z << " m/s², accel residual q=q_WI "
            << res_WI << ", q=q_IW " << res_IW << " m/s²\n";
  ASSERT_LT(res_WI, 2.0);
  ASSERT_LT(2.0 * res_WI, res_IW);
  // 3) Forward: in this "yaw forward" flight the vehicle heads along its velocity, and the
  //    velocity expressed in I points along -y_I nearly all the time (checked below), so the
  //    IMU is mounted turned by 90° in yaw. Our B (x forward, y left, z up) therefore has x_B = -y_I, y_B = -x_I, z_B = -z_I: R_IB = [[0,-1,0],[-1,0,0],[0,0,-1]],
  //    a rotation by pi about (x_I - y_I)/sqrt(2). Then f_B = R_BI acc_I, omega_B = R_BI gyro_I
  //    and q_WB = q_WI ⊗ q_IB.
  const Eigen::Quaterniond q_IB(0.0, std::sqrt(0.5), -std::sqrt(0.5), 0.0);
  const Eigen::Matrix3d R_BI = q_IB.conjugate().toRotationMatrix();
  auto q_WB_of = [&](const Row& r) { return (r.q * q_IB).normalized(); };
  double forward = 0.0, left = 0.0, speed = 0.0;
  for (const Row& r : rows) {
    const Eigen::Vector3d v_B = q_WB_of(r).conjugate() * r.v_W;
    forward += v_B.x();
    left += v_B.y();
    speed += r.v_W.norm();
  }
  // (The rest of the speed is along z_B: the vehicle pitches forward to accelerate.)
  ASSERT_GT(forward, 0.7 * speed);
  ASSERT_LT(std::abs(left), 0.2 * speed);

  // --- Filter. ---
  EkfParams params;
  // The 100 Hz samples of a vibrating airframe are far noisier than the sensor's datasheet
  // density, and at 100 Hz aggressive motion adds integration error: inflate the densities.
  params.sigma_acc_noise = 0.2;
  params.sigma_gyro_noise = 0.005;
  params.sigma_acc_bias_rw = 0.01;
  params.sigma_gyro_bias_rw = 1e-3;
  params.init_sigma_v_mps = 3.0;   // v starts at 0; the vehicle flies at ~2 m/s
  params.init_sigma_theta_rad = 0.05;
  params.init_sigma_ba = 1.0;
  params.init_sigma_bg = 0.05;
  Ekf ekf;
  ekf.init(params);

  std::mt19937 rng(2024);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double sigma_p = 0.015;
  const int64_t delay_ns = 20'000'000;
  std::vector<msg::PoseMeasurement> queue;
  size_t next = 0;
  double sum_v2 = 0.0, sum_th2 = 0.0, max_th = 0.0;
  int n = 0, n_applied = 0;
  const int64_t warmup_ns = 2'000'000'000;
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    msg::ImuSample imu;
    imu.header.stamp_ns = r.stamp_ns;
    imu.f_B = R_BI * r.acc_I;
    imu.omega_B = R_BI * r.gyro_I;
    ekf.propagate(imu);
    // 100 Hz -> 30 Hz: take row i when floor(0.3 i) steps.
    if (i == 0 || (3 * i) / 10 != (3 * (i - 1)) / 10) {
      msg::PoseMeasurement z;
      z.header.stamp_ns = r.stamp_ns;
      z.p_WB = r.p_W + sigma_p * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      z.sigma_p_m = sigma_p;
      // Only the first pose (initialization) carries attitude, from the ground truth.
      z.has_attitude = queue.empty();
      z.q_WB = q_WB_of(r);
      queue.push_back(z);
    }
    while (next < queue.size() && queue[next].header.stamp_ns + delay_ns <= r.stamp_ns) {
      const UpdateStatus s = ekf.update_pose(queue[next++]);
      ASSERT_TRUE(s == UpdateStatus::Applied || s == UpdateStatus::Initialized)
          << "pose " << next - 1 << " status " << static_cast<int>(s);
      n_applied += s == UpdateStatus::Applied;
    }
    if (!ekf.initialized() || r.stamp_ns < warmup_ns) continue;
    const msg::StateEstimate x = ekf.estimate();
    ASSERT_EQ(x.header.stamp_ns, r.stamp_ns);
    sum_v2 += (x.v_WB - r.v_W).squaredNorm();
    const double th = x.q_WB.angularDistance(q_WB_of(r));
    sum_th2 += th * th;
    max_th = std::max(max_th, th);
    ++n;
  }
  ASSERT_GT(n, 2000);
  const double rms_v = std::sqrt(sum_v2 / n);
  const double rms_th_deg = std::sqrt(sum_th2 / n) * 180.0 / std::numbers::pi;
  const msg::StateEstimate x = ekf.estimate();
  std::cout << "blackbird: " << n_applied << " position updates; after 2 s: RMS velocity error "
            << rms_v << " m/s, RMS attitude error " << rms_th_deg << " deg (max "
            << max_th * 180.0 / std::numbers::pi << "); b_a " << x.b_a.transpose() << ", b_g "
            << x.b_g.transpose() << "\n";
  RecordProperty("rms_velocity_error_mps", std::to_string(rms_v));
  RecordProperty("rms_attitude_error_deg", std::to_string(rms_th_deg));
  EXPECT_EQ(ekf.counters().gated, 0u);
  // Measured here: 0.08 m/s and 1.1°. A broken filter does not get near: with the gyro sign
  // flipped, for one, it diverges within 1.5 s and its position updates get gated.
  EXPECT_LT(rms_v, 0.2);
  EXPECT_LT(rms_th_deg, 2.5);
}

}  // namespace
}  // namespace swiftlet::estimation
