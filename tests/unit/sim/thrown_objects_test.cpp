// SPDX-License-Identifier: Apache-2.0
// Thrown objects (sim/thrown_objects.hpp) as free bodies of the plant: a ball thrown at a vehicle
// that does not dodge flies through the point it was aimed at (so a hovering vehicle would be
// hit); launch geometry and speed; free bodies do not change the vehicle's mass properties;
// held bodies wait, released ones fall ballistically; min_distance() against hand geometry; the
// dodging vehicle of Appendix D (config/vehicles/dodge_860g.yaml). The other world tasks read
// snapshots published after every step, never the plant thread's objects.
#include <gtest/gtest.h>

#include <cmath>

#include "core/msg/event_camera_rig.hpp"
#include "core/msg/gravity.hpp"
#include "core/msg/time.hpp"
#include "core/param_loader.hpp"
#include "sim/quadrotor_plant.hpp"
#include "sim/sim_event_camera_task.hpp"
#include "sim/thrown_objects.hpp"

namespace swiftlet::sim {
namespace {

PlantParams resting() { return PlantParams{}; }  // on the ground at the origin

TEST(ThrownObjects, BallWithoutDodgingPassesThroughItsAimPoint) {
  ThrowParams tp;
  tp.count = 2;
  tp.first_s = 0.2;
  tp.interval_s = 0.8;
  tp.speed_mps = 9.0;
  tp.aim_sigma_m = 0.05;
  ThrownObjects objects(tp, 4);
  msg::VehicleDescription vehicle;
  QuadrotorPlant plant(vehicle, resting(), objects.bodies());
  objects.attach(plant);
  double min_to_aim[2] = {1e9, 1e9};
  for (int64_t k = 1; k <= 2000; ++k) {
    const int64_t now = k * kNsPerMs;
    plant.step();
    objects.update(plant, now);
    for (int i = 0; i < 2; ++i) {
      const ThrownObject& o = objects.object(i);
      if (o.launched) min_to_aim[i] = std::min(min_to_aim[i], (o.state.p_W - o.aim_W).norm());
    }
  }
  for (int i = 0; i < 2; ++i) {
    const ThrownObject& o = objects.object(i);
    ASSERT_TRUE(o.launched);
    // Sampled every ms at 9 m/s: within half a step's travel of the aim point, far inside its radius.
    EXPECT_LT(min_to_aim[i], 0.5 * 9.0e-3 + 1e-6) << i;
    EXPECT_LT(min_to_aim[i], tp.ball_radius_m);
    // The aim point is the vehicle's position plus the seeded aim error (a few cm).
    EXPECT_LT((o.aim_W - plant.state().p_WB).norm(), 0.3);
    EXPECT_GT((o.aim_W - plant.state().p_WB).norm(), 0.0);
    // Launched distance_m away at the configured elevation; mean speed as asked.
    const Eigen::Vector3d from_vehicle = o.p_launch_W - plant.state().p_WB;
    EXPECT_NEAR(from_vehicle.norm(), tp.distance_m, 1e-6);
    EXPECT_NEAR(std::asin(from_vehicle.z() / from_vehicle.norm()), tp.elevation_deg * M_PI / 180.0, 1e-6);
    EXPECT_NEAR((o.aim_W - o.p_launch_W).norm() / ns_to_s(o.t_aim_ns - o.t_launch_ns), tp.speed_mps, 0.02);
    // The vehicle stood still at the aim point's neighbourhood: it would be hit.
    EXPECT_TRUE(o.hit);
    EXPECT_LT(o.min_distance_m, 0.15);
  }
  EXPECT_NE(objects.object(0).aim_W, objects.object(1).aim_W);  // seeded spread per throw
}

TEST(ThrownObjects, EveryStepPublishesASnapshotThatReadersKeepTheNewestOf) {
  ThrowParams tp;
  tp.count = 2;
  tp.first_s = 0.01;
  tp.interval_s = 0.02;
  ThrownObjects objects(tp, 4);
  QuadrotorPlant plant(msg::VehicleDescription{}, resting(), objects.bodies());
  objects.attach(plant);
  Channel<ThrownObjectsSnapshot> fast("fast", 4), slow("slow", 8);
  objects.publish_to(fast);
  objects.publish_to(slow);
  ThrownObjectsReader reader(&fast);
  for (int64_t k = 1; k <= 40; ++k) {
    plant.step();
    objects.update(plant, k * kNsPerMs);
    const ThrownObjectsSnapshot& seen = reader.refresh();
    // A copy equal to the plant's own objects after the step, field for field.
    ASSERT_EQ(seen.count, 2);
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(seen.object(i).launched, objects.object(i).launched) << k;
      EXPECT_EQ(seen.object(i).t_ns, objects.object(i).t_ns) << k;
      EXPECT_EQ(seen.object(i).state.p_W, objects.object(i).state.p_W) << k;
      EXPECT_EQ(seen.in_flight(i, k * kNsPerMs), objects.in_flight(i, k * kNsPerMs)) << k;
    }
  }
  EXPECT_TRUE(reader.now().object(1).launched);
  // The reader that never drained: its channel filled after 8 steps, the rest counted as drops.
  EXPECT_EQ(slow.pushed(), 8u);
  EXPECT_EQ(slow.dropped(), 32u);
  ThrownObjectsReader late(&slow);
  EXPECT_FALSE(late.refresh().object(0).launched);  // the newest that fit: step 8, before the 10 ms launch
  // No channel: the initial snapshot (nothing thrown yet) stays.
  ThrownObjectsReader none(nullptr, objects.snapshot());
  EXPECT_EQ(none.refresh().count, 2);
}

TEST(ThrownObjects, FreeBodiesLeaveTheVehicleAloneAndFallBallistically) {
  msg::VehicleDescription vehicle;
  PlantParams pp;
  pp.p0_W = Eigen::Vector3d(0.0, 0.0, 5.0);
  QuadrotorPlant bare(vehicle, pp);
  std::vector<FreeBodySpec> bodies(2);
  bodies[0].mass_kg = 0.3;
  bodies[1].mass_kg = 0.05;
  QuadrotorPlant plant(vehicle, pp, bodies);
  ASSERT_EQ(plant.free_body_count(), 2);
  EXPECT_NEAR(plant.mass_kg(), bare.mass_kg(), 1e-12);
  EXPECT_LT((plant.com_B() - bare.com_B()).norm(), 1e-12);
  EXPECT_LT((plant.inertia_about_com_B() - bare.inertia_about_com_B()).norm(), 1e-12);

  FreeBodyState s0;
  s0.p_W = Eigen::Vector3d(1.0, 2.0, 3.0);
  s0.v_W = Eigen::Vector3d(4.0, 0.0, 2.0);
  s0.omega_W = Eigen::Vector3d(0.0, 0.0, 3.0);
  plant.set_free_body(0, s0, false);
  FreeBodyState parked;
  parked.p_W = Eigen::Vector3d(0.0, 0.0, -50.0);
  plant.set_free_body(1, parked, true);
  for (int k = 0; k < 500; ++k) {
    plant.step();
    bare.step();
  }
  const double t = 0.5;
  const FreeBodyState s = plant.free_body(0);
  const Eigen::Vector3d p = s0.p_W + t * s0.v_W + 0.5 * t * t * Eigen::Vector3d(0.0, 0.0, -kGravity_mps2);
  EXPECT_LT((s.p_W - p).norm(), 1e-9);  // Heun is exact for constant acceleration
  EXPECT_NEAR(s.v_W.z(), s0.v_W.z() - kGravity_mps2 * t, 1e-9);
  EXPECT_NEAR(s.omega_W.z(), 3.0, 1e-9);
  EXPECT_LT((plant.free_body(1).p_W - parked.p_W).norm(), 1e-12);
  EXPECT_LT(plant.free_body(1).v_W.norm(), 1e-12);
  // The falling vehicle is the same with or without the free bodies beside it.
  EXPECT_LT((plant.state().p_WB - bare.state().p_WB).norm(), 1e-12);
}

TEST(ThrownObjects, MinDistanceToBallAndBox) {
  ThrownObject ball;
  ball.shape = ThrownShape::Ball;
  ball.half_size_m.setConstant(0.1);
  ball.state.p_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
  EXPECT_NEAR(min_distance(T_WB, ball), 0.9, 1e-12);
  EXPECT_FALSE(hit(T_WB, ball, 0.25));
  T_WB.translation() = Eigen::Vector3d(0.8, 0.0, 0.0);
  EXPECT_TRUE(hit(T_WB, ball, 0.25));

  ThrownObject box;
  box.shape = ThrownShape::Box;
  box.half_size_m = Eigen::Vector3d(0.5, 0.1, 0.1);
  box.state.p_W = Eigen::Vector3d::Zero();
  box.state.q_W = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));  // long axis along y_W
  T_WB.translation() = Eigen::Vector3d(0.0, 1.0, 0.0);
  EXPECT_NEAR(min_distance(T_WB, box), 0.5, 1e-12);
  T_WB.translation() = Eigen::Vector3d(0.4, 0.0, 0.0);
  EXPECT_NEAR(min_distance(T_WB, box), 0.3, 1e-12);
  T_WB.translation() = Eigen::Vector3d(0.4, 0.8, 0.0);  // beyond a corner: both excesses
  EXPECT_NEAR(min_distance(T_WB, box), std::hypot(0.3, 0.3), 1e-12);
  T_WB.translation() = Eigen::Vector3d(0.05, 0.2, 0.0);
  EXPECT_EQ(min_distance(T_WB, box), 0.0);
}

