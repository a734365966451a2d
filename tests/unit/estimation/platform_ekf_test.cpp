// SPDX-License-Identifier: Apache-2.0
// Landing-platform EKF (F.2.3): Jacobian of the model, convergence on line, circle and
// figure-eight paths from noisy 20 Hz detections, prediction through a 2 s detection gap
// (F.4.5), outlier and stale-measurement rejection.
#include "pipelines/estimation/platform_ekf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "core/msg/time.hpp"

namespace swiftlet::estimation {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(PlatformEkf, ModelJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    PlatformEkf::State x;
    x << 5 * u(rng), 5 * u(rng), u(rng), 3 * u(rng), 4 * u(rng), trial % 5 == 0 ? 1e-9 : u(rng);
    const double dt = 0.01 + 0.05 * std::abs(u(rng));
    PlatformEkf::Cov F;
    PlatformEkf::propagate(x, dt, &F);
    for (int j = 0; j < PlatformEkf::kN; ++j) {
      const double h = 1e-6;
      PlatformEkf::State xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      const PlatformEkf::State col = (PlatformEkf::propagate(xp, dt) - PlatformEkf::propagate(xm, dt)) / (2 * h);
      EXPECT_LT((col - F.col(j)).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial << " column " << j;
    }
  }
}

struct Truth {
  Eigen::Vector3d p;
  Eigen::Vector3d v;
};
using Path = std::function<Truth(double)>;

Truth line(double t) { return {Eigen::Vector3d(1.2 * t, 0.5 * 1.2 * t, 0.3), Eigen::Vector3d(1.2, 0.6, 0.0)}; }
Truth circle(double t) {
  const double r = 8.0, w = 2.5 / r;
  return {Eigen::Vector3d(r * std::cos(w * t), r * std::sin(w * t), 0.3),
          Eigen::Vector3d(-r * w * std::sin(w * t), r * w * std::cos(w * t), 0.0)};
}
Truth figure8(double t) {  // Gerono lemniscate 40 x 20 m, 4 m/s peak
  const double a = 20.0, w = 0.2;
  return {Eigen::Vector3d(a * std::sin(w * t), a * std::sin(w * t) * std::cos(w * t), 0.3),
          Eigen::Vector3d(a * w * std::cos(w * t), a * w * std::cos(2 * w * t), 0.0)};
}

struct RunResult {
  double pos_err_end = 0, vel_err_end = 0, pred_err_after_gap = 0;
  double gap_travel = 0;  // how far the platform moved during the gap (what holding would miss)
};

// 20 Hz detections with 5 cm noise for 20 s; a 2 s gap from 12 to 14 s where the filter only
// predicts. Errors: at 12 s (converged), and the prediction at the end of the gap.
RunResult run(const Path& path) {
  PlatformEkf ekf;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 0.05);
  RunResult out;
  for (int64_t t = 0; t <= 20000 * kMs; t += 50 * kMs) {
    const double ts = ns_to_s(t);
    const bool gap = ts > 12.0 && ts < 14.0;
    if (std::abs(ts - 14.0) < 1e-9) {
      const PlatformPrediction p = ekf.predict(t);
      out.pred_err_after_gap = (p.p_W - path(ts).p).norm();
      out.gap_travel = (path(ts).p - path(12.0).p).norm();
    }
    if (gap) continue;
    const Truth tr = path(ts);
    ekf.update(tr.p + Eigen::Vector3d(n(rng), n(rng), n(rng)), t);
    if (std::abs(ts - 12.0) < 1e-9) {
      const PlatformPrediction p = ekf.predict(t);
      out.pos_err_end = (p.p_W - tr.p).norm();
      out.vel_err_end = (p.v_W - tr.v).norm();
    }
  }
  return out;
}

TEST(PlatformEkf, ConvergesOnEachPathAndPredictsThroughATwoSecondGap) {
  const RunResult l = run(line), c = run(circle), f = run(figure8);
  EXPECT_LT(l.pos_err_end, 0.05);
  EXPECT_LT(l.vel_err_end, 0.1);
  EXPECT_LT(l.pred_err_after_gap, 0.1 * l.gap_travel);  // 0.16 m of 2.7 m measured
  EXPECT_LT(c.pos_err_end, 0.08);
  EXPECT_LT(c.vel_err_end, 0.2);
  EXPECT_LT(c.pred_err_after_gap, 0.1 * c.gap_travel);  // the turn rate keeps it on the circle: 0.18 of 4.9 m
  EXPECT_LT(f.pos_err_end, 0.1);
  EXPECT_LT(f.vel_err_end, 0.4);
  // Curvature and speed change during the gap, which no model without the path predicts:
  // 3.1 m of 7.7 m measured, still well inside a down camera's footprint at 3 m height.
  EXPECT_LT(f.pred_err_after_gap, 0.5 * f.gap_travel);
  RecordProperty("gap_pred_err_line_m", std::to_string(l.pred_err_after_gap));
  RecordProperty("gap_pred_err_circle_m", std::to_string(c.pred_err_after_gap));
  RecordProperty("gap_pred_err_figure8_m", std::to_string(f.pred_err_after_gap));
}

