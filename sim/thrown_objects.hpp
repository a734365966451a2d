// SPDX-License-Identifier: Apache-2.0
// Objects thrown at the vehicle (Appendix D: a ball, a box, a stick — Fig. D.9): free rigid bodies
// in the plant's Simbody world (QuadrotorPlant's free bodies: mass, inertia, gravity, no contact),
// launched one after the other from a point distance_m away from the vehicle (azimuth from its
// heading, elevation above its horizontal plane, a seeded azimuth spread) with the velocity that
// takes them, under gravity, through the vehicle's position at launch (plus a seeded aim error)
// at the mean speed speed_mps:
//   tau = |p_aim - p_launch| / speed,   v0 = (p_aim - p_launch) / tau - g tau / 2.
// Boxes and sticks tumble about a random axis. The renderer sees balls as spheres, boxes and
// sticks (thin boxes) as boxes (append_to_scene). For the scorer: min_distance() from the
// vehicle's centre to an object's surface, hit() against the vehicle's bounding radius, and per
// object the closest approach and whether it hit, tracked at every update.
//
// The plant's hook writes the objects; every other world task (the event camera, the scorer, the
// scene recorder) reads a ThrownObjectsSnapshot published to it through a channel after each
// plant step. In the real-time runtime those tasks run on their own threads: none of them may
// read what the plant thread is writing. In lockstep the plant runs first at each instant, so the
// readers see the same state as before the step's other tasks.
#pragma once
#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/channel.hpp"
#include "sim/quadrotor_plant.hpp"
#include "sim/render/scene.hpp"

namespace swiftlet::sim {

inline constexpr int kMaxThrownObjects = 16;  // per run: the snapshots stay fixed-size

enum class ThrownShape { Ball, Box, Stick };

struct ThrowParams {
  int count = 0;  // objects thrown; 0: none (the plant then has no extra bodies)
  ThrownShape object = ThrownShape::Ball;
  double speed_mps = 7.0;          // C.5: balls thrown at 5-9 m/s; D: relative speeds up to 10 m/s
  double first_s = 2.0;            // launch of the first object, sim time
  double interval_s = 2.0;         // between launches
  double distance_m = 4.0;         // launch point from the vehicle
  double elevation_deg = 10.0;     // launch point above the vehicle's horizontal plane, seen from it
  double azimuth_deg = 0.0;        // launch point direction from the vehicle's heading (0: ahead)
  double azimuth_spread_deg = 15.0;  // launch direction drawn uniformly within +- this
  double aim_sigma_m = 0.0;        // aim point = vehicle position + N(0, sigma^2) per axis
  bool lead = false;               // aim where the vehicle's velocity at launch takes it by the arrival
  double spin_radps = 6.0;         // boxes and sticks: tumble rate about a random axis
  double mass_kg = 0.06;
  double ball_radius_m = 0.10;     // C.5: r_o = 10 cm
  Eigen::Vector3d box_size_m = Eigen::Vector3d(0.095, 0.06, 0.025);  // Fig. D.9(b)
  double stick_length_m = 0.14;    // Fig. D.9(c): a whiteboard marker, 14 cm
  double stick_thickness_m = 0.015;
  double albedo_dn = 60.0;         // dark objects against the brighter world
  double max_flight_s = 2.0;       // an object is tracked and rendered this long after launch
  double vehicle_radius_m = 0.25;  // hit test: half the 50 cm tip-to-tip diagonal (C.5: r_v)

