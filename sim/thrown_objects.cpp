// SPDX-License-Identifier: Apache-2.0
#include "sim/thrown_objects.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/msg/gravity.hpp"
#include "core/msg/time.hpp"

namespace swiftlet::sim {

namespace {

constexpr double kDegToRad = M_PI / 180.0;
// Where objects wait for their launch: held (no gravity), far below the ground, out of sight.
const Eigen::Vector3d kParked_W(0.0, 0.0, -1000.0);

Eigen::Vector3d gravity_W() { return Eigen::Vector3d(0.0, 0.0, -kGravity_mps2); }

}  // namespace

double min_distance(const Eigen::Isometry3d& T_WB, const ThrownObject& o) {
  const Eigen::Vector3d p_W = T_WB.translation();
  if (o.shape == ThrownShape::Ball) return std::max(0.0, (p_W - o.state.p_W).norm() - o.half_size_m.x());
  // Point to oriented box: the part of the offset (in the box's axes) beyond the half extents.
  const Eigen::Vector3d p_O = o.state.q_W.conjugate() * (p_W - o.state.p_W);
  return (p_O.cwiseAbs() - o.half_size_m).cwiseMax(0.0).norm();
}

bool hit(const Eigen::Isometry3d& T_WB, const ThrownObject& o, double vehicle_radius_m) {
  return min_distance(T_WB, o) <= vehicle_radius_m;
}

ThrownObjects::ThrownObjects(const ThrowParams& params, uint64_t seed) : params_(params), rng_(seed) {
  if (params.count < 0 || params.count > kMaxThrownObjects) {
    throw std::invalid_argument("throw.count: 0.." + std::to_string(kMaxThrownObjects));
  }
  now_.count = params.count;
  now_.max_flight_ns = s_to_ns(params.max_flight_s);
  now_.albedo_dn = static_cast<float>(params.albedo_dn);
  for (int k = 0; k < now_.count; ++k) {
    ThrownObject& o = now_.objects[static_cast<size_t>(k)];
    o.shape = params.object;
    switch (params.object) {
      case ThrownShape::Ball: o.half_size_m.setConstant(params.ball_radius_m); break;
      case ThrownShape::Box: o.half_size_m = 0.5 * params.box_size_m; break;
      case ThrownShape::Stick:
        o.half_size_m = 0.5 * Eigen::Vector3d(params.stick_length_m, params.stick_thickness_m, params.stick_thickness_m);
        break;
    }
    o.bounding_radius_m = o.shape == ThrownShape::Ball ? params.ball_radius_m : o.half_size_m.norm();
    o.t_launch_ns = s_to_ns(params.first_s + static_cast<double>(k) * params.interval_s);
    o.state.p_W = kParked_W;
  }
}

std::vector<FreeBodySpec> ThrownObjects::bodies() const {
  std::vector<FreeBodySpec> out;
  const double m = params_.mass_kg;
  for (int i = 0; i < now_.count; ++i) {
    const ThrownObject& o = now_.object(i);
    FreeBodySpec b;
    b.mass_kg = m;
    if (o.shape == ThrownShape::Ball) {
      b.inertia_kgm2.setConstant(0.4 * m * o.half_size_m.x() * o.half_size_m.x());  // solid sphere
    } else {
      const Eigen::Vector3d e2 = (2.0 * o.half_size_m).cwiseAbs2();  // cuboid: m (b^2 + c^2) / 12
      b.inertia_kgm2 = m / 12.0 * Eigen::Vector3d(e2.y() + e2.z(), e2.x() + e2.z(), e2.x() + e2.y());
    }
    out.push_back(b);
  }
  return out;
}

void ThrownObjects::attach(QuadrotorPlant& plant) {
  for (int i = 0; i < count(); ++i) {
    FreeBodyState s;
    s.p_W = kParked_W + Eigen::Vector3d(2.0 * i, 0.0, 0.0);
    plant.set_free_body(i, s, true);
    now_.objects[static_cast<size_t>(i)].state = s;
  }
}

void ThrownObjects::launch(QuadrotorPlant& plant, int i, int64_t now_ns) {
  ThrownObject& o = now_.objects[static_cast<size_t>(i)];
  const PlantState& v = plant.state();
  const Eigen::Matrix3d R_WB = v.q_WB.toRotationMatrix();
  const double yaw = std::atan2(R_WB(1, 0), R_WB(0, 0));
  std::uniform_real_distribution<double> spread(-params_.azimuth_spread_deg, params_.azimuth_spread_deg);
  std::normal_distribution<double> normal(0.0, 1.0);
  // Draws in a fixed order per launch, whatever the shape, so streams stay aligned.
  const double az = yaw + (params_.azimuth_deg + spread(rng_)) * kDegToRad;
  const Eigen::Vector3d aim_err(normal(rng_), normal(rng_), normal(rng_));
  const Eigen::Vector3d axis_raw(normal(rng_), normal(rng_), normal(rng_));
  const Eigen::Vector4d q_raw(normal(rng_), normal(rng_), normal(rng_), normal(rng_));
  const double el = params_.elevation_deg * kDegToRad;
  o.p_launch_W = v.p_WB + params_.distance_m * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  o.aim_W = v.p_WB + params_.aim_sigma_m * aim_err;
  if (params_.lead) {
    // Where the vehicle will be when the object arrives: a fixed point of tau = |aim - launch| / speed
    // (a contraction for vehicle speeds below the object's; three steps are within a millimetre).
    for (int k = 0; k < 3; ++k) {
      o.aim_W = v.p_WB + v.v_WB * ((o.aim_W - o.p_launch_W).norm() / params_.speed_mps) + params_.aim_sigma_m * aim_err;
    }
  }
  const Eigen::Vector3d d = o.aim_W - o.p_launch_W;
  const double tau = d.norm() / params_.speed_mps;
  o.v_launch_W = d / tau - 0.5 * tau * gravity_W();
  o.t_aim_ns = now_ns + s_to_ns(tau);
  o.t_launch_ns = now_ns;
  o.launched = true;
  FreeBodyState s;
  s.p_W = o.p_launch_W;
  s.v_W = o.v_launch_W;
  if (o.shape != ThrownShape::Ball) {
    s.q_W = Eigen::Quaterniond(q_raw(0), q_raw(1), q_raw(2), q_raw(3)).normalized();
    s.omega_W = params_.spin_radps * axis_raw.normalized();
  }
  plant.set_free_body(i, s, false);
  o.state = s;
  o.t_ns = now_ns;
}

void ThrownObjects::update(QuadrotorPlant& plant, int64_t now_ns) {
  Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
  T_WB.translation() = plant.state().p_WB;
  T_WB.linear() = plant.state().q_WB.toRotationMatrix();
  for (int i = 0; i < count(); ++i) {
    ThrownObject& o = now_.objects[static_cast<size_t>(i)];
    if (!o.launched) {
      if (now_ns >= o.t_launch_ns) launch(plant, i, now_ns);
      continue;
    }
    o.state = plant.free_body(i);
    o.t_ns = now_ns;
    if (!in_flight(i, now_ns)) continue;
    const double d = min_distance(T_WB, o);
    o.min_distance_m = std::min(o.min_distance_m, d);
    o.hit = o.hit || d <= params_.vehicle_radius_m;
  }
  for (Channel<ThrownObjectsSnapshot>* out : outputs_) out->push(now_);
}

bool ThrownObjectsSnapshot::in_flight(int i, int64_t t_ns) const {
  const ThrownObject& o = object(i);
  return o.launched && t_ns >= o.t_launch_ns && t_ns - o.t_launch_ns <= max_flight_ns;
}

Eigen::Isometry3d ThrownObjectsSnapshot::pose_at(int i, int64_t t_ns) const {
  const ThrownObject& o = object(i);
  const double dt = ns_to_s(t_ns - o.t_ns);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = o.state.p_W + dt * o.state.v_W + 0.5 * dt * dt * gravity_W();
  const double angle = o.state.omega_W.norm() * dt;
  const Eigen::Quaterniond dq =
      angle != 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, o.state.omega_W.normalized())) : Eigen::Quaterniond::Identity();
  T.linear() = (dq * o.state.q_W).normalized().toRotationMatrix();
  return T;
}

void ThrownObjectsSnapshot::append_to_scene(Scene& scene, int64_t t_ns) const {
  for (int i = 0; i < count; ++i) {
    if (!in_flight(i, t_ns)) continue;
    const ThrownObject& o = object(i);
    const Eigen::Isometry3d T_WO = pose_at(i, t_ns);
    if (o.shape == ThrownShape::Ball) {
      scene.spheres.push_back(Sphere{T_WO.translation(), o.half_size_m.x(), albedo_dn});
    } else {
      scene.boxes.push_back(Box{T_WO, o.half_size_m, albedo_dn});
    }
  }
}

}  // namespace swiftlet::sim
