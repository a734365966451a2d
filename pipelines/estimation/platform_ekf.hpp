// SPDX-License-Identifier: Apache-2.0
// Landing-platform EKF (App. F.2.3). State x = [p_x, p_y, p_z, theta, v_t, omega]: the
// non-holonomic ground-vehicle model (F.2) — p_x' = v_t cos theta, p_y' = v_t sin theta,
// p_z' = 0, theta' = u_1, v_t' = u_2 — with u_2 white noise (constant speed, as F.2.3 assumes) and
// u_1 = omega carried as a random-walk state: F.2.3 invites "prior information about the motion";
// a turn rate lets one filter predict straight lines (omega -> 0), circles and figure-eights.
// With sigma_omega_rw = 0 and init_sigma_omega = 0 it is exactly F.2 with u_1 = 0.
// Measurements: platform positions in W from tag detection (F.2.2), stamped at capture time (F.3).
//
// Turn-rate changes (the figure-eight's flip from +v/r to -v/r at its crossing) are what a
// random-walk turn rate follows worst: a density low enough for a steady circle adapts over
// ~0.5 s, while at 4.2 m/s the pad leaves a down camera's view at 1.5 m in about that time. So
// the filter is an interacting multiple model (IMM, Blom & Bar-Shalom 1988) of two copies of this
// model: "steady" with sigma_omega_rw and "manoeuvre" with maneuver_sigma_omega_rw, mixed and
// weighted by their detection likelihoods, switching as a Markov chain (maneuver_rate_hz,
// maneuver_duration_s). A flip raises the manoeuvre model's weight within a few detections,
// which lets the turn rate jump. maneuver_sigma_omega_rw = 0 is the single EKF.
// The state is initialized from two detections init_baseline_s apart (position, heading and
// speed from their difference) because theta is unobservable while v_t is zero. Missing
// detections only let the covariance grow (F.4.5). Fixed-size; nothing allocates.
#pragma once
#include <cstdint>

#include <Eigen/Core>

namespace swiftlet::estimation {

struct PlatformEkfParams {
  double sigma_z_m = 0.05;            // detection position noise per axis
  double sigma_accel_mps2 = 0.3;      // white-noise tangential acceleration (u_2), m/s²/√Hz·… density
  double sigma_omega_rw = 0.1;        // turn-rate random walk, rad/s²/√Hz
  double sigma_pz_rw = 0.02;          // platform height random walk, m/√s
  double init_sigma_theta_rad = 0.5;
  double init_sigma_v_mps = 1.0;
  double init_sigma_omega_radps = 0.5;
  double init_baseline_s = 0.2;       // second detection at least this long after the first
  double max_init_gap_s = 1.0;        // older first detections are replaced
  double gate_chi2 = 16.3;            // chi²(3) 99.9 %
  double max_step_s = 0.01;           // propagation sub-step
  int reinit_after_rejections = 5;    // this many gated detections in a row re-initialize
  double maneuver_sigma_omega_rw = 0.0;  // IMM manoeuvre model's turn-rate density; 0 = no IMM
  double maneuver_rate_hz = 0.2;      // steady -> manoeuvre switching rate
  double maneuver_duration_s = 0.5;   // mean time in the manoeuvre model