TEST(PlatformEkf, WithoutTurnRateItIsTheConstantVelocityModelOfF2) {
  PlatformEkfParams p;
  p.sigma_omega_rw = 0.0;
  p.init_sigma_omega_radps = 0.0;
  PlatformEkf ekf(p);
  for (int64_t t = 0; t <= 10000 * kMs; t += 50 * kMs) ekf.update(circle(ns_to_s(t)).p, t);
  EXPECT_EQ(ekf.state()(5), 0.0);
}

TEST(PlatformEkf, RejectsOutliersAndStaleDetections) {
  PlatformEkf ekf;
  int64_t t = 0;
  for (; t <= 3000 * kMs; t += 50 * kMs) ekf.update(line(ns_to_s(t)).p, t);
  ASSERT_TRUE(ekf.initialized());
  EXPECT_EQ(ekf.update(line(ns_to_s(t)).p + Eigen::Vector3d(3, 0, 0), t),
            PlatformEkf::Update::Rejected);
  EXPECT_EQ(ekf.rejected(), 1u);
  EXPECT_EQ(ekf.update(line(1.0).p, 1000 * kMs), PlatformEkf::Update::Stale);
  EXPECT_EQ(ekf.update(line(ns_to_s(t + 50 * kMs)).p, t + 50 * kMs), PlatformEkf::Update::Accepted);
}

// A filter confidently on the wrong course rejects every true detection; a run of
// reinit_after_rejections rejections restarts it from the detections.
TEST(PlatformEkf, ARunOfRejectionsReinitializesOnTheDetections) {
  PlatformEkf ekf;
  int64_t t = 0;
  for (; t <= 3000 * kMs; t += 50 * kMs) ekf.update(line(ns_to_s(t)).p, t);
  ASSERT_TRUE(ekf.initialized());
  // The pad is really 4 m to the side of where the filter believes (e.g. a wrong first fix).
  const Eigen::Vector3d offset(0.0, 4.0, 0.0);
  const int run = PlatformEkfParams{}.reinit_after_rejections;
  for (int i = 1; i < run; ++i, t += 50 * kMs) {
    EXPECT_EQ(ekf.update(line(ns_to_s(t)).p + offset, t), PlatformEkf::Update::Rejected);
  }
  EXPECT_EQ(ekf.reinits(), 0u);
  EXPECT_EQ(ekf.update(line(ns_to_s(t)).p + offset, t), PlatformEkf::Update::Initializing);
  EXPECT_EQ(ekf.reinits(), 1u);
  for (int i = 0; i < 40; ++i) {
    t += 50 * kMs;
    ekf.update(line(ns_to_s(t)).p + offset, t);
  }
  ASSERT_TRUE(ekf.initialized());
  EXPECT_LT((ekf.predict(t).p_W - (line(ns_to_s(t)).p + offset)).norm(), 0.1);
}

// The sim's figure-eight (sim/platform_path): two tangent circles of 6 m at 4.2 m/s, the turn
// rate flipping from +0.7 to -0.7 rad/s at the crossing every lobe (8.98 s).
constexpr double kLobeR = 6.0, kLobeV = 4.2, kLobeW = kLobeV / kLobeR;
const double kLobeT = 2.0 * M_PI / kLobeW;
Truth tangent_circles(double t) {
  const double s = std::fmod(t, 2.0 * kLobeT);
  const double sign = s < kLobeT ? 1.0 : -1.0;
  const double th = kLobeW * (s < kLobeT ? s : s - kLobeT);
  return {Eigen::Vector3d(kLobeR * std::sin(th), sign * kLobeR * (1.0 - std::cos(th)), 0.4),
          Eigen::Vector3d(kLobeV * std::cos(th), sign * kLobeV * std::sin(th), 0.0)};
}

