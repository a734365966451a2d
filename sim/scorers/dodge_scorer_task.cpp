// SPDX-License-Identifier: Apache-2.0
#include "sim/scorers/dodge_scorer_task.hpp"

#include <limits>

namespace swiftlet::sim {

DodgeScorerTask::DodgeScorerTask(Inputs in, const ThrowParams& throws, Channel<ThrownObjectsSnapshot>& objects,
                                 const msg::CameraDescription& camera, double max_depth_m, bool stereo, bool avoidance,
                                 int64_t time_limit_ns, std::atomic<bool>& stop)
    : in_(in), throw_speed_mps_(throws.speed_mps), objects_(&objects), camera_(camera), T_BC_(camera.T_BC()), max_depth_m_(max_depth_m),
      stereo_(stereo), avoidance_(avoidance), time_limit_ns_(time_limit_ns), stop_(stop) {
  score_.in_view_ns.assign(static_cast<size_t>(throws.count), -1);
  score_.first_detected_ns.assign(static_cast<size_t>(throws.count), -1);
}

MetricDocs DodgeScorerTask::metric_docs() {
  static constexpr MetricDoc kDocs[] = {
    {"throws", "", "objects launched at the vehicle", ""},
    {"dodged", "", "launched objects that never came within the vehicle's bounding radius (`throw.vehicle_radius_m`)", ""},
    {"hits", "", "launched objects that did", ""},
    {"dodged_frac", "", "`dodged` / `throws` (0 without throws)", "`throws`"},
    {"avoidance", "", "the avoidance ran (`dodge.enabled`); false is the baseline", ""},
    {"stereo", "", "detections came from the vertical stereo rig (else the mono camera)", ""},
    {"throw_speed_mps", "m/s", "mean speed of the throws from launch to the aim point (`throw.speed_mps`)", ""},
    {"min_distance_m", "m", "closest any object came to the vehicle's centre (to its surface)", ""},
    {"detected", "", "launched objects with at least one matched detection", ""},
    {"detection_latency_ms_mean", "ms",
     "from an object's first truth sample in the camera's view and range to its first matched detection, mean",
     "objects detected after coming into view"},
    {"detection_pos_err_m_mean", "m", "position error of matched detections (Table D.1), mean", "`detections_matched`"},
    {"detection_pos_err_m_near", "m", "… of objects 0.2–0.5 m away along the optical axis, mean", "`detections_near`"},
    {"detection_pos_err_m_mid", "m", "… 0.5–1.0 m away, mean", "`detections_mid`"},
    {"detection_pos_err_m_far", "m", "… 1.0–1.5 m away, mean", "`detections_far`"},
    {"detections_near", "", "matched detections of objects 0.2–0.5 m away", ""},
    {"detections_mid", "", "matched detections of objects 0.5–1.0 m away", ""},
    {"detections_far", "", "matched detections of objects 1.0–1.5 m away", ""},
    {"detections_matched", "", "detected obstacles within 0.5 m of an object in flight", ""},
    {"detections_unmatched", "", "detected obstacles with no object within 0.5 m (false detections)", ""},
    {"finished", "", "the mission reported done", ""},
    {"crashed", "", "upside down or below the ground", ""},
  };
  return kDocs;
}

int DodgeScorerTask::hits() const {
  int n = 0;
  for (int i = 0; i < objects_.now().count; ++i) n += objects_.now().object(i).launched && objects_.now().object(i).hit;
  return n;
}

int DodgeScorerTask::launched() const {
  int n = 0;
  for (int i = 0; i < objects_.now().count; ++i) n += objects_.now().object(i).launched;
  return n;
}

bool DodgeScorerTask::success() const { return score_.end.finished && !score_.end.crashed && hits() == 0; }

std::string DodgeScorerTask::failure_reason() const {
  if (success()) return "";
  if (!score_.end.failure_reason.empty()) return score_.end.failure_reason;
  if (hits() > 0) return std::to_string(hits()) + " of " + std::to_string(launched()) + " thrown objects hit the vehicle";
  return "mission did not finish";
}

nlohmann::ordered_json DodgeScorerTask::metrics() const {
  const int throws = launched();
  const int hit = hits();
  double min_distance = std::numeric_limits<double>::infinity();
  int detected = 0, latencies = 0;
  double latency_sum_ms = 0.0;
  for (int i = 0; i < objects_.now().count; ++i) {
    const ThrownObject& o = objects_.now().object(i);
    if (!o.launched) continue;
    min_distance = std::min(min_distance, o.min_distance_m);
    const int64_t seen = score_.in_view_ns[static_cast<size_t>(i)];
    const int64_t found = score_.first_detected_ns[static_cast<size_t>(i)];
    if (found < 0) continue;
    ++detected;
    if (seen >= 0 && found >= seen) {
      latency_sum_ms += 1e3 * ns_to_s(found - seen);
      ++latencies;
    }
  }
  const auto mean = [](double sum, uint64_t n) { return n > 0 ? sum / static_cast<double>(n) : 0.0; };
  return {{"throws", throws},
          {"dodged", throws - hit},
          {"hits", hit},
          {"dodged_frac", throws > 0 ? static_cast<double>(throws - hit) / throws : 0.0},
          {"avoidance", avoidance_},
          {"stereo", stereo_},
          {"throw_speed_mps", throw_speed_mps_},
          {"min_distance_m", throws > 0 ? min_distance : 0.0},
          {"detected", detected},
          {"detection_latency_ms_mean", latencies > 0 ? latency_sum_ms / latencies : 0.0},
          {"detection_pos_err_m_mean", mean(score_.err_sum_all_m, score_.matched)},
          {"detection_pos_err_m_near", mean(score_.err_sum_m[0], score_.err_count[0])},
          {"detection_pos_err_m_mid", mean(score_.err_sum_m[1], score_.err_count[1])},
          {"detection_pos_err_m_far", mean(score_.err_sum_m[2], score_.err_count[2])},
          {"detections_near", score_.err_count[0]},
          {"detections_mid", score_.err_count[1]},
          {"detections_far", score_.err_count[2]},
          {"detections_matched", score_.matched},
          {"detections_unmatched", score_.unmatched},
          {"finished", score_.end.finished},
          {"crashed", score_.end.crashed}};
}

const DodgeScorerTask::Truth* DodgeScorerTask::truth_at(int64_t t_ns) const {
  const Truth* best = nullptr;
  for (size_t k = 0; k < ring_size_; ++k) {
    const Truth& tr = ring_[k];
    if (tr.t_ns <= t_ns && (best == nullptr || tr.t_ns > best->t_ns)) best = &tr;
  }
  return best;
}

void DodgeScorerTask::score_detection(const msg::ObstacleDetection& d) {
  ++score_.detections;
  const Truth* tr = truth_at(d.header.stamp_ns);
  if (tr == nullptr) return;
  const Eigen::Isometry3d T_WC = tr->T_WB * T_BC_;
  for (uint32_t k = 0; k < d.count; ++k) {
    const msg::ObstacleObservation& o = d.obstacles[k];
    if (o.depth_source == msg::ObstacleDepthSource::None) continue;
    const Eigen::Vector3d p_W = T_WC * o.p_C;
    int best = -1;
    double best_err = kMatchGate_m;
    Eigen::Vector3d best_C = Eigen::Vector3d::Zero();
    for (int i = 0; i < objects_.now().count; ++i) {
      if (!objects_.now().in_flight(i, d.header.stamp_ns)) continue;
      const Eigen::Vector3d c_W = objects_.now().pose_at(i, d.header.stamp_ns).translation();
      const double err = (p_W - c_W).norm();
      if (err <= best_err) {
        best = i;
        best_err = err;
        best_C = T_WC.inverse() * c_W;
      }
    }
    if (best < 0) {
      ++score_.unmatched;
      continue;
    }
    ++score_.matched;
    score_.err_sum_all_m += best_err;
    for (int b = 0; b < DodgeScore::kBins; ++b) {
      if (best_C.z() >= DodgeScore::kBinEdges_m[b] && best_C.z() < DodgeScore::kBinEdges_m[b + 1]) {
        score_.err_sum_m[b] += best_err;
        ++score_.err_count[b];
      }
    }
    int64_t& first = score_.first_detected_ns[static_cast<size_t>(best)];
    if (first < 0) first = d.header.stamp_ns;
  }
}

void DodgeScorerTask::step(const Tick& tick) {
  objects_.refresh();
  in_.status.pop_latest(status_);
  msg::StateEstimate truth;
  while (in_.truth.pop(truth)) {
    Truth& tr = ring_[ring_next_];
    ring_next_ = (ring_next_ + 1) % ring_.size();
    ring_size_ = std::min(ring_size_ + 1, ring_.size());
    tr.t_ns = truth.header.stamp_ns;
    tr.T_WB = Eigen::Isometry3d::Identity();
    tr.T_WB.linear() = truth.q_WB.toRotationMatrix();
    tr.T_WB.translation() = truth.p_WB;
    score_.end.observe(truth);
    const Eigen::Isometry3d T_CW = (tr.T_WB * T_BC_).inverse();
    for (int i = 0; i < objects_.now().count; ++i) {
      int64_t& seen = score_.in_view_ns[static_cast<size_t>(i)];
      if (seen >= 0 || !objects_.now().in_flight(i, tr.t_ns)) continue;
      const Eigen::Vector3d c_C = T_CW * objects_.now().pose_at(i, tr.t_ns).translation();
      Eigen::Vector2d px;
      if (c_C.z() >= DodgeScore::kBinEdges_m[0] && c_C.z() <= max_depth_m_ && camera_.project(c_C, 0.05, px) &&
          px.x() >= 0.0 && px.y() >= 0.0 && px.x() < camera_.width_px && px.y() < camera_.height_px) {
        seen = tr.t_ns;
      }
    }
  }
  while (in_.detections.pop(detection_)) score_detection(detection_);

  score_.end.step(status_.done, tick.now_ns, time_limit_ns_, stop_);
}

}  // namespace swiftlet::sim
