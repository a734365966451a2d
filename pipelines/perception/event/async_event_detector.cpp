// SPDX-License-Identifier: Apache-2.0
#include "pipelines/perception/event/async_event_detector.hpp"

#include <cmath>

#include "core/msg/time.hpp"

namespace swiftlet::perception {

AsyncEventDetector::AsyncEventDetector(const EventDetectorParams& params, const msg::CameraDescription& camera,
                                       uint8_t camera_id)
    : params_(params), pin_(Pinhole::of(camera)), R_CB_(camera.R_BC().transpose()), camera_id_(camera_id),
      window_ns_(s_to_ns(params.window_s)), image_(camera.width_px, camera.height_px),
      segmenter_(params, camera), ring_(static_cast<size_t>(params.max_events)), gyro_(kGyroCapacity) {}

void AsyncEventDetector::reset() {
  image_.clear();
  head_ = size_ = in_image_ = 0;
  g_head_ = g_size_ = 0;
  have_events_ = false;
  dropped_since_detect_ = 0;
}

void AsyncEventDetector::add_imu(const msg::ImuSample& imu) {
  const int64_t t = imu.header.stamp_ns;
  Gyro g;
  g.t_ns = t;
  g.omega_C = R_CB_ * imu.omega_B;
  if (g_size_ > 0) {
    const Gyro& last = gyro_[(g_head_ + g_size_ - 1) % kGyroCapacity];
    if (t <= last.t_ns) return;
    const Eigen::Matrix3d step = exp_rotation(last.omega_C * ns_to_s(t - last.t_ns));
    g.M = last.M * step;
  } else if (params_.compensate_ego_motion) {
    // The first sample starts the integration: W and the reference are the camera at this time.
    image_.clear();
    head_ = size_ = in_image_ = 0;
  }
  if (g_size_ == kGyroCapacity) {
    g_head_ = (g_head_ + 1) % kGyroCapacity;
    --g_size_;
  }
  gyro_[(g_head_ + g_size_) % kGyroCapacity] = g;
  ++g_size_;
}

const AsyncEventDetector::Gyro* AsyncEventDetector::gyro_at(int64_t t_ns) const {
  if (g_size_ == 0 || !params_.compensate_ego_motion) return nullptr;
  // Newest first: events arrive after (or just before) the newest samples, so this stops at once.
  for (size_t k = g_size_; k-- > 0;) {
    const Gyro& g = gyro_[(g_head_ + k) % kGyroCapacity];
    if (g.t_ns <= t_ns) return &g;
  }
  return &gyro_[g_head_];  // older than the ring: extrapolate back from the oldest
}

Eigen::Matrix3d AsyncEventDetector::M_at(int64_t t_ns) const {
  const Gyro* g = gyro_at(t_ns);
  if (g == nullptr) return Eigen::Matrix3d::Identity();
  return g->M * exp_rotation(g->omega_C * ns_to_s(t_ns - g->t_ns));
}

Eigen::Vector3d AsyncEventDetector::to_reference(const Eigen::Vector3d& b, int64_t t_ns) const {
  const Gyro* g = gyro_at(t_ns);
  if (g == nullptr) return b;
  return g->M * rotate_by_rate(b, g->omega_C, ns_to_s(t_ns - g->t_ns));
}

int AsyncEventDetector::bin_of(const Eigen::Vector3d& b_ref) const {
  double u, v;
  int x, y;
  if (!pin_.project(b_ref, u, v) || !pin_.bin(u, v, x, y)) return -1;
  return image_.index(x, y);
}

void AsyncEventDetector::evict_older_than(int64_t t_lo_ns) {
  while (size_ > 0 && ring_[head_].t_ns <= t_lo_ns) {
    const Stored& s = ring_[head_];
    if (s.idx >= 0) {
      image_.remove(s.idx, s.t_ns);
      --in_image_;
    }
    head_ = head_ + 1 == ring_.size() ? 0 : head_ + 1;
    --size_;
  }
}

void AsyncEventDetector::add_events(std::span<const msg::Event> events) {
  const size_t cap = ring_.size();
  for (const msg::Event& e : events) {
    if (e.x >= pin_.width || e.y >= pin_.height) {
      ++dropped_since_detect_;
      continue;
    }
    if (!have_events_ || size_ == 0) {
      image_.clear();
      image_.set_epoch(e.t_ns - window_ns_);
      have_events_ = true;
    }
    evict_older_than(e.t_ns - window_ns_);
    if (size_ == cap) {  // over capacity: the oldest goes early
      evict_older_than(ring_[head_].t_ns);
      ++dropped_since_detect_;
    }
    Stored& s = ring_[(head_ + size_) % cap];
    const Eigen::Vector3d b = to_reference(pin_.ray(e.x, e.y), e.t_ns);
    s.t_ns = e.t_ns;
    s.b[0] = static_cast<float>(b.x());
    s.b[1] = static_cast<float>(b.y());
    s.b[2] = static_cast<float>(b.z());
    s.idx = bin_of(b);
    if (s.idx >= 0) {
      image_.add(s.idx, e.t_ns);
      ++in_image_;
    }
    ++size_;
    if (e.t_ns > t_newest_ns_ || size_ == 1) t_newest_ns_ = e.t_ns;
  }
}

namespace {
// The rotation nearest to M (through its quaternion). Re-anchoring multiplies every sample's M by
// M_now^T: for an M_now off orthonormality by ε, M_now^T M_now is off by 2ε, so without this the
// rounding error doubles at every re-anchoring and after ~40 of them (one dodge manoeuvre) the
// reference is no rotation at all and every event lands off the image.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& M) { return Eigen::Quaterniond(M).normalized().toRotationMatrix(); }
}  // namespace

void AsyncEventDetector::reanchor(const Eigen::Matrix3d& M_now, int64_t t_now_ns) {
  // New reference = the camera now: b_ref' = M_now^T b_ref, M' = M_now^T M for every sample.
  const Eigen::Matrix3d D = nearest_rotation(M_now).transpose();
  for (size_t k = 0; k < g_size_; ++k) {
    Gyro& g = gyro_[(g_head_ + k) % kGyroCapacity];
    g.M = nearest_rotation(D * g.M);
  }
  image_.clear();
  image_.set_epoch(t_now_ns - window_ns_);
  in_image_ = 0;
  const size_t cap = ring_.size();
  for (size_t k = 0; k < size_; ++k) {
    Stored& s = ring_[(head_ + k) % cap];
    const Eigen::Vector3d b = D * Eigen::Vector3d(s.b[0], s.b[1], s.b[2]);
    s.b[0] = static_cast<float>(b.x());
    s.b[1] = static_cast<float>(b.y());
    s.b[2] = static_cast<float>(b.z());
    s.idx = bin_of(b);
    if (s.idx >= 0) {
      image_.add(s.idx, s.t_ns);
      ++in_image_;
    }
  }
  ++reanchors_;
}

void AsyncEventDetector::detect(msg::ObstacleDetection& out) {
  out.header = msg::Header{};
  out.header.seq = seq_++;
  out.camera = camera_id_;
  out.window_ns = window_ns_;
  out.events_dropped = dropped_since_detect_;
  dropped_since_detect_ = 0;
  if (!have_events_) {
    out.events = 0;
    segmenter_.segment(image_, params_.window_s, 0.0, ReferenceRotations{}, out);
    return;
  }
  const int64_t t_now = t_newest_ns_;
  const int64_t t_lo = t_now - window_ns_;
  out.header.stamp_ns = t_now;
  evict_older_than(t_lo);

  ReferenceRotations rot;
  Eigen::Vector3d omega_sum = Eigen::Vector3d::Zero();
  int n_omega = 0;
  const Gyro* latest_before = nullptr;
  for (size_t k = 0; k < g_size_; ++k) {
    const Gyro& g = gyro_[(g_head_ + k) % kGyroCapacity];
    if (g.t_ns > t_lo && g.t_ns <= t_now) {
      omega_sum += g.omega_C;
      ++n_omega;
    } else if (g.t_ns <= t_lo) {
      latest_before = &g;
    }
  }
  // The thesis' mean rate over the window (as the windowed form), for the threshold only.
  const Eigen::Vector3d omega_C = n_omega > 0 ? Eigen::Vector3d(omega_sum / n_omega)
                                  : latest_before != nullptr ? latest_before->omega_C : Eigen::Vector3d::Zero();
  if (params_.compensate_ego_motion && g_size_ > 0) {
    Eigen::Matrix3d M_now = M_at(t_now);
    if (rotation_angle(M_now) > params_.max_reference_drift_deg * M_PI / 180.0) {
      reanchor(M_now, t_now);
      M_now = M_at(t_now);
    }
    rot.R_start_ref = M_at(t_lo).transpose();
    rot.R_now_ref = M_now.transpose();
    rot.now_is_ref = false;
  }
  out.events = static_cast<uint32_t>(in_image_);
  segmenter_.segment(image_, params_.window_s, omega_C.norm(), rot, out);
}

void AsyncEventDetector::process(const msg::EventPacket& packet, msg::ObstacleDetection& out) {
  add_events(std::span<const msg::Event>(packet.events.data(), packet.count));
  detect(out);
  out.header.trace_id = packet.header.trace_id;
}

}  // namespace swiftlet::perception
