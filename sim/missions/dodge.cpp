// SPDX-License-Identifier: Apache-2.0
// World of `dodge` (App. D): a textured ground under a bright sky, objects thrown at the vehicle
// as free bodies of the plant's Simbody world (ThrownObjects, `throw.*`), and the vehicle's event
// camera(s) rendering it all into events (`event_camera.*`: mono, or the vertical stereo rig with
// `event_camera.stereo=true`). Scored on hits and on the detector's accuracy and latency.
//
// With `pillar.enabled` (and dodge.detector=external) it is App. C's closed-loop validation
// instead: a static pillar on the fly-to-goal line, seen by a range oracle (PillarOracleTask) that
// feeds the flight graph's external obstacle input, scored on hitting it (PillarScorerTask); no
// event camera runs.
#include <array>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "sim/missions/sim_kit.hpp"
#include "sim/pillar_oracle_task.hpp"
#include "sim/scorers/pillar_scorer_task.hpp"
#include "sim/render/surfaces.hpp"
#include "sim/scorers/dodge_scorer_task.hpp"
#include "sim/sim_event_camera_task.hpp"
#include "sim/thrown_objects.hpp"
#include "pipelines/mission/dodge_mission.hpp"

namespace swiftlet::sim {

namespace {

class DodgeWorld final : public MissionWorld {
 public:
  DodgeWorld(SimConfig& cfg, uint64_t seed)
      : cfg_(cfg), seed_(seed), objects_(cfg.throws, stream_seed(seed, 6)),
        cameras_(event_cameras(cfg.vehicle().event_camera, cfg.event_camera.stereo)) {
    const bool external =
        cfg.flight.mission_as<mission::DodgeMissionParams>().detector == mission::DodgeMissionParams::Detector::External;
    if (cfg.pillar.enabled != external) {
      throw std::runtime_error(
          "dodge: pillar.enabled and dodge.detector=external go together (the pillar's oracle is the simulator's external "
          "detector; the event camera sees thrown objects)");
    }
    add_ground(scene_, cfg.ground);
  }
  std::vector<FreeBodySpec> free_bodies() const override { return objects_.bodies(); }
  PlantStepHook* plant_hook() override { return &objects_; }
  bool needs_truth() const override { return true; }
  bool observes_reference() const override { return false; }
  void bind(WorldContext& ctx) override {
    if (cfg_.pillar.enabled) {
      bind_pillar(ctx);
      return;
    }
    std::array<Channel<msg::EventPacket>*, 2> out{};
    for (size_t i = 0; i < cameras_.size(); ++i) {
      // 32 packets: 32 ms of a busy camera, far more than one flight tick.
      out[i] = &ctx.channels.make<msg::EventPacket>("sim_event_camera->event_detector." + std::to_string(i), 32);
      ctx.bindings.event_packets[i] = out[i];
    }
    // The plant's thread writes the objects; the camera, the scorer and the scene recorder each
    // read their own snapshots (one per plant step; the scene recorder drains every 100 ms).
    auto& to_camera = ctx.channels.make<ThrownObjectsSnapshot>("plant->sim_event_camera.objects", 8);
    to_scorer_ = &ctx.channels.make<ThrownObjectsSnapshot>("plant->scorer.objects", 32);
    objects_.publish_to(to_camera);
    objects_.publish_to(*to_scorer_);
    if (ctx.recording) {
      auto& to_scene = ctx.channels.make<ThrownObjectsSnapshot>("plant->scene_objects.objects", 128);
      objects_.publish_to(to_scene);
      scene_reader_ = ThrownObjectsReader(&to_scene, objects_.snapshot());
    }
    camera_task_ = std::make_unique<SimEventCameraTask>(scene_, &to_camera, cameras_, cfg_.event_camera,
                                                        stream_seed(seed_, 3), *ctx.truth_sensors,
                                                        std::span(out.data(), cameras_.size()),
                                                        ctx.faults != nullptr ? &ctx.faults->camera() : nullptr);
    detections_ = &ctx.channels.make<msg::ObstacleDetection>("event_detector->scorer", 64);
    ctx.bindings.obstacle_observer = detections_;
  }
  // The pillar's oracle on the flight graph's external input; the avoidance's reports observed.
  void bind_pillar(WorldContext& ctx) {
    auto& to_flight = ctx.channels.make<msg::ObstacleDetection>("pillar_oracle->avoidance", 16);
    ctx.bindings.obstacle_detections = &to_flight;
    avoidance_ = &ctx.channels.make<msg::AvoidanceStatus>("avoidance->scorer", 256);
    ctx.bindings.avoidance_observer = avoidance_;
    oracle_ = std::make_unique<PillarOracleTask>(cfg_.pillar, cfg_.vehicle().event_camera.mono, *ctx.truth_sensors,
                                                 std::vector<Channel<msg::ObstacleDetection>*>{&to_flight});
  }
  void add_to(RuntimeBase& runtime) override {
    if (oracle_) runtime.add(*oracle_);
    if (camera_task_) runtime.add(*camera_task_);
  }
  size_t moving_objects(int64_t t_ns, std::span<SceneObjectPose> out) const override {
    const ThrownObjectsSnapshot& objects = scene_reader_.refresh();
    size_t n = 0;
    for (int i = 0; i < objects.count && n < out.size(); ++i) {
      const ThrownObject& o = objects.object(i);
      SceneObjectPose& p = out[n++];
      const Eigen::Isometry3d T = objects.pose_at(i, t_ns);
      p.id = static_cast<uint16_t>(i);
      p.shape = o.shape == ThrownShape::Ball ? SceneObjectPose::Shape::Sphere : SceneObjectPose::Shape::Cube;
      p.p_W = T.translation();
      p.q_W = Eigen::Quaterniond(T.linear());
      p.size_m = 2.0 * o.half_size_m;
      p.rgba = {0.9f, 0.3f, 0.1f, 1.0f};
    }
    return n;
  }
  nlohmann::json summary() const override {
    if (oracle_) return {{"pillar_oracle", {{"detections", oracle_->detections()}}}};
    nlohmann::json cams = nlohmann::json::array();
    for (int i = 0; i < camera_task_->cameras(); ++i) {
      const SimEventCameraTask::Stats& st = camera_task_->stats(i);
      const EventCameraEmulator::Stats& emu = camera_task_->emulator(i).stats();
      cams.push_back({{"renders_full", st.renders_full},
                      {"renders_roi", st.renders_roi},
                      {"renders_skipped", st.renders_skipped},
                      {"roi_px_mean", st.renders_roi > 0 ? static_cast<double>(st.roi_pixels) / st.renders_roi : 0.0},
                      {"refined", emu.refined},
                      {"events", emu.events},
                      {"noise_events", emu.noise_events},
                      {"packets", st.packets},
                      {"packets_dropped", st.packets_dropped},
                      {"events_dropped", st.events_dropped + emu.dropped}});
    }
    return {{"event_camera", {{"cameras", cams}}}};
  }
  std::unique_ptr<ScorerTask> make_scorer(ScorerContext& ctx) override {
    if (oracle_) {
      // The side-step's ū as the avoidance completes it (0: its tilt limit's g tan(max_tilt)).
      const planning::ObstacleAvoidance avoidance(cfg_.flight.avoidance);
      return std::make_unique<PillarScorerTask>(
          PillarScorerTask::Inputs{ctx.truth, ctx.status, cfg_.flight.mission_as<mission::DodgeMissionParams>().enabled ? avoidance_ : nullptr},
          cfg_.pillar, avoidance.params().evade.accel_mps2, s_to_ns(cfg_.duration_s), ctx.stop);
    }
    const bool avoidance = cfg_.flight.mission_as<mission::DodgeMissionParams>().enabled;
    return std::make_unique<DodgeScorerTask>(
        DodgeScorerTask::Inputs{ctx.truth, ctx.status, *detections_}, cfg_.throws, *to_scorer_, cameras_.front(),
        cfg_.flight.event_detector.max_depth_m, cfg_.event_camera.stereo, avoidance, s_to_ns(cfg_.duration_s), ctx.stop);
  }