  template <class V> void visit(V& v) {
    v.num("count", count, 0, kMaxThrownObjects, "objects thrown (0: none)");
    v.choice("object", object, {{"ball", ThrownShape::Ball}, {"box", ThrownShape::Box}, {"stick", ThrownShape::Stick}},
             "what is thrown: ball | box | stick");
    v.num("speed_mps", speed_mps, 0.5, 50.0, "mean speed from launch to the aim point, m/s");
    v.num("first_s", first_s, 0.0, 3600.0, "launch time of the first object, s");
    v.num("interval_s", interval_s, 0.01, 3600.0, "time between launches, s");
    v.num("distance_m", distance_m, 0.5, 100.0, "launch point distance from the vehicle, m");
    v.num("elevation_deg", elevation_deg, -80.0, 80.0, "launch point elevation seen from the vehicle, deg");
    v.num("azimuth_deg", azimuth_deg, -180.0, 180.0, "launch point direction from the vehicle's heading, deg");
    v.num("azimuth_spread_deg", azimuth_spread_deg, 0.0, 180.0, "launch direction spread (uniform +-), deg");
    v.num("aim_sigma_m", aim_sigma_m, 0.0, 10.0, "aim error around the vehicle's position, 1-sigma per axis, m");
    v.flag("lead", lead, "aim ahead of a moving vehicle: its position at the object's arrival, at its launch-time velocity");
    v.num("spin_radps", spin_radps, 0.0, 200.0, "tumble rate of boxes and sticks, rad/s");
    v.num("mass_kg", mass_kg, 1e-3, 10.0, "object mass, kg");
    v.num("ball_radius_m", ball_radius_m, 0.005, 2.0, "ball radius, m");
    v.num("box_size_m", box_size_m, 0.005, 2.0, "box edge lengths, m");
    v.num("stick_length_m", stick_length_m, 0.01, 5.0, "stick length, m");
    v.num("stick_thickness_m", stick_thickness_m, 0.002, 0.5, "stick thickness (square section), m");
    v.num("albedo_dn", albedo_dn, 0.0, 255.0, "object radiance lit head-on, DN");
    v.num("max_flight_s", max_flight_s, 0.1, 60.0, "an object is tracked and rendered this long after launch, s");
    v.num("vehicle_radius_m", vehicle_radius_m, 0.01, 5.0, "vehicle bounding radius for the hit test, m");
  }
};

struct ThrownObject {
  ThrownShape shape = ThrownShape::Ball;
  Eigen::Vector3d half_size_m = Eigen::Vector3d::Zero();  // ball: radius on every axis
  double bounding_radius_m = 0.0;
  int64_t t_launch_ns = 0;  // planned, then actual: the first update at or after the planned time
  bool launched = false;
  Eigen::Vector3d p_launch_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_launch_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d aim_W = Eigen::Vector3d::Zero();  // the point it flies through at t_aim_ns
  int64_t t_aim_ns = 0;
  FreeBodyState state;        // at t_ns (the last update)
  int64_t t_ns = 0;
  double min_distance_m = 1e30;  // closest approach to the vehicle so far (centre to surface)
  bool hit = false;              // came within the vehicle's bounding radius
};

// Distance from the vehicle's centre (B's origin) to the object's surface, 0 inside it.
double min_distance(const Eigen::Isometry3d& T_WB, const ThrownObject& object);
bool hit(const Eigen::Isometry3d& T_WB, const ThrownObject& object, double vehicle_radius_m);

// The objects at one plant step, as a value (see the header).
struct ThrownObjectsSnapshot {
  std::array<ThrownObject, kMaxThrownObjects> objects{};
  int count = 0;
  int64_t max_flight_ns = 0;
  float albedo_dn = 0.0f;

  const ThrownObject& object(int i) const { return objects[static_cast<size_t>(i)]; }
  // Launched and at most max_flight_s old: tracked and rendered.
  bool in_flight(int i, int64_t t_ns) const;
  // The object's pose at t_ns near its last update (free flight: exact for the position under
  // gravity, first order for the attitude).
  Eigen::Isometry3d pose_at(int i, int64_t t_ns) const;
  // Appends the objects in flight at t_ns as spheres and boxes (no allocation once the scene's
  // vectors have room for count more).
  void append_to_scene(Scene& scene, int64_t t_ns) const;
};

class ThrownObjects final : public PlantStepHook {
 public:
  ThrownObjects(const ThrowParams& params, uint64_t seed);

  // The plant's free bodies, one per object (QuadrotorPlant's constructor).
  std::vector<FreeBodySpec> bodies() const;
  // Parks the objects (held, out of sight below the ground) until their launch.
  void attach(QuadrotorPlant& plant) override;
  // After each plant step at now_ns: launches what is due, aimed at the vehicle's position now
  // (with `lead`, where its velocity takes it by the object's arrival), refreshes the objects'
  // states and their closest approach to the vehicle, and publishes the snapshot.
  void update(QuadrotorPlant& plant, int64_t now_ns);
  void after_step(QuadrotorPlant& plant, int64_t now_ns) override { update(plant, now_ns); }
  // Each update's snapshot goes to `out` too (one channel per reading task; a full one counts
  // the drop, its reader keeps the last snapshot it got). Wiring time only.
  void publish_to(Channel<ThrownObjectsSnapshot>& out) { outputs_.push_back(&out); }

  const ThrowParams& params() const { return params_; }
  // The plant thread's own view (and single-threaded tests').
  const ThrownObjectsSnapshot& snapshot() const { return now_; }
  int count() const { return now_.count; }
  const ThrownObject& object(int i) const { return now_.object(i); }
  bool in_flight(int i, int64_t t_ns) const { return now_.in_flight(i, t_ns); }
  Eigen::Isometry3d pose_at(int i, int64_t t_ns) const { return now_.pose_at(i, t_ns); }
  void append_to_scene(Scene& scene, int64_t t_ns) const { now_.append_to_scene(scene, t_ns); }

 private:
  void launch(QuadrotorPlant& plant, int i, int64_t now_ns);

  ThrowParams params_;
  std::mt19937_64 rng_;
  ThrownObjectsSnapshot now_;
  std::vector<Channel<ThrownObjectsSnapshot>*> outputs_;
};

// A reading task's copy: the newest snapshot its channel holds.
class ThrownObjectsReader {
 public:
  explicit ThrownObjectsReader(Channel<ThrownObjectsSnapshot>* in, const ThrownObjectsSnapshot& initial = {})
      : in_(in), now_(initial) {}
  const ThrownObjectsSnapshot& refresh() {
    if (in_ != nullptr) in_->pop_latest(now_);
    return now_;
  }
  const ThrownObjectsSnapshot& now() const { return now_; }

 private:
  Channel<ThrownObjectsSnapshot>* in_;
  ThrownObjectsSnapshot now_;
};

}  // namespace swiftlet::sim
