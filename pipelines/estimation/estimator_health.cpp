// SPDX-License-Identifier: Apache-2.0
#include "pipelines/estimation/estimator_health.hpp"

#include "core/msg/time.hpp"

namespace swiftlet::estimation {

bool EstimatorHealthMonitor::on_update(UpdateStatus status, int64_t t_ns) {
  switch (status) {
    case UpdateStatus::Applied:
    case UpdateStatus::Initialized:
      rejected_in_a_row_ = 0;
      have_applied_ = true;
      last_applied_ns_ = t_ns;
      return false;
    case UpdateStatus::Gated:
      ++rejected_in_a_row_;
      break;
    case UpdateStatus::TooOld:  // late or reordered poses say nothing of agreement
    case UpdateStatus::FromFuture:
    case UpdateStatus::NotInitialized:
      return false;
  }
  if (rejected_in_a_row_ < p_.reinit_after_rejections) return false;
  ++counters_.rejection_runs;
  rejected_in_a_row_ = 0;
  return p_.reinit;
}

void EstimatorHealthMonitor::on_reinitialized(int64_t t_ns) {
  ++counters_.reinitializations;
  have_applied_ = true;
  last_applied_ns_ = t_ns;
}

msg::EstimatorHealth EstimatorHealthMonitor::assess(const msg::StateEstimate& x, int64_t t_ns) {
  using msg::EstimatorHealth;
  const double sigma = x.sigma_p.maxCoeff();
  const bool stale = !have_applied_ || t_ns - last_applied_ns_ > s_to_ns(p_.pose_timeout_s);
  EstimatorHealth h = EstimatorHealth::Healthy;
  if (!x.valid) {
    h = EstimatorHealth::Lost;
  } else if (stale || sigma > p_.degraded_sigma_p_m) {
    h = EstimatorHealth::DeadReckoning;
  }
  if (h == EstimatorHealth::DeadReckoning) {
    if (health_ == EstimatorHealth::Healthy) dead_reckoning_since_ns_ = t_ns;
    if (t_ns - dead_reckoning_since_ns_ > s_to_ns(p_.lost_after_s) || sigma > p_.lost_sigma_p_m) {
      h = EstimatorHealth::Lost;
    }
  }
  if (!x.valid && !have_applied_) {
    // Before the first pose there is nothing to judge: not a loss to count.
    health_ = h;
    return h;
  }
  if (h != health_) {
    if (h == EstimatorHealth::DeadReckoning) ++counters_.dead_reckoning_entries;
    if (h == EstimatorHealth::Lost) ++counters_.lost_entries;
    if (h == EstimatorHealth::Lost && health_ == EstimatorHealth::Healthy) dead_reckoning_since_ns_ = t_ns;
  }
  health_ = h;
  return h;
}

}  // namespace swiftlet::estimation
