// SPDX-License-Identifier: Apache-2.0
// IMU sensor model: samples the plant's specific force f_B and body rate omega_B with white noise
// (continuous density sigma, discrete sigma/sqrt(dt)) and random-walk biases (sigma*sqrt(dt) per
// sample), the biases drawn once at start. Deterministic for a seed.
#pragma once
#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "core/msg/imu_sample.hpp"
#include "sim/plant_state.hpp"

namespace swiftlet::sim {

struct ImuModelParams {
  double sigma_acc_noise = 4.0e-3;     // m/s²/√Hz
  double sigma_gyro_noise = 3.4e-4;    // rad/s/√Hz
  double sigma_acc_bias_rw = 6.0e-3;   // m/s³/√Hz
  double sigma_gyro_bias_rw = 3.9e-5;  // rad/s²/√Hz
  double acc_bias0_sigma = 0.05;       // m/s²
  double gyro_bias0_sigma = 5.0e-3;    // rad/s

  template <class V> void visit(V& v) {
    v.num("sigma_acc_noise", sigma_acc_noise, 0.0, 10.0, "accelerometer noise density, m/s²/√Hz");
    v.num("sigma_gyro_noise", sigma_gyro_noise, 0.0, 10.0, "gyro noise density, rad/s/√Hz");
    v.num("sigma_acc_bias_rw", sigma_acc_bias_rw, 0.0, 10.0,
          "accelerometer bias random walk, m/s³/√Hz");
    v.num("sigma_gyro_bias_rw", sigma_gyro_bias_rw, 0.0, 10.0, "gyro bias random walk, rad/s²/√Hz");
    v.num("acc_bias0_sigma", acc_bias0_sigma, 0.0, 10.0, "initial accelerometer bias 1-sigma, m/s²");
    v.num("gyro_bias0_sigma", gyro_bias0_sigma, 0.0, 10.0, "initial gyro bias 1-sigma, rad/s");
  }
};

class ImuModel {
 public:
  ImuModel(const ImuModelParams& params, uint64_t seed);
  // One reading of s; dt_s is the time since the previous reading (sets the discrete noise).
  msg::ImuSample sample(const PlantState& s, double dt_s);
  const Eigen::Vector3d& acc_bias() const { return b_acc_; }
  const Eigen::Vector3d& gyro_bias() const { return b_gyro_; }

 private:
  Eigen::Vector3d gaussian3();

  ImuModelParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d b_acc_, b_gyro_;
  uint64_t seq_ = 0;
};

}  // namespace swiftlet::sim
