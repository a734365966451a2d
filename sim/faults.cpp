// SPDX-License-Identifier: Apache-2.0
#include "sim/faults.hpp"

#include <algorithm>
#include <cmath>

#include "core/msg/time.hpp"

namespace swiftlet::sim {

bool FaultWindow::active(int64_t t_ns) const {
  if (for_s <= 0.0) return false;
  const int64_t t0 = s_to_ns(at_s);
  return t_ns >= t0 && t_ns < t0 + s_to_ns(for_s);
}

FaultInjector::FaultInjector(const FaultParams& p, double f_max_N, uint64_t seed)
    : p_(p), f_max_N_(f_max_N), rng_(seed), seed_(seed) {
  const auto window = [](const FaultWindow& w) {
    tasks::ComputeFaults::Window out;
    if (w.for_s > 0.0) {
      out.from_ns = s_to_ns(w.at_s);
      out.to_ns = out.from_ns + s_to_ns(w.for_s);
    }
    return out;
  };
  compute_.mpc_slow = window(p.mpc_slow);
  compute_.mpc_slow_extra_ns = s_to_ns(p.mpc_slow.extra_ms * 1e-3);
  compute_.mpc_nan = window(p.mpc_nan);
}

Eigen::Vector3d FaultInjector::unit_vector() {
  Eigen::Vector3d u(normal_(rng_), normal_(rng_), normal_(rng_));
  const double n = u.norm();
  return n > 1e-9 ? Eigen::Vector3d(u / n) : Eigen::Vector3d::UnitX();
}

bool FaultInjector::imu(msg::ImuSample& s, int64_t t_ns) {
  const double dt_s = last_imu_ns_ < 0 ? 1e-3 : ns_to_s(t_ns - last_imu_ns_);
  last_imu_ns_ = t_ns;
  if (p_.imu_dropout.active(t_ns)) {
    ++counters_.imu_dropped;
    return false;
  }
  if (p_.imu_bias_jump.active(t_ns)) {
    s.f_B.x() += p_.imu_bias_jump.acc_mps2;
    s.omega_B.z() += p_.imu_bias_jump.gyro_radps;
    ++counters_.imu_biased;
  }
  // Draws only inside the window, so a run without spikes keeps its random stream untouched.
  if (p_.imu_spike.active(t_ns) && uniform_(rng_) < p_.imu_spike.rate_hz * dt_s) {
    s.f_B += p_.imu_spike.acc_mps2 * unit_vector();
    s.omega_B += p_.imu_spike.gyro_radps * unit_vector();
    ++counters_.imu_spikes;
  }
  return true;
}

bool FaultInjector::pose(msg::PoseMeasurement& z, int64_t t_ns) {
  if (p_.pose_dropout.active(t_ns)) {
    ++counters_.poses_dropped;
    return false;
  }
  if (p_.pose_jump.active(t_ns)) {
    z.p_WB += p_.pose_jump.d_m;
    ++counters_.poses_jumped;
  }
  return true;
}

void FaultInjector::motors(msg::MotorCommand& c, int64_t t_ns) {
  if (p_.motor_weak.active(t_ns)) {
    c.f_des_N[static_cast<size_t>(p_.motor_weak.motor)] *= p_.motor_weak.scale;
    ++counters_.motor_weak_ticks;
  }
  if (p_.motor_saturation.active(t_ns)) {
    const double cap = p_.motor_saturation.max_frac * f_max_N_;
    for (double& f : c.f_des_N) f = std::min(f, cap);
    ++counters_.motor_saturated_ticks;
  }
}

void FaultInjector::arms(msg::ArmCommand& c, const std::array<double, 4>& theta_rad, int64_t t_ns) {
  if (!p_.servo_stuck.active(t_ns)) {
    stuck_latched_ = false;
    return;
  }
  const auto arm = static_cast<size_t>(p_.servo_stuck.arm);
  if (!stuck_latched_) {
    stuck_theta_rad_ = theta_rad[arm];
    stuck_latched_ = true;
  }
  c.theta_rad[arm] = stuck_theta_rad_;
  ++counters_.servo_stuck_ticks;
}

bool CameraFaults::keep_frame(int64_t t_ns) {
  if (p_.camera_blackout.active(t_ns)) {
    ++counters_.frames_blacked_out;
    return false;
  }
  if (p_.camera_drop.active(t_ns) && uniform_(rng_) < p_.camera_drop.frac) {
    ++counters_.frames_dropped;
    return false;
  }
  return true;
}

msg::Event CameraFaults::storm_event(int64_t t_ns, int width, int height) {
  ++counters_.storm_events;
  msg::Event e;
  e.t_ns = t_ns;
  e.x = static_cast<uint16_t>(std::min(width - 1, static_cast<int>(uniform_(rng_) * width)));
  e.y = static_cast<uint16_t>(std::min(height - 1, static_cast<int>(uniform_(rng_) * height)));
  e.polarity = uniform_(rng_) < 0.5 ? int8_t{1} : int8_t{-1};
  return e;
}

CameraFaults& FaultInjector::camera() {
  // Streams 1, 2, ... of the injector's seed, in the order the cameras are wired.
  cameras_.push_back(std::make_unique<CameraFaults>(p_, seed_ + 0x9e3779b97f4a7c15ULL * (cameras_.size() + 1)));
  return *cameras_.back();
}

bool FaultInjector::any_configured() const {
  for (const FaultWindow* w : {&p_.imu_dropout, static_cast<const FaultWindow*>(&p_.imu_spike),
                               static_cast<const FaultWindow*>(&p_.imu_bias_jump), &p_.pose_dropout,
                               static_cast<const FaultWindow*>(&p_.pose_jump),
                               static_cast<const FaultWindow*>(&p_.motor_weak),
                               static_cast<const FaultWindow*>(&p_.motor_saturation),
                               static_cast<const FaultWindow*>(&p_.mpc_slow), &p_.mpc_nan,
                               static_cast<const FaultWindow*>(&p_.servo_stuck),
                               static_cast<const FaultWindow*>(&p_.clock_jitter),
                               static_cast<const FaultWindow*>(&p_.missed_releases),
                               static_cast<const FaultWindow*>(&p_.recorder_stall),
                               static_cast<const FaultWindow*>(&p_.camera_drop), &p_.camera_blackout,
                               static_cast<const FaultWindow*>(&p_.event_storm)}) {
    if (w->for_s > 0.0) return true;
  }
  return false;
}

nlohmann::json FaultInjector::summary() const {
  const Counters& c = counters_;
  CameraFaults::Counters cam;
  for (const auto& k : cameras_) {
    cam.frames_dropped += k->counters().frames_dropped;
    cam.frames_blacked_out += k->counters().frames_blacked_out;
    cam.storm_events += k->counters().storm_events;
  }
  return {{"imu_dropped", c.imu_dropped},       {"imu_spikes", c.imu_spikes},
          {"imu_biased", c.imu_biased},         {"poses_dropped", c.poses_dropped},
          {"poses_jumped", c.poses_jumped},     {"motor_weak_ticks", c.motor_weak_ticks},
          {"motor_saturated_ticks", c.motor_saturated_ticks}, {"servo_stuck_ticks", c.servo_stuck_ticks},
          {"frames_dropped", cam.frames_dropped}, {"frames_blacked_out", cam.frames_blacked_out},
          {"storm_events", cam.storm_events}};
}

}  // namespace swiftlet::sim