  template <class V> void visit(V& v) {
    v.num("sigma_z_m", sigma_z_m, 1e-4, 10.0, "detection position noise per axis, m");
    v.num("sigma_accel_mps2", sigma_accel_mps2, 0.0, 100.0, "tangential acceleration noise density (u_2)");
    v.num("sigma_omega_rw", sigma_omega_rw, 0.0, 100.0, "turn-rate random walk density, rad/s^2/sqrt(Hz)");
    v.num("sigma_pz_rw", sigma_pz_rw, 0.0, 10.0, "platform height random walk, m/sqrt(s)");
    v.num("init_sigma_theta_rad", init_sigma_theta_rad, 1e-4, 10.0, "initial heading 1-sigma, rad");
    v.num("init_sigma_v_mps", init_sigma_v_mps, 1e-4, 100.0, "initial speed 1-sigma, m/s");
    v.num("init_sigma_omega_radps", init_sigma_omega_radps, 0.0, 10.0, "initial turn-rate 1-sigma, rad/s");
    v.num("init_baseline_s", init_baseline_s, 0.01, 10.0, "time between the two initializing detections, s");
    v.num("max_init_gap_s", max_init_gap_s, 0.02, 100.0, "first detection older than this restarts the init, s");
    v.num("gate_chi2", gate_chi2, 1.0, 1e6, "squared Mahalanobis distance rejecting a detection");
    v.num("max_step_s", max_step_s, 1e-4, 1.0, "longest propagation sub-step, s");
    v.num("reinit_after_rejections", reinit_after_rejections, 1, 1000000,
          "consecutive gated detections that restart the filter from the newest one");
    v.num("maneuver_sigma_omega_rw", maneuver_sigma_omega_rw, 0.0, 1000.0,
          "IMM manoeuvre model's turn-rate random walk density (0: single EKF)");
    v.num("maneuver_rate_hz", maneuver_rate_hz, 1e-6, 100.0, "IMM steady-to-manoeuvre switching rate, 1/s");
    v.num("maneuver_duration_s", maneuver_duration_s, 1e-3, 100.0, "IMM mean manoeuvre duration, s");
  }
};

// Platform state at a time, for planning (F.2.4): position, velocity and acceleration in W.
struct PlatformPrediction {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();
  double theta_rad = 0.0;
};

class PlatformEkf {
 public:
  static constexpr int kN = 6;
  using State = Eigen::Matrix<double, kN, 1>;
  using Cov = Eigen::Matrix<double, kN, kN>;
  enum class Update { Initializing, Initialized, Accepted, Rejected, Stale };

  explicit PlatformEkf(const PlatformEkfParams& params = {});
  void reset() {
    initialized_ = false;
    have_first_ = false;
  }

  // A detected platform position in W, captured at t_ns. Stale: older than the filter's time.
  Update update(const Eigen::Vector3d& z_W, int64_t t_ns);
  // Model prediction at t_ns (>= time_ns(); earlier times return the current state).
  PlatformPrediction predict(int64_t t_ns) const;

  bool initialized() const { return initialized_; }
  int64_t time_ns() const { return t_ns_; }
  // The IMM's combined estimate (the single EKF's without a manoeuvre model).
  const State& state() const { return x_; }
  const Cov& covariance() const { return P_; }
  // Weight of the manoeuvre model, 0 without one.
  double maneuver_probability() const { return models_ == 2 ? mu_[1] : 0.0; }
  uint64_t rejected() const { return rejected_; }
  uint64_t reinits() const { return reinits_; }

  // The model (F.2 + turn rate) integrated over dt, with its Jacobian (for tests).
  static State propagate(const State& x, double dt, Cov* F = nullptr);

 private:
  struct Model {
    State x = State::Zero();
    Cov P = Cov::Zero();
    double sigma_omega_rw = 0.0;
  };
  static void predict_model(Model& m, double dt_s, const PlatformEkfParams& params);
  void mix(double dt_s);
  void combine();
  PlatformEkfParams params_;
  int models_ = 1;
  Model model_[2];
  double mu_[2] = {1.0, 0.0};
  bool initialized_ = false;
  bool have_first_ = false;
  Eigen::Vector3d first_z_ = Eigen::Vector3d::Zero();
  int64_t first_t_ns_ = 0;
  int64_t t_ns_ = 0;
  State x_ = State::Zero();
  Cov P_ = Cov::Zero();
  uint64_t rejected_ = 0;
  int rejected_run_ = 0;
  uint64_t reinits_ = 0;
};

}  // namespace swiftlet::estimation
