// SPDX-License-Identifier: Apache-2.0
#include "sim/sim_vehicle_task.hpp"

#include <algorithm>
#include <cmath>

namespace swiftlet::sim {

void SimVehicleTask::step(const Tick& tick) {
  ch_.motor_in.pop_latest(motor_);
  msg::MotorCommand delivered = motor_;
  faults_.motors(delivered, tick.now_ns);
  plant_.set_motor_command(delivered);
  if (ch_.arm_in.pop_latest(arm_)) has_arm_ = true;
  if (has_arm_) {
    msg::ArmCommand servos = arm_;
    faults_.arms(servos, plant_.state().theta_rad, tick.now_ns);
    plant_.set_arm_command(servos);
  }
  plant_.step();
  if (hook_ != nullptr) hook_->after_step(plant_, tick.now_ns);
  // Sensors are stamped in the runtime's clock: the sample of this tick describes the plant now.
  PlantState s = plant_.state();
  s.t_ns = tick.now_ns;
  if (!started_) {
    started_ = true;
    start_z_ = s.p_WB.z();
  }
  const double speed = s.v_WB.norm();
  extremes_.max_speed_mps = std::max(extremes_.max_speed_mps, speed);
  extremes_.max_tilt_rad = std::max(extremes_.max_tilt_rad, std::acos(std::clamp((s.q_WB * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0)));
  extremes_.max_height_m = std::max(extremes_.max_height_m, s.p_WB.z() - start_z_);
  if (s.p_WB.z() - start_z_ < 0.03) extremes_.max_ground_speed_mps = std::max(extremes_.max_ground_speed_mps, speed);
  msg::ImuSample imu = imu_.sample(s, 1e-3);
  imu.header.stamp_ns = tick.now_ns;
  if (faults_.imu(imu, tick.now_ns)) ch_.imu_out.push(imu);
  pose_.observe(s);
  msg::PoseMeasurement z;
  while (pose_.pop_ready(tick.now_ns, z)) {
    if (faults_.pose(z, tick.now_ns)) ch_.pose_out.push(z);
  }

  msg::StateEstimate truth;
  truth.header.stamp_ns = tick.now_ns;
  truth.header.seq = truth_seq_++;
  truth.p_WB = s.p_WB;
  truth.v_WB = s.v_WB;
  truth.q_WB = s.q_WB;
  truth.omega_B = s.omega_B;
  truth.valid = true;
  ch_.truth_out.push(truth);
  if (ch_.truth_sensors_out != nullptr) ch_.truth_sensors_out->push(truth);
  if (rec_truth_ != nullptr) rec_truth_->push(tick.now_ns, truth);
}

}  // namespace swiftlet::sim
