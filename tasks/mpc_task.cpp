// SPDX-License-Identifier: Apache-2.0
#include "tasks/mpc_task.hpp"

#include <limits>

#include <cmath>

#include "core/clock.hpp"
#include "core/msg/reference_sampling.hpp"
#include "pipelines/control/pampc/pampc_reference.hpp"

namespace swiftlet::tasks {

namespace {

control::pampc::StateVec state_of(const msg::StateEstimate& e) {
  control::pampc::StateVec x;
  x.segment<3>(0) = e.p_WB;
  x.segment<4>(3) << e.q_WB.w(), e.q_WB.x(), e.q_WB.y(), e.q_WB.z();
  x.segment<3>(7) = e.v_WB;
  return x;
}

double yaw_of(const control::pampc::StateVec& x) {
  const double w = x(3), qx = x(4), qy = x(5), qz = x(6);
  return std::atan2(2.0 * (w * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

}  // namespace

MpcTask::MpcTask(control::pampc::PampcRti& mpc, const control::PositionControllerParams& fallback,
                 int64_t deadline_ns, Inputs in, Channel<msg::RateThrustCommand>& out, Histogram& imu_to_command_ns)
    : mpc_(mpc), fallback_(fallback), deadline_ns_(deadline_ns), in_(in), out_(out, imu_to_command_ns) {}

bool MpcTask::prepare_for(int64_t t_ns, const control::pampc::StateVec& x0_pred) {
  const double g = mpc_.model().params().gravity_mps2;
  const int64_t dt_ns = s_to_ns(mpc_.model().params().dt_s);
  for (int k = 0; k <= control::pampc::kHorizon; ++k) {
    msg::ReferenceState r = msg::sample(reference_, t_ns + k * dt_ns);
    // No heading from the mission (B.5.2, darkness): the attitude reference keeps the guess's own
    // yaw, so yaw costs nothing to first order and the perception term alone turns the vehicle.
    if (reference_.heading_free) r.yaw_rad = yaw_of(mpc_.states()[static_cast<size_t>(k)]);
    mpc_.set_reference(k, control::pampc::stage_reference(r, g));
  }
  if (reference_.has_poi) mpc_.set_point_of_interest(reference_.poi_W);
  mpc_.set_perception_active(reference_.has_poi);
  const bool ok = mpc_.prepare(x0_pred);
  stats_.qp_iterations += static_cast<uint64_t>(mpc_.last_qp().iterations);
  return ok;
}

void MpcTask::step(const Tick& tick) {
  const bool fresh = pop_latest_traced(in_.estimate, estimate_, stage_superseded_);
  in_.reference.pop_latest(reference_);
  if (fresh) trace_stage(stage_mpc_, estimate_.header.trace_id);
  msg::RateThrustCommand cmd;
  if (!reference_.armed || !estimate_.valid) {
    active_ = false;
    out_.publish(tick, cmd, estimate_.header, fresh);
    return;
  }
  const control::pampc::StateVec x = state_of(estimate_);
  const int64_t t0 = monotonic_now_ns();
  if (!active_) {
    // Cold start (arming, or after a failure): this tick prepares and feeds back at once.
    mpc_.reset(x);
    if (!prepare_for(tick.now_ns, x)) ++stats_.failures;
    active_ = true;
  }
  control::pampc::PampcRti::Result r = mpc_.feedback(x);
  if (faults_ != nullptr && faults_->mpc_nan.active(tick.now_ns)) r.u0(0) = std::numeric_limits<double>::quiet_NaN();
  if (r.ok && !r.u0.allFinite()) {  // the solver's own check missed it: never fly it
    r.ok = false;
    ++stats_.non_finite;
    active_ = false;
  }
  const int64_t t1 = monotonic_now_ns();
  if (r.ok) {
    cmd.armed = true;
    cmd.c_mps2 = r.u0(0);
    cmd.omega_B_des = r.u0.segment<3>(1);
    in_fallback_ = false;
  } else {
    ++stats_.fallback_ticks;
    if (!in_fallback_) ++stats_.fallback_entries;
    in_fallback_ = true;
    cmd = control::position_control(estimate_, msg::sample(reference_, tick.now_ns), fallback_);
  }
  out_.publish(tick, cmd, estimate_.header, fresh);

  // Preparation for the next tick, off the estimate -> command path.
  const control::pampc::InputVec u_applied(cmd.c_mps2, cmd.omega_B_des.x(), cmd.omega_B_des.y(), cmd.omega_B_des.z());
  const int64_t period_ns = std::get<Periodic>(spec_.trigger).period_ns;
  if (!prepare_for(tick.now_ns + period_ns, mpc_.predict(x, u_applied, ns_to_s(period_ns)))) {
    ++stats_.failures;
    active_ = false;  // the guess is unusable: restart from the estimate next tick
  }
  if (faults_ != nullptr && faults_->mpc_slow.active(tick.now_ns)) {
    // CPU time, not sleep: the runtimes judge overruns on it (a sleep in lockstep costs none).
    const int64_t burn_to = thread_cpu_now_ns() + faults_->mpc_slow_extra_ns;
    while (thread_cpu_now_ns() < burn_to) {
    }
  }
  const int64_t t2 = monotonic_now_ns();
  ++stats_.solves;
  stats_.feedback_ns.record(t1 - t0);
  stats_.solve_ns.record(t2 - t0);
  if (t2 - t0 > deadline_ns_) ++stats_.overruns;
}

}  // namespace swiftlet::tasks
