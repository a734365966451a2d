// SPDX-License-Identifier: Apache-2.0
// Scores a `dodge` run against ground truth (sim only), 100 Hz, lowest priority: per thrown object
// whether it hit the vehicle (ThrownObjects' hit test at every plant step) and how close it came;
// the event detector's detections matched to the objects in flight, with the position error of
// each matched detection (its centre through the true body pose at its stamp, against the
// object's true centre then) by the object's distance along the camera's optical axis in the bins
// of Table D.1 (0.2–0.5, 0.5–1.0, 1.0–1.5 m); and the detection latency, from the first 1 kHz
// truth sample at which an object is in the camera's view and range (0.2 m to the detector's
// max_depth_m along the optical axis, its centre projecting into the image) to its first matched
// detection. Ends the run when the mission is done (after the last throw's flight), at a crash or
// at the time limit.
#pragma once
#include <array>
#include <atomic>
#include <string>
#include <vector>

#include "core/channel.hpp"
#include "core/msg/camera.hpp"
#include "core/msg/mission_status.hpp"
#include "core/msg/obstacle_detection.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/time.hpp"
#include "core/task.hpp"
#include "sim/scorers/metric_doc.hpp"
#include "sim/scorers/scorer_task.hpp"
#include "sim/thrown_objects.hpp"

namespace swiftlet::sim {

struct DodgeScore {
  static constexpr int kBins = 3;  // Table D.1's distance bins
  static constexpr std::array<double, kBins + 1> kBinEdges_m = {0.2, 0.5, 1.0, 1.5};
  std::vector<int64_t> in_view_ns;        // per object: first in the camera's view and range, -1 never
  std::vector<int64_t> first_detected_ns; // per object: first matched detection's stamp, -1 never
  std::array<double, kBins> err_sum_m{};
  std::array<uint64_t, kBins> err_count{};
  double err_sum_all_m = 0.0;
  uint64_t matched = 0;    // detected obstacles matched to an object in flight
  uint64_t unmatched = 0;  // detected obstacles with no object within the gate (false detections)
  uint64_t detections = 0; // detection messages seen
  RunEnd end;
};

class DodgeScorerTask final : public ScorerTask {
 public:
  struct Inputs {
    Channel<msg::StateEstimate>& truth;
    Channel<msg::MissionStatus>& status;
    Channel<msg::ObstacleDetection>& detections;  // observer copy of the event detector's output
  };
  // camera: the one whose detections are scored (mono, or the stereo rig's top); max_depth_m: the
  // detector's range (D.3.4), the far edge of "in range".
  // objects: the thrown objects' snapshots from the plant (ThrownObjects::publish_to).
  DodgeScorerTask(Inputs in, const ThrowParams& throws, Channel<ThrownObjectsSnapshot>& objects,
                  const msg::CameraDescription& camera, double max_depth_m,
                  bool stereo, bool avoidance, int64_t time_limit_ns, std::atomic<bool>& stop);
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  const DodgeScore& score() const { return score_; }
  bool success() const override;
  std::string failure_reason() const override;
  nlohmann::ordered_json metrics() const override;
  static MetricDocs metric_docs();
  // A detection this close to an object's true centre is that object's (the tracker's gate).
  static constexpr double kMatchGate_m = 0.5;

 private:
  struct Truth {
    int64_t t_ns = 0;
    Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
  };
  const Truth* truth_at(int64_t t_ns) const;
  void score_detection(const msg::ObstacleDetection& d);
  int hits() const;
  int launched() const;

  TaskSpec spec_{.name = "scorer", .trigger = Periodic{10 * kNsPerMs, 0}, .priority = 10, .world = true};
  Inputs in_;
  double throw_speed_mps_;
  ThrownObjectsReader objects_;
  msg::CameraDescription camera_;
  Eigen::Isometry3d T_BC_;
  double max_depth_m_;
  bool stereo_;
  bool avoidance_;
  int64_t time_limit_ns_;
  std::atomic<bool>& stop_;
  // The last 64 ms of truth: detections are scored against the pose at their stamp (<= ~1 ms old).
  std::array<Truth, 64> ring_{};
  size_t ring_next_ = 0, ring_size_ = 0;
  msg::MissionStatus status_;
  msg::ObstacleDetection detection_;
  DodgeScore score_;
};

}  // namespace swiftlet::sim