struct FlipResult {
  double mean_after_flip_m = 0.0;   // 0.5 s-ahead prediction error, mean over the 1.5 s after a flip
  double recovered_after_s = 0.0;   // latest time after a flip at which that error was above 0.2 m
  double worst_steady_m = 0.0;      // the same, mid-lobe
  double max_maneuver_after_flip = 0.0;
  double max_maneuver_steady = 0.0;
};

// 20 Hz detections with 1 cm noise (the sim's tag detections at 1-6 m) over three lobes.
FlipResult run_flips(const PlatformEkfParams& p) {
  PlatformEkf ekf(p);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 0.01);
  FlipResult out;
  double sum = 0.0;
  int count = 0;
  for (int64_t t = 0; t <= s_to_ns(3.0 * kLobeT); t += 50 * kMs) {
    const double ts = ns_to_s(t);
    ekf.update(tangent_circles(ts).p + Eigen::Vector3d(n(rng), n(rng), n(rng)), t);
    if (ts < 0.5 * kLobeT) continue;  // converged on the first lobe
    const double since_flip = std::fmod(ts, kLobeT);
    const double err = (ekf.predict(t + 500 * kMs).p_W - tangent_circles(ts + 0.5).p).norm();
    if (since_flip < 1.5) {
      sum += err;
      ++count;
      if (err > 0.2) out.recovered_after_s = std::max(out.recovered_after_s, since_flip);
      out.max_maneuver_after_flip = std::max(out.max_maneuver_after_flip, ekf.maneuver_probability());
    } else if (since_flip > 3.0 && since_flip < kLobeT - 0.6) {
      out.worst_steady_m = std::max(out.worst_steady_m, err);
      out.max_maneuver_steady = std::max(out.max_maneuver_steady, ekf.maneuver_probability());
    }
  }
  out.mean_after_flip_m = sum / count;
  return out;
}

// The IMM follows the turn-rate flip better than the single random-walk turn rate tuned for it,
// without giving up accuracy in the steady turns, and its manoeuvre probability tells a flip from
// a steady turn (the landing descent uses that). Measured with the flight's sigma_z_m = 0.05:
// mean 0.5 s-ahead error over the 1.5 s after a flip 0.26 m (single 0.34 m); steady 0.10 m
// (single 0.11 m); manoeuvre probability up to 0.43 after a flip, at most 0.03 in steady turns.
// Both need ~0.55 s until the 0.5 s-ahead prediction is within 0.2 m again: the new turn rate
// only shows in the positions that long.
TEST(PlatformEkf, InteractingMultipleModelFollowsATurnRateFlip) {
  PlatformEkfParams single;
  single.sigma_omega_rw = 0.5;  // the single filter's best compromise (was the landing default)
  PlatformEkfParams imm;
  imm.sigma_omega_rw = 0.1;
  imm.maneuver_sigma_omega_rw = 5.0;
  const FlipResult a = run_flips(single), b = run_flips(imm);
  RecordProperty("single_after_flip_m", std::to_string(a.mean_after_flip_m));
  RecordProperty("imm_after_flip_m", std::to_string(b.mean_after_flip_m));
  RecordProperty("single_recovered_s", std::to_string(a.recovered_after_s));
  RecordProperty("imm_recovered_s", std::to_string(b.recovered_after_s));
  RecordProperty("single_steady_m", std::to_string(a.worst_steady_m));
  RecordProperty("imm_steady_m", std::to_string(b.worst_steady_m));
  std::printf("after flip: single %.3f m %.2f s, imm %.3f m %.2f s; steady: single %.3f imm %.3f m; p %.2f / %.2f\n",
              a.mean_after_flip_m, a.recovered_after_s, b.mean_after_flip_m, b.recovered_after_s, a.worst_steady_m,
              b.worst_steady_m, b.max_maneuver_after_flip, b.max_maneuver_steady);
  EXPECT_LT(b.mean_after_flip_m, 0.85 * a.mean_after_flip_m);
  EXPECT_LT(b.worst_steady_m, 1.05 * a.worst_steady_m);
  EXPECT_GT(b.max_maneuver_after_flip, 0.3);  // the flip is recognised …
  EXPECT_LT(b.max_maneuver_steady, 0.1);      // … and a steady turn is not a manoeuvre
  EXPECT_EQ(a.max_maneuver_after_flip, 0.0);  // without a manoeuvre model there is none
}

}  // namespace
}  // namespace swiftlet::estimation