 private:
  const SimConfig& cfg_;
  uint64_t seed_;
  Scene scene_;
  ThrownObjects objects_;
  std::vector<msg::CameraDescription> cameras_;
  std::unique_ptr<SimEventCameraTask> camera_task_;
  Channel<ThrownObjectsSnapshot>* to_scorer_ = nullptr;
  mutable ThrownObjectsReader scene_reader_{nullptr};  // moving_objects() runs on the scene recorder's thread
  Channel<msg::ObstacleDetection>* detections_ = nullptr;
  std::unique_ptr<PillarOracleTask> oracle_;
  Channel<msg::AvoidanceStatus>* avoidance_ = nullptr;
};

}  // namespace

namespace kits {
extern const SimKit dodge;
constexpr const char* kDodgeSections[] = {"ground", "event_camera", "throw", "pillar"};
// Both scorers' metrics: the thrown objects' and the pillar's.
MetricDocs dodge_metric_docs() {
  static const std::vector<MetricDoc> docs = [] {
    std::vector<MetricDoc> all;
    for (MetricDocs part : {DodgeScorerTask::metric_docs(), PillarScorerTask::metric_docs()}) {
      for (const MetricDoc& d : part) {
        bool dup = false;
        for (const MetricDoc& a : all) dup = dup || std::string_view(a.key) == d.key;
        if (!dup) all.push_back(d);
      }
    }
    return all;
  }();
  return docs;
}
const SimKit dodge{"dodge",
                   [](SimConfig& cfg, uint64_t seed) -> std::unique_ptr<MissionWorld> {
                     return std::make_unique<DodgeWorld>(cfg, seed);
                   },
                   &dodge_metric_docs, kDodgeSections};
}  // namespace kits

}  // namespace swiftlet::sim
