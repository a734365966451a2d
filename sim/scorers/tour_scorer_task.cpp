// SPDX-License-Identifier: Apache-2.0
#include "sim/scorers/tour_scorer_task.hpp"

#include <numbers>

#include "pipelines/control/vehicle_extents.hpp"
#include "tasks/rate_loop_task.hpp"

namespace swiftlet::sim {

TourScorerTask::TourScorerTask(Inputs in, World world, const mission::TourMission& mission, int64_t time_limit_ns,
                               std::atomic<bool>& stop, const tasks::RateLoopTask* rate_loop)
    : in_(in), world_(world), mission_(mission),
      monitor_(world.gap, control::vehicle_extent_points_B(world.vehicle, world.plant.state().theta_rad)),
      time_limit_ns_(time_limit_ns), stop_(stop), rate_loop_(rate_loop) {}

bool TourScorerTask::success() const {
  return monitor_.passed() && !monitor_.collided() && landed_ && !crashed_ && touchdown_err_m_ <= world_.touchdown_tol_m;
}

std::string TourScorerTask::failure_reason() const {
  if (success()) return "";
  if (monitor_.collided()) return "collided with the gap frame";
  if (crashed_) return kCrashedReason;
  if (!monitor_.passed()) {
    if (timed_out_) return "time limit reached before passing the gap";
    return mission_.gap_leg().choice().found ? "did not pass the gap" : "no morphology fits the gap";
  }
  if (landed_) return "touched down " + std::to_string(touchdown_err_m_) + " m from the pad centre";
  return timed_out_ ? "time limit reached before landing" : "mission did not finish";
}

MetricDocs TourScorerTask::metric_docs() {
  static constexpr MetricDoc kDocs[] = {
      {"modes", "", "the modes the state machine entered, in order", ""},
      {"morphology_chosen", "", "what the gap was flown in: X, T, H, O, current, forced (fold_gap.force_morphology)", ""},
      {"predicted_clearance_m", "m", "the selection's clearance of that morphology in the opening (negative: it cannot fit)", ""},
      {"passed", "", "the vehicle's origin crossed the gap plane through the opening", ""},
      {"collided", "", "a propeller disk or the body crossed the plane inside the frame but outside the opening", ""},
      {"min_clearance_m", "m", "smallest distance of a crossing extent point to the opening's edge (< 0: hit)", ""},
      {"handover_s", "s", "when the landing leg took over from the gap leg; -1 if it never did", ""},
      {"landed", "", "touched down on the platform (Landed)", ""},
      {"touchdown_err_m", "m", "horizontal distance from the pad centre at touch-down; -1 if not landed", ""},
      {"time_to_land_s", "s", "from take-off to touch-down; -1 if not landed", ""},
      {"pad_detections", "", "pad detections over the flight", ""},
      {"platform_path", "", "the platform's path: line, circle or figure8", ""},
      {"platform_speed_mps", "m/s", "the platform's speed", ""},
      {"morph_steps", "", "transition steps at which the rate loop re-solved model, gains and allocation (E.3.2)", ""},
      {"crashed", "", "upside down or below the ground", ""},
  };
  return kDocs;
}

nlohmann::ordered_json TourScorerTask::metrics() const {
  const control::MorphologyChoice& c = mission_.gap_leg().choice();
  nlohmann::ordered_json modes = nlohmann::ordered_json::array();
  for (msg::MissionMode m : modes_) modes.push_back(msg::to_string(m));
  return {{"modes", modes},
          {"morphology_chosen", c.name.empty() ? "none" : c.name},
          {"predicted_clearance_m", c.clearance_m},
          {"passed", monitor_.passed()},
          {"collided", monitor_.collided()},
          {"min_clearance_m", monitor_.passed() || monitor_.collided() ? monitor_.min_clearance_m() : 0.0},
          {"handover_s", mission_.handover_ns() >= 0 ? ns_to_s(mission_.handover_ns()) : -1.0},
          {"landed", landed_},
          {"touchdown_err_m", touchdown_err_m_},
          {"time_to_land_s", landed_ && takeoff_ns_ >= 0 ? ns_to_s(landed_ns_ - takeoff_ns_) : -1.0},
          {"pad_detections", detections_},
          {"platform_path", sim::to_string(world_.platform.params().path)},
          {"platform_speed_mps", world_.platform.params().speed_mps},
          {"morph_steps", rate_loop_ != nullptr ? rate_loop_->morph_steps() : 0},
          {"crashed", crashed_}};
}

void TourScorerTask::step(const Tick& tick) {
  msg::MissionStatus st;
  while (in_.status.pop(st)) {
    status_ = st;
    if (modes_.empty() || modes_.back() != st.mode) modes_.push_back(st.mode);
  }
  if (takeoff_ns_ < 0 && status_.mode == msg::MissionMode::Takeoff) takeoff_ns_ = tick.now_ns;
  msg::TargetDetection d;
  while (in_.detections.pop(d)) ++detections_;
  // The arms move at most ~0.02 rad between two scorer steps: their extents are taken once per step.
  monitor_.set_points_B(control::vehicle_extent_points_B(world_.vehicle, world_.plant.state().theta_rad));
  msg::StateEstimate truth;
  bool have_truth = false;
  while (in_.truth.pop(truth)) {
    have_truth = true;
    if (upside_down_or_below_ground(truth)) crashed_ = true;
    monitor_.update(truth.p_WB, truth.q_WB);
  }
  if (status_.done && status_.mode == msg::MissionMode::Landed && !landed_ && have_truth) {
    landed_ = true;
    landed_ns_ = tick.now_ns;
    touchdown_err_m_ = (truth.p_WB.head<2>() - world_.platform.at(ns_to_s(tick.now_ns)).p_W.head<2>()).norm();
  }
  // The plant models neither the frame's reaction nor the moving pad's contact: a hit, a crash and
  // the touch-down (0.2 s later) end the run.
  if (monitor_.collided() || crashed_) stop_.store(true);
  if (landed_ && tick.now_ns - landed_ns_ >= 200 * kNsPerMs) stop_.store(true);
  if (tick.now_ns >= time_limit_ns_ && !landed_) {
    timed_out_ = true;
    stop_.store(true);
  }
}

}  // namespace swiftlet::sim