TEST(ThrownObjects, BoxesAndSticksTumbleAndAppearInTheScene) {
  for (ThrownShape shape : {ThrownShape::Box, ThrownShape::Stick}) {
    ThrowParams tp;
    tp.count = 1;
    tp.object = shape;
    tp.first_s = 0.0;
    ThrownObjects objects(tp, 8);
    QuadrotorPlant plant(msg::VehicleDescription{}, resting(), objects.bodies());
    objects.attach(plant);
    for (int64_t k = 1; k <= 100; ++k) {
      plant.step();
      objects.update(plant, k * kNsPerMs);
    }
    const ThrownObject& o = objects.object(0);
    EXPECT_NEAR(o.state.omega_W.norm(), tp.spin_radps, 0.5);  // torque-free tumbling keeps |L|, not |omega|
    Scene scene;
    objects.append_to_scene(scene, 100 * kNsPerMs);
    ASSERT_EQ(scene.boxes.size(), 1u);
    EXPECT_TRUE(scene.spheres.empty());
    EXPECT_LT((scene.boxes[0].T_WO.translation() - o.state.p_W).norm(), 1e-12);
    const double expected_long = shape == ThrownShape::Box ? 0.5 * tp.box_size_m.x() : 0.5 * tp.stick_length_m;
    EXPECT_DOUBLE_EQ(scene.boxes[0].half_size_m.x(), expected_long);
    // Past max_flight_s it is gone from the scene.
    Scene later;
    objects.append_to_scene(later, s_to_ns(tp.max_flight_s + 0.1));
    EXPECT_TRUE(later.boxes.empty());
  }
}

