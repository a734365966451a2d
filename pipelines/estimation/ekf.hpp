// SPDX-License-Identifier: Apache-2.0
// Vehicle error-state EKF (DESIGN §8, thesis refs [103,104]; equations after Sola 2017,
// "Quaternion kinematics for the error-state Kalman filter", §5.3–5.4 and §7.2–7.3).
// In: msg::ImuSample at the IMU rate (propagation), msg::PoseMeasurement stamped at capture
// time and arriving up to max_delay_s later. Delayed updates roll back to the buffered state at
// (or just before) the capture stamp, correct it there and re-propagate through the stored IMU
// samples. Out: msg::StateEstimate at the newest IMU stamp. Nothing allocates after init().
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/msg/imu_sample.hpp"
#include "core/msg/pose_measurement.hpp"
#include "core/msg/state_estimate.hpp"

namespace swiftlet::estimation {

// Noise densities default to a consumer MEMS IMU (MPU-6000/ICM-20602 class).
struct EkfParams {
  double sigma_acc_noise = 0.02;      // m/s²/√Hz
  double sigma_gyro_noise = 0.002;    // rad/s/√Hz
  double sigma_acc_bias_rw = 1e-3;    // m/s³/√Hz
  double sigma_gyro_bias_rw = 1e-4;   // rad/s²/√Hz
  double init_sigma_p_m = 0.1;
  double init_sigma_v_mps = 1.0;
  double init_sigma_theta_rad = 0.1;
  double init_sigma_ba = 0.2;         // m/s²
  double init_sigma_bg = 0.02;        // rad/s
  double max_delay_s = 0.25;
  // Squared Mahalanobis distance above which a measurement is rejected. 30 is beyond the
  // 99.99 % quantile of chi²(6) (27.9) and of chi²(3) (21.1), so one threshold serves
  // pose and position-only updates and rejects essentially only real outliers.
  double gate_chi2 = 30.0;
  int buffer_len = 512;  // IMU samples kept for rollback; 512 covers 0.5 s at 1 kHz

  template <class V> void visit(V& v) {
    v.num("sigma_acc_noise", sigma_acc_noise, 0.0, 10.0,
          "accelerometer white noise density, m/s²/√Hz");
    v.num("sigma_gyro_noise", sigma_gyro_noise, 0.0, 1.0, "gyro white noise density, rad/s/√Hz");
    v.num("sigma_acc_bias_rw", sigma_acc_bias_rw, 0.0, 1.0,
          "accelerometer bias random walk, m/s³/√Hz");
    v.num("sigma_gyro_bias_rw", sigma_gyro_bias_rw, 0.0, 1.0,
          "gyro bias random walk, rad/s²/√Hz");
    v.num("init_sigma_p_m", init_sigma_p_m, 1e-6, 100.0, "initial position 1-sigma, m");
    v.num("init_sigma_v_mps", init_sigma_v_mps, 1e-6, 100.0, "initial velocity 1-sigma, m/s");
    v.num("init_sigma_theta_rad", init_sigma_theta_rad, 1e-6, 3.2,
          "initial attitude 1-sigma per axis, rad");
    v.num("init_sigma_ba", init_sigma_ba, 1e-9, 10.0, "initial accelerometer bias 1-sigma, m/s²");
    v.num("init_sigma_bg", init_sigma_bg, 1e-9, 1.0, "initial gyro bias 1-sigma, rad/s");
    v.num("max_delay_s", max_delay_s, 0.0, 10.0,
          "oldest accepted measurement age relative to the newest IMU sample, s");
    v.num("gate_chi2", gate_chi2, 0.1, 1e6,
          "Mahalanobis gate (squared distance) on the measurement residual");
    v.num("buffer_len", buffer_len, 2, 100000, "IMU/state ring buffer length, samples");
  }
};

enum class UpdateStatus {
  Applied,         // correction applied (and re-propagated to the newest sample)
  NotInitialized,  // reserved for non-initializing update paths; update_pose never returns it
  TooOld,          // older than the buffer, than max_delay_s, or than the last applied update
  FromFuture,      // stamp after the newest IMU sample
  Gated,           // Mahalanobis gate, non-finite input or singular innovation covariance
  Initialized,     // first pose: the filter was initialized from it
};

class Ekf {
 public:
  using Cov = Eigen::Matrix<double, 15, 15>;  // error state [dp dv dtheta db_a db_g]

  void init(const EkfParams& params);
  // Starts over from x0 (p, v, q, biases) at stamp_ns with the covariance from the params;
  // forgets the buffer.
  void reset(const msg::StateEstimate& x0, int64_t stamp_ns);
  // Samples must come in time order; a stamp not after the newest is ignored. Over a gap of
  // more than kMaxImuDt_s the state is held rather than integrated with a stale sample.
  void propagate(const msg::ImuSample& imu);
  UpdateStatus update_pose(const msg::PoseMeasurement& z);

  msg::StateEstimate estimate() const;
  bool initialized() const { return initialized_; }
  const Cov& covariance() const { return buffer_[newest_slot()].P; }

  struct Counters {
    uint64_t propagated = 0;
    uint64_t applied = 0;
    uint64_t too_old = 0;
    uint64_t future = 0;
    uint64_t gated = 0;
  };
  Counters counters() const { return counters_; }

  static constexpr double kMaxImuDt_s = 0.1;

 private:
  struct Nominal {
    Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
    Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
    Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
    Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  };
  // State and covariance at stamp_ns, after every update applied at this stamp; the IMU sample
  // taken at stamp_ns (has_imu false for an entry made by reset or by a pose before any IMU).
  struct Entry {
    int64_t stamp_ns = 0;
    Nominal x;
    Cov P = Cov::Zero();
    Eigen::Vector3d f_B = Eigen::Vector3d::Zero();
    Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
    bool has_imu = false;
  };

  int slot(int i) const { return (head_ + i) % capacity_; }  // i-th oldest entry
  int newest_slot() const { return size_ > 0 ? slot(size_ - 1) : head_; }
  Entry& push_back();
  int find_at_or_before(int64_t stamp_ns) const;  // logical index, -1 if older than all
  void step(const Entry& prev, Entry& cur) const;
  void repropagate_from(int i);
  Cov initial_covariance() const;
  void initialize_entry(Entry& e, const msg::PoseMeasurement& z) const;
  bool correct(Entry& e, const msg::PoseMeasurement& z) const;
  template <int M>
  bool correct_with(Entry& e, const Eigen::Matrix<double, M, 15>& H,
                    const Eigen::Matrix<double, M, 1>& r,
                    const Eigen::Matrix<double, M, M>& R) const;

  EkfParams params_;
  std::vector<Entry> buffer_;
  int capacity_ = 0;
  int head_ = 0;
  int size_ = 0;
  bool initialized_ = false;
  int64_t last_update_stamp_ns_ = 0;
  Counters counters_;
};

}  // namespace swiftlet::estimation
