// SPDX-License-Identifier: Apache-2.0
// The range oracle of the pillar (sim only; App. C's sensor model, Sec. C.2.1): at rate_hz it
// publishes one obstacle detection from the plant's truth — the pillar (sim/pillar.hpp) once its
// face is within the sensing range s of the vehicle's front and its centre projects into the mono
// event camera's image, else none — in that camera's frame, stamped with the truth sample's time,
// on the flight graph's external obstacle input (dodge.detector=external). The flight graph's
// latency is then its own plus perception.added_latency_s: App. C's τ, with the sensing itself
// exact. The scorer gets a copy of each detection.
#pragma once
#include <cstdint>
#include <vector>

#include "core/channel.hpp"
#include "core/msg/camera.hpp"
#include "core/msg/obstacle_detection.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/time.hpp"
#include "core/publisher.hpp"
#include "core/task.hpp"
#include "sim/pillar.hpp"

namespace swiftlet::sim {

class PillarOracleTask final : public Task {
 public:
  PillarOracleTask(const PillarParams& pillar, const msg::CameraDescription& camera, Channel<msg::StateEstimate>& truth,
                   std::vector<Channel<msg::ObstacleDetection>*> out)
      : pillar_(pillar), camera_(camera), T_BC_(camera.T_BC()), truth_(truth), out_(std::move(out)) {
    spec_.trigger = Periodic{s_to_ns(1.0 / pillar.rate_hz), 0};
  }
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;
  uint64_t detections() const { return detections_; }
  // When the oracle first saw the pillar, -1: never.
  int64_t first_seen_ns() const { return first_seen_ns_; }

 private:
  TaskSpec spec_{.name = "pillar_oracle", .trigger = Periodic{kNsPerMs, 0}, .priority = 88, .world = true};
  PillarParams pillar_;
  msg::CameraDescription camera_;
  Eigen::Isometry3d T_BC_;
  Channel<msg::StateEstimate>& truth_;
  Publisher<msg::ObstacleDetection> out_;
  msg::StateEstimate newest_;
  bool have_truth_ = false;
  uint64_t detections_ = 0;
  int64_t first_seen_ns_ = -1;
};

}  // namespace swiftlet::sim