// The sections a dodge world will read (SimConfig: `event_camera`, `throw`) through the params
// protocol: keys, choices, ranges.
struct DodgeSections {
  EventCameraSimParams event_camera;
  ThrowParams throws;
  template <class V> void visit(V& v) {
    v.section("event_camera", event_camera);
    v.section("throw", throws);
  }
};

TEST(DodgeVehicle, EventCameraAndThrowSectionsParse) {
  const YAML::Node root = YAML::Load(
      "event_camera: {stereo: true, c_on: 0.3, refractory_s: 0.001, roi: false}\n"
      "throw: {count: 3, object: stick, speed_mps: 9.5, distance_m: 5.0, elevation_deg: 20.0}\n");
  DodgeSections d;
  std::vector<std::string> errors;
  read_params(root, ParamOrigins{"test", {}}, d, errors);
  for (const auto& e : errors) ADD_FAILURE() << e;
  EXPECT_TRUE(d.event_camera.stereo);
  EXPECT_FALSE(d.event_camera.roi);
  EXPECT_EQ(d.event_camera.emulator.c_on, 0.3);
  EXPECT_EQ(d.event_camera.emulator.refractory_s, 0.001);
  EXPECT_EQ(d.throws.count, 3);
  EXPECT_EQ(d.throws.object, ThrownShape::Stick);
  EXPECT_EQ(d.throws.speed_mps, 9.5);
  DodgeSections bad;
  errors.clear();
  read_params(YAML::Load("throw: {speed_mps: 80, object: frisbee}\nevent_camera: {dt_min_s: 0.01, dt_max_s: 0.001}\n"),
              ParamOrigins{"test", {}}, bad, errors);
  EXPECT_EQ(errors.size(), 3u);  // out of range, unknown choice, dt_max < dt_min
}

TEST(DodgeVehicle, MatchesTheThesis) {
  YAML::Node root;
  std::string err;
  const std::string path = std::string(SWIFTLET_SOURCE_DIR) + "/config/vehicles/dodge_860g.yaml";
  ASSERT_TRUE(load_yaml_file(path, root, err)) << err;
  msg::VehicleDescription v;
  std::vector<std::string> errors;
  read_params(root, ParamOrigins{path, {}}, v, errors);
  for (const auto& e : errors) ADD_FAILURE() << e;
  EXPECT_EQ(v.name, "dodge_860g");
  EXPECT_NEAR(v.total_mass_kg(), 0.860, 1e-9);  // C.13.1
  EXPECT_NEAR(4.0 * v.f_max_N / (v.total_mass_kg() * kGravity_mps2), 3.5, 0.01);
  EXPECT_NEAR(2.0 * (std::sqrt(2.0) * v.l_pivot_m + v.b_arm_m + v.r_rot_m), 0.50, 0.001);
  const auto hfov_deg = [](const msg::CameraDescription& c) { return 2.0 * std::atan(0.5 * c.width_px / c.fx_px) * 180.0 / M_PI; };
  EXPECT_EQ(v.event_camera.mono.width_px, 320);
  EXPECT_EQ(v.event_camera.mono.height_px, 240);
  EXPECT_NEAR(hfov_deg(v.event_camera.mono), 90.0, 0.05);
  EXPECT_NEAR(hfov_deg(v.event_camera.stereo_top), 80.0, 0.05);
  EXPECT_NEAR(v.event_camera.stereo_top.p_BC_m.z() - v.event_camera.stereo_bottom().p_BC_m.z(), 0.15, 1e-12);
}

}  // namespace
}  // namespace swiftlet::sim
