// SPDX-License-Identifier: Apache-2.0
// Tasks tested as glue: step() on in-memory channels with hand-built ticks, no runtime, no threads.
#include <gtest/gtest.h>

#include "core/msg/gravity.hpp"
#include "tasks/controller_task.hpp"
#include "tasks/ekf_task.hpp"
#include "tasks/rate_loop_task.hpp"
#include "tasks/sensor_io_task.hpp"

namespace swiftlet::tasks {
namespace {

struct FakeMotors final : drivers::MotorSink {
  void write(const msg::MotorCommand& cmd) override {
    last = cmd;
    ++writes;
  }
  msg::MotorCommand last;
  int writes = 0;
};

template <class Msg, class Iface>
struct FakeSource final : Iface {
  bool read(Msg& out) override {
    if (queue.empty()) return false;
    out = queue.front();
    queue.erase(queue.begin());
    return true;
  }
  std::vector<Msg> queue;
};

TEST(SensorIoTask, FansOutEverySampleWithFreshTraceIds) {
  FakeSource<msg::ImuSample, drivers::ImuSource> imu;
  FakeSource<msg::PoseMeasurement, drivers::PoseSource> pose;
  Channel<msg::ImuSample> a("a", 8), b("b", 8);
  Channel<msg::PoseMeasurement> p("p", 8);
  imu.queue.resize(3);
  pose.queue.resize(1);
  FakeSource<msg::RangeSample, drivers::RangeSource> range;
  range.queue.resize(2);
  Channel<msg::RangeSample> r("r", 8);
  SensorIoTask task(imu, pose, SensorIoTask::Outputs{{&a, &b}, {&p}, {&r}}, &range);
  task.step(Tick{});
  EXPECT_EQ(a.pushed(), 3u);
  EXPECT_EQ(b.pushed(), 3u);
  EXPECT_EQ(p.pushed(), 1u);
  EXPECT_EQ(r.pushed(), 2u);
  msg::ImuSample s1, s2;
  ASSERT_TRUE(a.pop(s1));
  ASSERT_TRUE(a.pop(s2));
  EXPECT_LT(s1.header.trace_id, s2.header.trace_id);
  EXPECT_GT(s1.header.wall_ns, 0);
}

TEST(ControllerTask, StaysDisarmedUntilTheMissionArmsThenHovers) {
  Channel<msg::StateEstimate> est("est", 8);
  Channel<msg::ReferenceSegment> ref("ref", 8);
  Channel<msg::RateThrustCommand> out("out", 8);
  Histogram latency;
  ControllerTask task(control::PositionControllerParams{}, ControllerTask::Inputs{est, ref}, out, latency);
  msg::StateEstimate x;
  x.valid = true;
  x.p_WB = {1, 2, 3};
  est.push(x);
  task.step(Tick{0, 0, 0});
  msg::RateThrustCommand cmd;
  ASSERT_TRUE(out.pop_latest(cmd));
  EXPECT_FALSE(cmd.armed);

  msg::ReferenceSegment seg;
  seg.coeffs.col(0) = x.p_WB;
  seg.armed = true;
  ref.push(seg);
  task.step(Tick{10'000'000, 10'000'000, 1});
  ASSERT_TRUE(out.pop_latest(cmd));
  EXPECT_TRUE(cmd.armed);
  EXPECT_NEAR(cmd.c_mps2, 9.81, 1e-9);  // at the reference, at rest: hover thrust
  EXPECT_NEAR(cmd.omega_B_des.norm(), 0.0, 1e-12);
  EXPECT_EQ(cmd.header.stamp_ns, 10'000'000);
}

TEST(RateLoopTask, HoverCommandBalancesGravityAndDisarmedIsZero) {
  msg::VehicleDescription vehicle;
  control::RateController controller;
  ASSERT_TRUE(controller.init(vehicle, control::RateControllerParams{}));
  Channel<msg::ImuSample> imu("imu", 8);
  Channel<msg::RateThrustCommand> cmd_in("cmd", 8);
  Channel<msg::StateEstimate> est("est", 8);
  FakeMotors motors;
  Histogram latency;
  RateLoopTask task(controller, RateLoopTask::Inputs{imu, cmd_in, est}, RateLoopTask::Actuator{&motors, nullptr}, latency);

  task.step(Tick{0, 0, 0});
  ASSERT_EQ(motors.writes, 1);
  EXPECT_FALSE(motors.last.armed);
  for (double f : motors.last.f_des_N) EXPECT_EQ(f, 0.0);

  msg::RateThrustCommand hover;
  hover.armed = true;
  hover.c_mps2 = kGravity_mps2;
  cmd_in.push(hover);
  msg::ImuSample s;
  s.header.wall_ns = 1;  // any positive entry time enables the latency statistic
  imu.push(s);
  task.step(Tick{1'000'000, 1'000'000, 1});
  EXPECT_TRUE(motors.last.armed);
  double sum = 0;
  for (double f : motors.last.f_des_N) sum += f;
  EXPECT_NEAR(sum, vehicle.total_mass_kg() * 9.81, 1e-6);
  EXPECT_EQ(latency.count(), 1u);
}

// With an autopilot closing the rates (PX4 offboard), the rate loop hands on the command it would
// fly — the controller's, or the avoidance overlay's while it is fresh — and drives no motor.
TEST(RateLoopTask, HandsTheFlownCommandToAnAutopilotInsteadOfTheMotors) {
  struct FakeAutopilot final : drivers::RateCommandSink {
    void write(const msg::RateThrustCommand& cmd) override {
      last = cmd;
      ++writes;
    }
    msg::RateThrustCommand last;
    int writes = 0;
  } autopilot;
  msg::VehicleDescription vehicle;
  control::RateController controller;
  ASSERT_TRUE(controller.init(vehicle, control::RateControllerParams{}));
  Channel<msg::ImuSample> imu("imu", 8);
  Channel<msg::RateThrustCommand> cmd_in("cmd", 8), avoid_in("avoid", 8);
  Channel<msg::StateEstimate> est("est", 8);
  Histogram latency;
  RateLoopTask task(controller, RateLoopTask::Inputs{imu, cmd_in, est, &avoid_in}, RateLoopTask::Actuator{nullptr, &autopilot},
                    latency);
  msg::RateThrustCommand hover;
  hover.armed = true;
  hover.c_mps2 = kGravity_mps2;
  hover.omega_B_des = {0.1, -0.2, 0.3};
  cmd_in.push(hover);
  task.step(Tick{1'000'000, 1'000'000, 1});
  ASSERT_EQ(autopilot.writes, 1);
  EXPECT_EQ(autopilot.last.omega_B_des, hover.omega_B_des);
  EXPECT_EQ(autopilot.last.c_mps2, hover.c_mps2);
  EXPECT_EQ(autopilot.last.header.stamp_ns, 1'000'000);
  msg::RateThrustCommand dodge = hover;
  dodge.header.stamp_ns = 2'000'000;
  dodge.omega_B_des = {2.0, 0.0, 0.0};
  avoid_in.push(dodge);
  task.step(Tick{2'000'000, 1'000'000, 2});
  EXPECT_EQ(autopilot.last.omega_B_des, dodge.omega_B_des);  // the overlay pre-empts
  task.step(Tick{2'000'000 + RateLoopTask::kAvoidanceHold + 1'000'000, 1'000'000, 3});
  EXPECT_EQ(autopilot.last.omega_B_des, hover.omega_B_des);  // and hands back when it goes quiet
  EXPECT_EQ(autopilot.writes, 3);
}

TEST(EkfTask, PublishesInvalidUntilThePoseArrivesThenTracksIt) {
  estimation::Ekf ekf;
  ekf.init(estimation::EkfParams{});
  Channel<msg::ImuSample> imu("imu", 64);
  Channel<msg::PoseMeasurement> pose("pose", 8);
  Channel<msg::StateEstimate> out("out", 8);
  Histogram latency;
  EkfTask task(ekf, estimation::EstimatorHealthParams{}, EkfTask::Inputs{imu, pose}, {&out}, latency);
  for (int i = 1; i <= 4; ++i) {
    msg::ImuSample s;
    s.header.stamp_ns = i * 1'000'000;
    s.f_B = {0, 0, kGravity_mps2};
    imu.push(s);
  }
  task.step(Tick{4'000'000, 0, 0});
  msg::StateEstimate x;
  ASSERT_TRUE(out.pop_latest(x));
  EXPECT_FALSE(x.valid);

  msg::PoseMeasurement z;
  z.header.stamp_ns = 3'000'000;
  z.p_WB = {1, 2, 0.1};
  pose.push(z);
  for (int i = 5; i <= 8; ++i) {
    msg::ImuSample s;
    s.header.stamp_ns = i * 1'000'000;
    s.f_B = {0, 0, kGravity_mps2};
    imu.push(s);
  }
  task.step(Tick{8'000'000, 4'000'000, 1});
  ASSERT_TRUE(out.pop_latest(x));
  EXPECT_TRUE(x.valid);
  EXPECT_NEAR((x.p_WB - z.p_WB).norm(), 0.0, 1e-3);
  EXPECT_EQ(x.header.stamp_ns, 8'000'000);
}

}  // namespace
}  // namespace swiftlet::tasks
