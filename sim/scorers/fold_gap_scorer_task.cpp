// SPDX-License-Identifier: Apache-2.0
#include "sim/scorers/fold_gap_scorer_task.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pipelines/control/vehicle_extents.hpp"
#include "tasks/rate_loop_task.hpp"

namespace swiftlet::sim {

FoldGapScorerTask::FoldGapScorerTask(Inputs in, const msg::GapDescription& gap, const msg::VehicleDescription& vehicle,
                                     const QuadrotorPlant& plant, const mission::FoldGapMission& mission,
                                     int64_t time_limit_ns, std::atomic<bool>& stop, const tasks::RateLoopTask* rate_loop)
    : in_(in), gap_(gap), vehicle_(vehicle), plant_(plant), mission_(mission),
      monitor_(gap, control::vehicle_extent_points_B(vehicle, plant.state().theta_rad)), time_limit_ns_(time_limit_ns),
      stop_(stop), rate_loop_(rate_loop) {}

bool FoldGapScorerTask::success() const {
  return monitor_.passed() && !monitor_.collided() && landed_ && !end_.crashed;
}

std::string FoldGapScorerTask::failure_reason() const {
  if (success()) return "";
  if (monitor_.collided()) return "collided with the gap frame";
  if (!end_.failure_reason.empty()) return end_.failure_reason;
  if (!monitor_.passed()) {
    if (mission_.choice().found) return "did not pass the gap";
    return mission_.gap_unseen() ? "the forward camera saw the gap fewer than fold_gap.min_sightings times"
                                 : "no morphology fits the gap";
  }
  return "did not land";
}

MetricDocs FoldGapScorerTask::metric_docs() {
  static constexpr MetricDoc kDocs[] = {
      {"morphology_chosen", "", "what the mission flew the gap in: X, T, H, O, current, forced (fold_gap.force_morphology)", ""},
      {"morphology_theta_deg", "deg", "its arm angles theta_1..4", ""},
      {"predicted_clearance_m", "m", "the selection's clearance of that morphology in the opening (negative: it cannot fit)", ""},
      {"passed", "", "the vehicle's origin crossed the gap plane through the opening", ""},
      {"collided", "", "a propeller disk or the body crossed the plane inside the frame but outside the opening", ""},
      {"min_clearance_m", "m", "smallest distance of a crossing extent point to the opening's edge (< 0: hit)", ""},
      {"gap_width_m", "m", "the opening's long side", ""},
      {"gap_height_m", "m", "the opening's short side", ""},
      {"gap_sightings", "", "camera mode: gap detections averaged at the approach point (0 in oracle mode)", ""},
      {"measured_width_m", "m", "the opening's long side the passage was planned for (oracle: the configured)", ""},
      {"measured_height_m", "m", "its short side", ""},
      {"measured_center_err_m", "m", "distance of the planned-for centre from the true one", ""},
      {"measured_normal_err_deg", "deg", "angle between the planned-for normal and the true one", ""},
      {"morph_steps", "", "transition steps at which the rate loop re-solved model, gains and allocation (E.3.2)", ""},
      {"landed", "", "done on the ground (Landed)", ""},
      {"crashed", "", "upside down or below the ground", ""},
  };
  return kDocs;
}

nlohmann::ordered_json FoldGapScorerTask::metrics() const {
  const control::MorphologyChoice& c = mission_.choice();
  const mission::FoldGapMission::GapEstimate& e = mission_.gap_estimate();
  nlohmann::ordered_json deg = nlohmann::ordered_json::array();
  for (double t : c.theta_rad) deg.push_back(t * 180.0 / std::numbers::pi);
  return {{"morphology_chosen", c.name.empty() ? "none" : c.name},
          {"morphology_theta_deg", deg},
          {"predicted_clearance_m", c.clearance_m},
          {"passed", monitor_.passed()},
          {"collided", monitor_.collided()},
          {"min_clearance_m", monitor_.passed() || monitor_.collided() ? monitor_.min_clearance_m() : 0.0},
          {"gap_width_m", gap_.width_m},
          {"gap_height_m", gap_.height_m},
          {"gap_sightings", e.sightings},
          {"measured_width_m", e.width_m},
          {"measured_height_m", e.height_m},
          {"measured_center_err_m", (e.center_W - gap_.center_W).norm()},
          {"measured_normal_err_deg",
           std::acos(std::min(1.0, std::abs(e.R_WG.col(2).dot(gap_.R_WG().col(2))))) * 180.0 / std::numbers::pi},
          {"morph_steps", rate_loop_ != nullptr ? rate_loop_->morph_steps() : 0},
          {"landed", landed_},
          {"crashed", end_.crashed}};
}

void FoldGapScorerTask::step(const Tick& tick) {
  in_.status.pop_latest(status_);
  // The arms move at most ~0.02 rad between two scorer steps: their extents are taken once per step.
  monitor_.set_points_B(control::vehicle_extent_points_B(vehicle_, plant_.state().theta_rad));
  msg::StateEstimate truth;
  while (in_.truth.pop(truth)) {
    end_.observe(truth);
    monitor_.update(truth.p_WB, truth.q_WB);
  }
  if (end_.step(status_.done, tick.now_ns, time_limit_ns_, stop_)) landed_ = status_.mode == msg::MissionMode::Landed;
  // A hit ends the run: the plant does not model the frame's reaction.
  if (monitor_.collided()) stop_.store(true);
}

}  // namespace swiftlet::sim
