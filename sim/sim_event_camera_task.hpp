// SPDX-License-Identifier: Apache-2.0
// The simulated event camera(s) (sim only; Appendix D): renders the world at the emulator's
// adaptive times from the true vehicle pose and turns the renders into events (event_camera.hpp),
// published as msg::EventPacket (<= 2048 events, the events of about one tick, header.stamp_ns =
// the last event's time) on one channel per camera: mono, or the stereo pair (camera 0 = top,
// 1 = bottom). Checked every millisecond; the renders of a tick lie in the past millisecond (and
// before it when a render is refined), at poses interpolated between the truth samples and with
// the thrown objects where free flight puts them. Drops are counted, never hidden.
//
// Render only where the brightness can change. While the camera has moved by at most
// roi_max_motion_px of image motion (MotionBound: any scene point at least roi_min_depth_m away
// moved that little in the image) since the static world was last rendered, the static world is
// taken as frozen. Beyond, against the last full render (the reference): up to
// static_max_motion_px, only where the static world can have changed is rendered
// (StaticChangeMap: tiles whose neighbourhood in the reference spans more than static_tolerance
// in log intensity, and the border band); beyond, the full frame, which becomes the reference.
// To either is added the rectangle around the thrown objects: the projections of their bounding
// spheres at the previous render and at this one (a sphere sweeping between two positions stays
// within the box of both, the projection of a segment being a segment), plus roi_margin_px for
// the anti-aliased rim. An object not entirely in front of the camera renders the full frame;
// nothing that can change renders nothing (noise only). For a still camera this gives exactly
// the events of full renders, for a moving one those of full renders to within the tolerance
// (tests/unit/sim/event_camera_test.cpp).
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/channel.hpp"
#include "core/msg/camera.hpp"
#include "core/msg/event.hpp"
#include "core/msg/event_camera_rig.hpp"
#include "core/msg/state_estimate.hpp"
#include "core/msg/time.hpp"
#include "core/task.hpp"
#include "sim/event_camera.hpp"
#include "sim/faults.hpp"
#include "sim/render/camera_renderer.hpp"
#include "sim/render/pixel_rect.hpp"
#include "sim/render/row_spans.hpp"
#include "sim/render/scene.hpp"
#include "sim/static_change_map.hpp"
#include "sim/thrown_objects.hpp"

namespace swiftlet::sim {

// Section `event_camera` of a mission's sim configuration: the rig (mono / stereo), the
// emulator's parameters (keys at this level) and the rendering shortcuts.
struct EventCameraSimParams {
  bool stereo = false;
  EventCameraParams emulator;
  bool roi = true;
  double roi_margin_px = 4.0;
  double roi_max_motion_px = 0.75;
  double roi_min_depth_m = 1.0;
  double static_max_motion_px = 8.0;
  double static_tolerance = 0.0;
  int threads = 2;  // rendering threads per camera: the partial renders of a moving camera are large (dodge
                    // 10 m/s, 3 seeds: real-time factor x1.4-1.5 alone, -9 % wall time for two runs at once)

  template <class V> void visit(V& v) {
    v.flag("stereo", stereo, "two event cameras in the vehicle's vertical stereo pair (else the mono camera)");
    emulator.visit(v);
    v.flag("roi", roi, "render only around the thrown objects while the camera is still");
    v.num("roi_margin_px", roi_margin_px, 2.0, 100.0, "margin around the objects' projected bounding spheres, px");
    v.num("roi_max_motion_px", roi_max_motion_px, 0.0, 10.0,
          "camera motion since the last full render (as image motion) below which only the ROI is rendered, px");
    v.num("roi_min_depth_m", roi_min_depth_m, 0.05, 100.0, "nearest scene depth assumed by the motion rule, m");
    v.num("static_max_motion_px", static_max_motion_px, 0.0, 64.0,
          "camera motion since the last full render up to which only where the static world can change is rendered, px");
    v.num("static_tolerance", static_tolerance, 0.0, 1.0,
          "log-intensity spread of a neighbourhood of the last full render taken as uniform (not re-rendered)");
    v.num("threads", threads, 1, 8, "rendering threads per camera");
  }
  template <class R> void valid(R& report) const {
    emulator.valid(report);
    if (static_max_motion_px < roi_max_motion_px) report("static_max_motion_px", "must be >= roi_max_motion_px");
  }
};

// The rig's cameras as the task takes them: the mono camera, or the stereo pair top then bottom.
inline std::vector<msg::CameraDescription> event_cameras(const msg::EventCameraRig& rig, bool stereo) {
  if (stereo) return {rig.stereo_top, rig.stereo_bottom()};
  return {rig.mono};
}

// The pixels a sphere (centre c_W, radius r) can cover in a pinhole or fisheye camera at T_WC,
// widened by margin_px; `whole` is set when it is not entirely in front of the camera (then the
// rectangle is the whole image).
PixelRect sphere_region(const msg::CameraDescription& camera, const Eigen::Isometry3d& T_WC, const Eigen::Vector3d& c_W,
                        double r, double margin_px, bool& whole);

class SimEventCameraTask final : public Task {
 public:
  struct Stats {
    uint64_t renders_full = 0;
    uint64_t renders_roi = 0;      // partial: the objects' rectangle and where the static world can change
    uint64_t renders_skipped = 0;  // nothing could change: no render (noise only)
    uint64_t roi_pixels = 0;       // pixels of the partial renders
    uint64_t packets = 0;
    uint64_t packets_dropped = 0;  // the channel was full
    uint64_t events_dropped = 0;   // in dropped packets (the emulator counts its own overflows)
  };

