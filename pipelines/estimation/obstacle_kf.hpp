// SPDX-License-Identifier: Apache-2.0
// Obstacle tracking of D.3.1 (Obstacle Correspondence, Obstacle Velocity Estimation): each
// detected obstacle's centre in W feeds a constant-velocity Kalman filter, state [p_W, v_W], with
// white-acceleration process noise, for the variable Δt between its detections (an obstacle is not
// matched in every window). The thesis takes P0 from the discrete algebraic Riccati equation's
// solution; we iterate the Riccati recursion at the nominal detection period to its fixed point at
// construction, per axis (the three axes are independent and alike). That steady state has
// converged on the velocity, which a new track has not: its velocity variance is raised to
// init_sigma_v_mps² (0 keeps the pure DARE P0), otherwise a thrown ball's first ~20 detections
// would be spent unlearning v = 0.
// Correspondence: a detection belongs to the track whose predicted centre is nearest within
// gate_radius_m ("the closest position match within a sphere", cheapest pair first); others start
// tracks; a track not seen for max_age_s is dropped. Fixed-size, nothing allocates.
#pragma once
#include <array>
#include <cstdint>
#include <span>

#include <Eigen/Core>

namespace swiftlet::estimation {

struct ObstacleKfParams {
  double sigma_accel_mps2 = 5.0;   // white-acceleration density, m/s²/√Hz (thrown objects: drag, gravity unmodelled)
  double sigma_meas_m = 0.1;       // detection position noise per axis (Table D.1: ~0.1 m mean error)
  double nominal_dt_s = 0.001;     // detection period for the DARE P0 (one per ~1 ms packet)
  double init_sigma_v_mps = 5.0;   // a new track's velocity 1-sigma; 0: the DARE value
  double gate_radius_m = 0.5;      // correspondence sphere
  double max_age_s = 0.2;          // tracks unseen this long are dropped

  template <class V> void visit(V& v) {
    v.num("sigma_accel_mps2", sigma_accel_mps2, 0.0, 1e3, "white-acceleration noise density, m/s^2/sqrt(Hz)");
    v.num("sigma_meas_m", sigma_meas_m, 1e-4, 10.0, "detection position noise per axis, m");
    v.num("nominal_dt_s", nominal_dt_s, 1e-5, 1.0, "detection period the DARE initial covariance is solved for, s");
    v.num("init_sigma_v_mps", init_sigma_v_mps, 0.0, 100.0, "new track velocity 1-sigma (0: the DARE value), m/s");
    v.num("gate_radius_m", gate_radius_m, 1e-3, 100.0, "correspondence gate radius, m");
    v.num("max_age_s", max_age_s, 1e-3, 100.0, "tracks unseen this long are dropped, s");
  }
};

class ObstacleKf {
 public:
  using State = Eigen::Matrix<double, 6, 1>;
  using Cov = Eigen::Matrix<double, 6, 6>;

  explicit ObstacleKf(const ObstacleKfParams& params = {});
  void init(const Eigen::Vector3d& p_W, int64_t t_ns);
  // Propagates to t_ns (no-op for earlier times) by the constant-velocity model.
  void predict(int64_t t_ns);
  // predict(t_ns), then the position update.
  void update(const Eigen::Vector3d& z_W, int64_t t_ns);
  // Position predicted at t_ns without changing the filter.
  Eigen::Vector3d predicted_position(int64_t t_ns) const;

  Eigen::Vector3d p_W() const { return x_.head<3>(); }
  Eigen::Vector3d v_W() const { return x_.tail<3>(); }
  const Cov& covariance() const { return P_; }
  int64_t time_ns() const { return t_ns_; }
  // The per-axis [p, v] covariance a new track starts with (DARE, velocity raised).
  const Eigen::Matrix2d& initial_axis_covariance() const { return P0_axis_; }

 private:
  ObstacleKfParams params_;
  Eigen::Matrix2d P0_axis_;
  State x_ = State::Zero();
  Cov P_ = Cov::Identity();
  int64_t t_ns_ = 0;
};

struct ObstacleTrack {
  uint32_t id = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  int64_t t_ns = 0;            // time of p_W, v_W (the last update)
  int64_t last_seen_ns = 0;
  uint32_t updates = 0;        // detections fused
};

class ObstacleTracker {
 public:
  static constexpr int kMaxTracks = 8;

  explicit ObstacleTracker(const ObstacleKfParams& params = {});
  // The obstacle centres in W detected at t_ns (one detection message). Returns how many started
  // new tracks; detections beyond free track slots are counted in dropped(). When given (at least
  // centers_W.size() long), track_of[j] is the index of the track detection j updated or started,
  // -1 if it was dropped; valid until the next update() or prune().
  int update(int64_t t_ns, std::span<const Eigen::Vector3d> centers_W, std::span<int> track_of = {});
  // Drops tracks unseen for max_age_s at t_ns (update() does it too).
  void prune(int64_t t_ns);

  int size() const { return n_; }
  ObstacleTrack track(int i) const;
  const ObstacleKf& filter(int i) const { return kf_[i]; }
  uint64_t dropped() const { return dropped_; }
  void reset() { n_ = 0; }

 private:
  ObstacleKfParams params_;
  std::array<ObstacleKf, kMaxTracks> kf_;
  std::array<uint32_t, kMaxTracks> id_{};
  std::array<int64_t, kMaxTracks> last_seen_{};
  std::array<uint32_t, kMaxTracks> updates_{};
  int n_ = 0;
  uint32_t next_id_ = 1;
  uint64_t dropped_ = 0;
};

}  // namespace swiftlet::estimation
