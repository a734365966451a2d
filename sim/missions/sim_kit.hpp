// SPDX-License-Identifier: Apache-2.0
// The simulator's half of a mission kit: the world the mission flies in (targets, cameras,
// sensors beyond IMU and pose, the VIO's landmarks) and the scorer that judges it against
// ground truth. One per mission name, listed in sim/missions/registry.cpp; the flight half
// (state machine, parameters, what the flight graph wires) is tasks/mission_kit.hpp.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/channel.hpp"
#include "core/channel_set.hpp"
#include "core/runtime.hpp"
#include "sim/landmark_visibility.hpp"
#include "sim/pose_sensor.hpp"
#include "sim/quadrotor_plant.hpp"
#include "sim/scene_markers.hpp"
#include "sim/scorers/metric_doc.hpp"
#include "sim/scorers/scorer_task.hpp"
#include "sim/sim_config.hpp"
#include "tasks/flight_graph.hpp"

namespace swiftlet::sim {

// What a world may wire: its own channels, the plant's truth at the sensor tasks' rate (when it
// asked for it), and the flight graph's optional inputs and observers.
struct WorldContext {
  ChannelSet& channels;
  Channel<msg::StateEstimate>* truth_sensors;
  tasks::FlightGraph::Bindings& bindings;
  bool recording = false;  // a recorder will poll moving_objects()
  FaultInjector* faults = nullptr;  // the camera tasks take their faults from it (camera())
};

// What a scorer reads: plant truth at 1 kHz, the mission's references and modes, the stop flag it
// raises to end the run; the VIO model and the flight graph for after-run metrics.
struct ScorerContext {
  Channel<msg::StateEstimate>& truth;
  Channel<msg::ReferenceSegment>& reference;
  Channel<msg::MissionStatus>& status;
  std::atomic<bool>& stop;
  const PoseSensor& pose_sensor;
  const tasks::FlightGraph& flight;
  const QuadrotorPlant* plant = nullptr;  // the plant's own state (the arms' angles: fold_gap's collisions)
};

class MissionWorld {
 public:
  virtual ~MissionWorld() = default;
  // What the simulated VIO tracks (landmarks, occluding walls); empty: it never degrades.
  virtual LandmarkWorld vio_world() const { return {}; }
  // Free rigid bodies the plant's Simbody world must hold (thrown objects) and what moves them
  // after every plant step (attached once the plant exists); none by default.
  virtual std::vector<FreeBodySpec> free_bodies() const { return {}; }
  virtual PlantStepHook* plant_hook() { return nullptr; }
  // Sensor tasks of this world need the plant's truth (cameras, rangefinder).
  virtual bool needs_truth() const { return false; }
  // The scorer reads the mission's references (else no observer channel is filled).
  virtual bool observes_reference() const { return true; }
  // Builds the world's sensors and binds them into the flight graph's optional inputs.
  virtual void bind(WorldContext& /*ctx*/) {}
  // Adds the world's tasks; they run after the plant and before the flight graph.
  virtual void add_to(RuntimeBase& /*runtime*/) {}
  virtual std::unique_ptr<ScorerTask> make_scorer(ScorerContext& ctx) = 0;
  // What Foxglove's 3D panel should draw of this world (a foxglove.SceneUpdate), or null.
  virtual nlohmann::json scene() const { return nullptr; }
  // The world's own blocks for summary.json after the run (name -> object), e.g. its sensors'
  // render and drop counts; null: none.
  virtual nlohmann::json summary() const { return nullptr; }
  // The world's moving objects at t_ns for the same panel (at most out.size()); none by default.
  virtual size_t moving_objects(int64_t /*t_ns*/, std::span<SceneObjectPose> /*out*/) const { return 0; }
};

struct SimKit {
  const char* name;  // the flight kit's name
  // `cfg` is the run's configuration, owned by the sim graph; a world may fill in what the world
  // defines for the flight graph (the pad's tags) and keep a reference.
  std::unique_ptr<MissionWorld> (*make)(SimConfig& cfg, uint64_t seed);
  // The metrics its scorer writes (`swiftlet metrics`, the README's glossary).
  MetricDocs (*metric_docs)();
  // The world's sections it reads beyond plant and vio ("platform", "pad",
  // "landing_sim", "rangefinder", "fault", "ground", "render").
  std::span<const char* const> sections = {};
};

const std::vector<const SimKit*>& sim_kits();
const SimKit* find_sim_kit(const std::string& name);

// Independent, reproducible noise streams per simulated part, all derived from the one seed.
inline uint64_t stream_seed(uint64_t seed, uint64_t stream) { return seed * 0x9E3779B97F4A7C15ULL + stream; }

}  // namespace swiftlet::sim