  // cameras: one (mono) or two (stereo top, bottom); out[i] gets camera i's packets. `scene` is
  // the static world (copied once); `objects` carries the thrown objects' snapshots from the
  // plant (ThrownObjects::publish_to), null when nothing is thrown.
  SimEventCameraTask(const Scene& scene, Channel<ThrownObjectsSnapshot>* objects,
                     std::span<const msg::CameraDescription> cameras,
                     const EventCameraSimParams& params, uint64_t seed, Channel<msg::StateEstimate>& truth_in,
                     std::span<Channel<msg::EventPacket>* const> out, CameraFaults* faults = nullptr);
  ~SimEventCameraTask() override;
  const TaskSpec& spec() const override { return spec_; }
  void step(const Tick& tick) override;

  int cameras() const { return static_cast<int>(cams_.size()); }
  const Stats& stats(int camera) const { return cams_[static_cast<size_t>(camera)]->stats; }
  const EventCameraEmulator& emulator(int camera) const { return cams_[static_cast<size_t>(camera)]->emulator; }

 private:
  struct Cam {
    Cam(const msg::CameraDescription& d, const RenderParams& rp, int w, int h, const EventCameraParams& ep, uint64_t seed,
        Channel<msg::EventPacket>& o, uint8_t index)
        : desc(d),
          renderer(d, rp, seed),
          emulator(w, h, ep, seed + 1),
          motion(d),
          change(w, h),
          spans(w, h),
          out(o),
          id(index) {}
    msg::CameraDescription desc;
    CameraRenderer renderer;
    EventCameraEmulator emulator;
    MotionBound motion;
    StaticChangeMap change;  // of the last full render
    RowSpans spans;          // what the next render covers
    Channel<msg::EventPacket>& out;
    uint8_t id;
    Eigen::Isometry3d T_WC_full = Eigen::Isometry3d::Identity();    // at the last full render (the reference)
    Eigen::Isometry3d T_WC_static = Eigen::Isometry3d::Identity();  // the static world was last rendered at
    uint64_t frame = 0;
    uint64_t seq = 0;
    msg::EventPacket packet;
    Stats stats;
  };
  struct TruthSample {
    int64_t t_ns;
    Eigen::Vector3d p_WB;
    Eigen::Quaterniond q_WB;
  };

  Eigen::Isometry3d T_WB_at(int64_t t_ns) const;
  PixelRect objects_region(const Cam& cam, const Eigen::Isometry3d& T_WC_prev, int64_t t_prev_ns, const Eigen::Isometry3d& T_WC,
                   int64_t t_ns) const;
  void run(Cam& cam, int64_t now_ns);
  void collect(Cam& cam);
  void flush(Cam& cam);

  TaskSpec spec_{.name = "sim_event_camera", .trigger = Periodic{kNsPerMs, 0}, .priority = 89, .world = true};
  Scene scene_;
  size_t static_spheres_, static_boxes_;
  ThrownObjectsReader objects_;
  EventCameraSimParams params_;
  Channel<msg::StateEstimate>& truth_in_;
  std::vector<std::unique_ptr<Cam>> cams_;
  CameraFaults* faults_;  // event_storm (nullptr: none)
  // Truth history: enough milliseconds to reach back over the longest render interval.
  std::vector<TruthSample> history_;
  size_t history_head_ = 0, history_size_ = 0;
};

}  // namespace swiftlet::sim
