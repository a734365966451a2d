// SPDX-License-Identifier: Apache-2.0
#include "sim/sim_vehicle_task.hpp"

namespace swiftlet::sim {

void SimVehicleTask::step(const Tick& tick) {
  msg::MotorCommand motor;
  if (ch_.motor_in.pop_latest(motor)) plant_.set_motor_command(motor);
  msg::ArmCommand arm;
  if (ch_.arm_in.pop_latest(arm)) plant_.set_arm_command(arm);
  plant_.step();
  if (hook_ != nullptr) hook_->after_step(plant_, tick.now_ns);
  // Sensors are stamped in the runtime's clock: the sample of this tick describes the plant now.
  PlantState s = plant_.state();
  s.t_ns = tick.now_ns;
  msg::ImuSample imu = imu_.sample(s, 1e-3);
  imu.header.stamp_ns = tick.now_ns;
  ch_.imu_out.push(imu);
  pose_.observe(s);
  msg::PoseMeasurement z;
  while (pose_.pop_ready(tick.now_ns, z)) ch_.pose_out.push(z);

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
