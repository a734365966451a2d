// SPDX-License-Identifier: Apache-2.0
#include "sim/imu_model.hpp"

#include <cmath>

namespace swiftlet::sim {

ImuModel::ImuModel(const ImuModelParams& params, uint64_t seed) : params_(params), rng_(seed) {
  b_acc_ = params_.acc_bias0_sigma * gaussian3();
  b_gyro_ = params_.gyro_bias0_sigma * gaussian3();
}

Eigen::Vector3d ImuModel::gaussian3() {
  // Sequenced explicitly: the order of draws is part of the determinism contract.
  const double x = normal_(rng_);
  const double y = normal_(rng_);
  const double z = normal_(rng_);
  return {x, y, z};
}

msg::ImuSample ImuModel::sample(const PlantState& s, double dt_s) {
  const double sqrt_dt = std::sqrt(dt_s);
  b_acc_ += params_.sigma_acc_bias_rw * sqrt_dt * gaussian3();
  b_gyro_ += params_.sigma_gyro_bias_rw * sqrt_dt * gaussian3();
  msg::ImuSample out;
  out.header.stamp_ns = s.t_ns;
  out.header.seq = seq_++;
  out.f_B = s.f_B + b_acc_ + (params_.sigma_acc_noise / sqrt_dt) * gaussian3();
  out.omega_B = s.omega_B + b_gyro_ + (params_.sigma_gyro_noise / sqrt_dt) * gaussian3();
  return out;
}

}  // namespace swiftlet::sim
