// SPDX-License-Identifier: Apache-2.0
#include "sim/sim_event_camera_task.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swiftlet::sim {

PixelRect sphere_region(const msg::CameraDescription& camera, const Eigen::Isometry3d& T_WC, const Eigen::Vector3d& c_W,
                        double r, double margin_px, bool& whole) {
  whole = false;
  const PixelRect all = PixelRect::full(camera.width_px, camera.height_px);
  const Eigen::Vector3d c = T_WC.inverse() * c_W;
  const double dist = c.norm();
  if (dist <= 1.01 * r) {
    whole = true;
    return all;
  }
  // The cone of directions the sphere fills, against what the lens sees.
  const Eigen::Vector3d e = c / dist;
  const double beta = std::asin(r / dist);
  const double off_axis = std::acos(std::clamp(e.z(), -1.0, 1.0));
  const bool pinhole = camera.model == msg::CameraDescription::Model::Pinhole;
  const double limit = pinhole ? 0.5 * M_PI - 0.05 : camera.max_ray_angle_rad();
  // Entirely behind a pinhole (or outside a fisheye's view): nothing to render.
  if (off_axis - beta >= (pinhole ? 0.5 * M_PI : camera.max_ray_angle_rad())) return PixelRect{};
  if (off_axis + beta >= limit) {
    // Reaching behind a pinhole's image plane or past a fisheye's rim: no tight box exists.
    whole = true;
    return all;
  }
  // A polygon circumscribing the cone's circle, projected; the margin covers the rim and, for a
  // fisheye, the bending of the polygon's edges between the samples.
  constexpr int kSamples = 24;
  const Eigen::Vector3d p1 = e.unitOrthogonal(), p2 = e.cross(p1);
  const double b = std::atan(std::tan(beta) / std::cos(M_PI / kSamples));
  double u0 = 1e30, u1 = -1e30, v0 = 1e30, v1 = -1e30;
  for (int i = 0; i < kSamples; ++i) {
    const double phi = 2.0 * M_PI * i / kSamples;
    const Eigen::Vector3d d = std::cos(b) * e + std::sin(b) * (std::cos(phi) * p1 + std::sin(phi) * p2);
    const Eigen::Vector2d px = camera.project(d);
    u0 = std::min(u0, px.x());
    u1 = std::max(u1, px.x());
    v0 = std::min(v0, px.y());
    v1 = std::max(v1, px.y());
  }
  if (!pinhole) margin_px += 0.5 * (u1 - u0 + v1 - v0) * std::sin(M_PI / kSamples);
  const PixelRect box{static_cast<int>(std::floor(u0 - margin_px)), static_cast<int>(std::floor(v0 - margin_px)),
                      static_cast<int>(std::ceil(u1 + margin_px)), static_cast<int>(std::ceil(v1 + margin_px))};
  return box.clipped(camera.width_px, camera.height_px);
}

SimEventCameraTask::SimEventCameraTask(const Scene& scene, Channel<ThrownObjectsSnapshot>* objects,
                                       std::span<const msg::CameraDescription> cameras,
                                       const EventCameraSimParams& params, uint64_t seed,
                                       Channel<msg::StateEstimate>& truth_in,
                                       std::span<Channel<msg::EventPacket>* const> out, CameraFaults* faults)
    : scene_(scene),
      static_spheres_(scene.spheres.size()),
      static_boxes_(scene.boxes.size()),
      objects_(objects),
      params_(params),
      truth_in_(truth_in),
      faults_(faults) {
  if (cameras.empty() || cameras.size() > 2 || out.size() != cameras.size()) {
    throw std::invalid_argument("SimEventCameraTask: one or two cameras, one output channel each");
  }
  // Events come from the emulator's noise model; the renderer's exposure noise would fire them
  // at every render.
  RenderParams rp;
  rp.noise_sigma_dn = 0.0;
  rp.blur_samples = 1;
  rp.threads = params.threads;
  for (size_t i = 0; i < cameras.size(); ++i) {
    if (out[i] == nullptr) throw std::invalid_argument("SimEventCameraTask: missing output channel");
    const msg::CameraDescription& d = cameras[i];
    cams_.push_back(std::make_unique<Cam>(d, rp, d.width_px, d.height_px, params.emulator, seed + 16 * i, *out[i],
                                          static_cast<uint8_t>(i)));
  }
  const size_t n = objects != nullptr ? static_cast<size_t>(kMaxThrownObjects) : 0;
  scene_.spheres.reserve(static_spheres_ + n);
  scene_.boxes.reserve(static_boxes_ + n);
  history_.resize(static_cast<size_t>(std::ceil(params.emulator.dt_max_s * 1e3)) + 4);
}

