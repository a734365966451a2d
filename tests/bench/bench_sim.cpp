// SPDX-License-Identifier: Apache-2.0
// BM_SimStep: one 1 kHz plant step in hover with all forces active (thrust, drag torque, servos,
// body drag, gravity) and the ground contact checked (target <= 50 us, DESIGN §6).
#include <benchmark/benchmark.h>

#include "core/msg/gravity.hpp"
#include "sim/quadrotor_plant.hpp"

namespace {

void BM_SimStep(benchmark::State& state) {
  swiftlet::msg::VehicleDescription v;
  swiftlet::sim::PlantParams p;
  p.p0_W = Eigen::Vector3d(0.0, 0.0, 100.0);  // high enough to hover for the whole run
  swiftlet::sim::QuadrotorPlant plant(v, p);
  swiftlet::msg::MotorCommand cmd;
  cmd.armed = true;
  const double f = v.total_mass_kg() * swiftlet::kGravity_mps2 / 4.0;
  cmd.f_des_N = {f, f, f, f};
  plant.set_motor_command(cmd);
  for (auto _ : state) {
    plant.step();
    benchmark::DoNotOptimize(plant.state());
  }
}
BENCHMARK(BM_SimStep);

}  // namespace
