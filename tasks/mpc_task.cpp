// SPDX-License-Identifier: Apache-2.0
#include "tasks/mpc_task.hpp"

#include "core/clock.hpp"
#include "core/msg/reference_sampling.hpp"
#include "pipelines/control/pampc/pampc_reference.hpp"

namespace swiftlet::tasks {

MpcTask::MpcTask(control::pampc::PampcRti& mpc, const control::PositionControllerParams& fallback,
                 int64_t deadline_ns, Inputs in, Channel<msg::RateThrustCommand>& out, Histogram& imu_to_command_ns)
    : mpc_(mpc), fallback_(fallback), deadline_ns_(deadline_ns), in_(in), out_(out, imu_to_command_ns) {}

void MpcTask::step(const Tick& tick) {
  const bool fresh = in_.estimate.pop_latest(estimate_);
  in_.reference.pop_latest(reference_);
  if (fresh) trace_stage(stage_mpc_, estimate_.header.trace_id);
  msg::RateThrustCommand cmd;
  if (reference_.armed && estimate_.valid) {
    control::pampc::StateVec x;
    x.segment<3>(0) = estimate_.p_WB;
    x.segment<4>(3) << estimate_.q_WB.w(), estimate_.q_WB.x(), estimate_.q_WB.y(), estimate_.q_WB.z();
    x.segment<3>(7) = estimate_.v_WB;
    if (!active_) {
      mpc_.reset(x);
      active_ = true;
    }
    const double g = mpc_.model().params().gravity_mps2;
    const int64_t dt_ns = s_to_ns(mpc_.model().params().dt_s);
    for (int k = 0; k <= control::pampc::kHorizon; ++k) {
      mpc_.set_reference(k, control::pampc::stage_reference(msg::sample(reference_, tick.now_ns + k * dt_ns), g));
    }
    const int64_t t0 = monotonic_now_ns();
    mpc_.prepare();
    const control::pampc::PampcRti::Result r = mpc_.feedback(x);
    const int64_t solve = monotonic_now_ns() - t0;
    stats_.solve_ns.record(solve);
    ++stats_.solves;
    if (solve > deadline_ns_) ++stats_.overruns;
    if (r.ok) {
      cmd.armed = true;
      cmd.c_mps2 = r.u0(0);
      cmd.omega_B_des = r.u0.segment<3>(1);
    } else {
      ++stats_.failures;
      mpc_.reset(x);  // the guess is unusable: start again from the estimate next tick
      cmd = control::position_control(estimate_, msg::sample(reference_, tick.now_ns), fallback_);
    }
  } else {
    active_ = false;
  }
  out_.publish(tick, cmd, estimate_.header, fresh);
}

}  // namespace swiftlet::tasks