SimEventCameraTask::~SimEventCameraTask() = default;

Eigen::Isometry3d SimEventCameraTask::T_WB_at(int64_t t_ns) const {
  // Oldest to newest; before the oldest or after the newest sample the nearest one holds.
  const size_t cap = history_.size();
  const auto at = [&](size_t k) -> const TruthSample& { return history_[(history_head_ + k) % cap]; };
  const TruthSample* a = &at(0);
  const TruthSample* b = a;
  for (size_t k = 0; k < history_size_; ++k) {
    b = &at(k);
    if (b->t_ns >= t_ns) break;
    a = b;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (b->t_ns == a->t_ns || t_ns <= a->t_ns || t_ns >= b->t_ns) {
    const TruthSample& s = t_ns <= a->t_ns ? *a : *b;
    T.translation() = s.p_WB;
    T.linear() = s.q_WB.toRotationMatrix();
    return T;
  }
  const double tau = static_cast<double>(t_ns - a->t_ns) / static_cast<double>(b->t_ns - a->t_ns);
  T.translation() = (1.0 - tau) * a->p_WB + tau * b->p_WB;
  T.linear() = a->q_WB.slerp(tau, b->q_WB).toRotationMatrix();
  return T;
}

PixelRect SimEventCameraTask::objects_region(const Cam& cam, const Eigen::Isometry3d& T_WC_prev, int64_t t_prev_ns,
                                     const Eigen::Isometry3d& T_WC, int64_t t_ns) const {
  PixelRect r;
  const ThrownObjectsSnapshot& objects = objects_.now();
  for (int i = 0; i < objects.count; ++i) {
    const double radius = objects.object(i).bounding_radius_m;
    const std::pair<const Eigen::Isometry3d*, int64_t> when[2] = {{&T_WC_prev, t_prev_ns}, {&T_WC, t_ns}};
    for (const auto& [T, t] : when) {
      if (!objects.in_flight(i, t)) continue;
      bool whole = false;
      r = r.united(sphere_region(cam.desc, *T, objects.pose_at(i, t).translation(), radius, params_.roi_margin_px, whole));
      if (whole) return PixelRect::full(cam.desc.width_px, cam.desc.height_px);
    }
  }
  return r;
}

void SimEventCameraTask::step(const Tick& tick) {
  msg::StateEstimate s;
  while (truth_in_.pop(s)) {
    const size_t cap = history_.size();
    if (history_size_ == cap) {
      history_head_ = (history_head_ + 1) % cap;
      --history_size_;
    }
    history_[(history_head_ + history_size_) % cap] = TruthSample{s.header.stamp_ns, s.p_WB, s.q_WB};
    ++history_size_;
  }
  if (history_size_ == 0) return;
  objects_.refresh();
  for (auto& cam : cams_) {
    run(*cam, tick.now_ns);
    flush(*cam);
  }
}

void SimEventCameraTask::run(Cam& cam, int64_t now_ns) {
  const PixelRect all = PixelRect::full(cam.desc.width_px, cam.desc.height_px);
  const auto scene_at = [&](int64_t t) {
    scene_.spheres.resize(static_spheres_);
    scene_.boxes.resize(static_boxes_);
    objects_.now().append_to_scene(scene_, t);
  };
  const auto T_WC_at = [&](int64_t t) { return CameraRenderer::T_WC(T_WB_at(t), cam.desc); };
  EventCameraEmulator& emu = cam.emulator;
  if (!emu.started()) {
    const Eigen::Isometry3d T_WC = T_WC_at(now_ns);
    scene_at(now_ns);
    emu.add_frame(cam.renderer.render(scene_, T_WC, cam.frame++), now_ns, all);
    cam.T_WC_full = cam.T_WC_static = T_WC;
    cam.change.reset(cam.renderer.image(), emu.log_lut());
    ++cam.stats.renders_full;
    return;
  }
  while (emu.next_render_ns() <= now_ns) {
    const int64_t t = emu.next_render_ns(), t_prev = emu.last_render_ns();
    const Eigen::Isometry3d T_WC = T_WC_at(t);
    RowSpans& spans = cam.spans;
    spans.clear();
    const double moved = cam.motion.px(cam.T_WC_static, T_WC, params_.roi_min_depth_m);
    const double moved_full = cam.motion.px(cam.T_WC_full, T_WC, params_.roi_min_depth_m);
    const bool frozen = moved <= params_.roi_max_motion_px;
    if (!params_.roi || (!frozen && moved_full > params_.static_max_motion_px)) {
      spans.fill();
    } else {
      if (!frozen) cam.change.changeable(moved_full, params_.static_tolerance, spans);
      spans.add(objects_region(cam, T_WC_at(t_prev), t_prev, T_WC, t));
    }
    EventCameraEmulator::Verdict v = EventCameraEmulator::Verdict::Accepted;
    if (spans.empty()) {
      emu.advance(t);
      ++cam.stats.renders_skipped;
    } else {
      scene_at(t);
      v = emu.add_frame(cam.renderer.render(scene_, T_WC, cam.frame++, spans), t, spans);
      if (v == EventCameraEmulator::Verdict::Accepted && !frozen) cam.T_WC_static = T_WC;
      if (spans.full()) {
        ++cam.stats.renders_full;
        if (v == EventCameraEmulator::Verdict::Accepted) {
          cam.T_WC_full = cam.T_WC_static = T_WC;
          cam.change.reset(cam.renderer.image(), emu.log_lut());
        }
      } else {
        ++cam.stats.renders_roi;
        cam.stats.roi_pixels += static_cast<uint64_t>(spans.area());
      }
    }
    if (v == EventCameraEmulator::Verdict::Accepted) collect(cam);
  }
}

void SimEventCameraTask::collect(Cam& cam) {
  const auto add = [&](const msg::Event& e) {
    if (cam.packet.count == msg::EventPacket::kCapacity) flush(cam);
    cam.packet.events[cam.packet.count++] = e;
  };
  for (const msg::Event& e : cam.emulator.events()) {
    add(e);
    // An event storm: factor - 1 noise events beside each of the scene's, at its time.
    const int factor = faults_ != nullptr ? faults_->storm_factor(e.t_ns) : 1;
    for (int k = 1; k < factor; ++k) add(faults_->storm_event(e.t_ns, cam.desc.width_px, cam.desc.height_px));
  }
}

void SimEventCameraTask::flush(Cam& cam) {
  if (cam.packet.count == 0) return;
  cam.packet.header.stamp_ns = cam.packet.events[cam.packet.count - 1].t_ns;
  cam.packet.header.seq = cam.seq++;
  cam.packet.camera = cam.id;
  if (cam.out.push(cam.packet)) {
    ++cam.stats.packets;
  } else {
    ++cam.stats.packets_dropped;
    cam.stats.events_dropped += cam.packet.count;
  }
  cam.packet.count = 0;
}

}  // namespace swiftlet::sim
