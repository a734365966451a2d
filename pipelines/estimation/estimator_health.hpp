// SPDX-License-Identifier: Apache-2.0
// Estimator health monitor (issue 12): watches the vehicle EKF's pose updates and covariance and
// says whether its estimate can be flown on, and when the filter must start over.
//
//   Healthy       pose updates are being applied and the position 1-sigma is small;
//   DeadReckoning no pose applied for pose_timeout_s, or sigma_p above degraded_sigma_p_m: the
//                 IMU alone carries the estimate; its position drifts (a few cm/s with a
//                 converged bias), good enough to hold a hover for a short while;
//   Lost          dead reckoning for lost_after_s, or sigma_p above lost_sigma_p_m: the position
//                 and velocity can no longer be flown on; only the attitude (gyro-propagated) can.
//
// A rejection run — reinit_after_rejections poses in a row refused by the EKF's Mahalanobis gate
// — means the filter and its pose source disagree for good (a VIO relocalization jump, a
// diverged filter): the EKF would refuse every later pose and dead-reckon into Lost. The monitor
// then asks for a re-initialization from the newest pose (the caller resets the filter). Pure:
// updates and times in, verdicts out.
#pragma once
#include <cstdint>

#include <Eigen/Core>

#include "core/msg/state_estimate.hpp"
#include "pipelines/estimation/ekf.hpp"

namespace swiftlet::estimation {

struct EstimatorHealthParams {
  int reinit_after_rejections = 8;  // VIO at 30 Hz: ~0.27 s of refused poses
  bool reinit = true;               // false: report only (the baseline without the failsafe)
  double pose_timeout_s = 0.3;      // no pose applied for this long: DeadReckoning
  double lost_after_s = 1.0;        // dead reckoning for this long: Lost (PX4's COM_POS_FS_DELAY: 1 s)
  double degraded_sigma_p_m = 0.3;  // position 1-sigma (largest axis) above: DeadReckoning
  double lost_sigma_p_m = 1.0;      // ... above: Lost

  template <class V> void visit(V& v) {
    v.num("reinit_after_rejections", reinit_after_rejections, 1, 100000,
          "poses refused in a row by the EKF's gate before it re-initializes from the newest");
    v.flag("reinit", reinit, "re-initialize the EKF from the pose source after a rejection run");
    v.num("pose_timeout_s", pose_timeout_s, 0.01, 60.0, "no pose applied for this long: dead reckoning, s");
    v.num("lost_after_s", lost_after_s, 0.01, 600.0, "dead reckoning for this long: estimate lost, s");
    v.num("degraded_sigma_p_m", degraded_sigma_p_m, 1e-3, 100.0,
          "position 1-sigma above which the estimate is dead reckoning, m");
    v.num("lost_sigma_p_m", lost_sigma_p_m, 1e-3, 1000.0, "position 1-sigma above which it is lost, m");
  }
};

class EstimatorHealthMonitor {
 public:
  explicit EstimatorHealthMonitor(const EstimatorHealthParams& p = {}) : p_(p) {}

  // One pose update's outcome. Returns true when the filter must re-initialize from this pose
  // (the end of a rejection run, with reinit on); the run then starts over.
  bool on_update(UpdateStatus status, int64_t t_ns);
  // After the filter re-initialized (from on_update's request) at t_ns.
  void on_reinitialized(int64_t t_ns);
  // The verdict at t_ns for the filter's newest estimate.
  msg::EstimatorHealth assess(const msg::StateEstimate& x, int64_t t_ns);

  struct Counters {
    uint64_t rejection_runs = 0;   // runs that reached reinit_after_rejections
    uint64_t reinitializations = 0;
    uint64_t dead_reckoning_entries = 0;
    uint64_t lost_entries = 0;
  };
  const Counters& counters() const { return counters_; }
  msg::EstimatorHealth health() const { return health_; }

 private:
  EstimatorHealthParams p_;
  int rejected_in_a_row_ = 0;
  bool have_applied_ = false;
  int64_t last_applied_ns_ = 0;
  msg::EstimatorHealth health_ = msg::EstimatorHealth::Healthy;
  int64_t dead_reckoning_since_ns_ = 0;
  Counters counters_;
};

}  // namespace swiftlet::estimation
