// SPDX-License-Identifier: Apache-2.0
// Table C.1 of the thesis (Sec. C.4.4, p. 83), recomputed: the case study's parameters (Sec.
// C.4.1–C.4.3), the speeds the thesis prints, and the model's (latency_model.hpp) beside them.
// Frame rows combine the lower bound, the mean and the upper bound of range and latency through
// (C.9); event rows solve (C.9) with (C.14) at each agility. The printed numbers are only the
// comparison column: nothing here is fitted to them but the event camera's focal length, below.
#pragma once
#include <array>
#include <limits>

#include "pipelines/analysis/latency_model.hpp"

namespace swiftlet::analysis {

enum class TableSensor { MonoFrame, StereoFrame, MonoEvent };
const char* sensor_label(TableSensor sensor);  // "mono frame", "stereo frame", "mono event"
const char* sensor_key(TableSensor sensor);    // "mono_frame", "stereo_frame", "mono_event"

inline constexpr int kTableC1Rows = 30;
inline constexpr int kTableC1Entries = 9 * 4 + 9 * 4 + 12;
inline constexpr std::array<double, 4> kTableC1Accel_mps2 = {10.0, 25.0, 50.0, 200.0};  // ū_2 (C.4.3)
// The table prints speeds to 0.01 m/s; the thesis seems to truncate some (3.486 is printed 3.48)
// and round others (7.196 is 7.20), so an entry matches when within one printed digit.
inline constexpr double kTableC1Tolerance_mps = 0.01;
// Latencies are printed to 1 ms (the event rows' are the model's output).
inline constexpr double kTableC1LatencyTolerance_s = 0.001;

inline constexpr double kDash = std::numeric_limits<double>::quiet_NaN();

// One printed row: range and latency as printed, one speed per ū column (kDash: "-").
struct TableC1PublishedRow {
  TableSensor sensor;
  double range_m;
  double latency_s;
  std::array<double, 4> speed_mps;
};

// Transcribed from Table C.1, "The results of our case study" (Falanga 2020, p. 83).
inline constexpr std::array<TableC1PublishedRow, kTableC1Rows> kTableC1Published = {{
    {TableSensor::MonoFrame, 2.0, 0.026, {3.48, 5.37, 7.38, 13.47}},
    {TableSensor::MonoFrame, 2.0, 0.033, {3.44, 5.27, 7.20, 12.83}},
    {TableSensor::MonoFrame, 2.0, 0.040, {3.40, 5.17, 7.02, 12.30}},
    {TableSensor::MonoFrame, 4.0, 0.026, {5.23, 8.06, 11.07, 26.94}},
    {TableSensor::MonoFrame, 4.0, 0.033, {5.17, 7.91, 10.79, 25.73}},
    {TableSensor::MonoFrame, 4.0, 0.040, {5.10, 7.76, 10.53, 24.62}},
    {TableSensor::MonoFrame, 6.0, 0.026, {6.97, 10.74, 14.76, 40.41}},
    {TableSensor::MonoFrame, 6.0, 0.033, {6.89, 10.54, 14.39, 38.59}},
    {TableSensor::MonoFrame, 6.0, 0.040, {6.81, 10.35, 14.03, 36.93}},
    {TableSensor::StereoFrame, 2.0, 0.017, {3.54, 5.51, 7.64, 14.37}},
    {TableSensor::StereoFrame, 2.0, 0.043, {3.38, 5.13, 6.93, 12.06}},
    {TableSensor::StereoFrame, 2.0, 0.070, {3.24, 4.80, 6.35, 10.39}},
    {TableSensor::StereoFrame, 5.0, 0.017, {8.86, 13.77, 19.11, 35.93}},
    {TableSensor::StereoFrame, 5.0, 0.043, {8.50, 12.83, 17.34, 30.16}},
    {TableSensor::StereoFrame, 5.0, 0.070, {8.10, 12.01, 15.88, 25.98}},
    {TableSensor::StereoFrame, 8.0, 0.017, {14.17, 22.03, 30.57, 57.50}},
    {TableSensor::StereoFrame, 8.0, 0.043, {13.54, 20.53, 27.75, 48.25}},
    {TableSensor::StereoFrame, 8.0, 0.070, {12.95, 19.21, 25.40, 41.56}},
    {TableSensor::MonoEvent, 2.0, 0.002, {kDash, kDash, kDash, 16.12}},
    {TableSensor::MonoEvent, 2.0, 0.003, {kDash, kDash, 8.06, kDash}},
    {TableSensor::MonoEvent, 2.0, 0.004, {kDash, 5.70, kDash, kDash}},
    {TableSensor::MonoEvent, 2.0, 0.007, {3.60, kDash, kDash, kDash}},
    {TableSensor::MonoEvent, 5.0, 0.004, {kDash, kDash, kDash, 39.53}},
    {TableSensor::MonoEvent, 5.0, 0.008, {kDash, kDash, 19.76, kDash}},
    {TableSensor::MonoEvent, 5.0, 0.011, {kDash, 13.98, kDash, kDash}},
    {TableSensor::MonoEvent, 5.0, 0.017, {8.84, kDash, kDash, kDash}},
    {TableSensor::MonoEvent, 8.0, 0.006, {kDash, kDash, kDash, 62.06}},
    {TableSensor::MonoEvent, 8.0, 0.012, {kDash, kDash, 31.03, kDash}},
    {TableSensor::MonoEvent, 8.0, 0.018, {kDash, 21.94, kDash, kDash}},
    {TableSensor::MonoEvent, 8.0, 0.029, {13.88, kDash, kDash, kDash}},
}};

// What we found for the entries the row's own parameters do not reproduce (README, "Perception
// latency model"). alt_range_m (or NaN): a sensing range at which (C.9) does give the printed value.
struct TableC1Note {
  int row;          // index into kTableC1Published
  int accel_index;  // index into kTableC1Accel_mps2
  double alt_range_m;
  const char* note;
};
inline constexpr const char* kStaleRange =
    "the first three columns of the 4 m and 6 m rows are (C.9) at 3 m and 4 m, the mean and upper bound of a "
    "2-4 m range; the 200 m/s^2 column and Sec. C.4.1 use 2-6 m";
inline constexpr std::array<TableC1Note, 20> kTableC1Notes = {{
    {1, 3, kDash, "likely a typo for 12.86: the rest of its row and column match; 12.83 needs tau = 0.0334 s"},
    {3, 0, 3.0, kStaleRange}, {3, 1, 3.0, kStaleRange}, {3, 2, 3.0, kStaleRange},
    {4, 0, 3.0, kStaleRange}, {4, 1, 3.0, kStaleRange}, {4, 2, 3.0, kStaleRange},
    {5, 0, 3.0, kStaleRange}, {5, 1, 3.0, kStaleRange}, {5, 2, 3.0, kStaleRange},
    {6, 0, 4.0, kStaleRange}, {6, 1, 4.0, kStaleRange}, {6, 2, 4.0, kStaleRange},
    {7, 0, 4.0, kStaleRange}, {7, 1, 4.0, kStaleRange}, {7, 2, 4.0, kStaleRange},
    {8, 0, 4.0, kStaleRange}, {8, 1, 4.0, kStaleRange}, {8, 2, 4.0, kStaleRange},
    {13, 0, kDash, "likely a typo for 8.46: the rest of its row and column match; 8.50 needs tau = 0.0405 s"},
}};

struct RangeBounds {
  double lower_m = 0.0;
  double upper_m = 0.0;
};

// The case study of Sec. C.4, as the table was computed (the values the printed speeds require,
// each also the thesis' own statement).
struct TableC1CaseStudy {
  double radius_m = 0.75;  // r = r_v + r_o = 0.25 + 0.5 m (C.4.3)
  RangeBounds mono_range{2.0, 6.0};  // Sec. C.4.1: the obstacle across 10 % and 5 % of the image
  // Sec. C.4.2 as printed. Its camera (t_f 0.020, t_E 0.005, t_T 0.0004 s) gives C.9.2's lower
  // bound 0.0254 s, but the speeds need 0.026 (the 6 m / 200 m/s^2 entry: 0.02599-0.02602 s).
  LatencyBounds mono_latency{0.026, 0.040};
  RangeBounds stereo_range{2.0, 8.0};  // Sec. C.4.1
  // Sec. C.4.2 / C.10.2: one frame of the 60 Hz RealSense R200 — 1/60 s, printed 0.017 (the
  // speeds need 1/60: at 0.017 the 8 m / 200 m/s^2 entry would be 57.36, not 57.50) — and the
  // Bumblebee XB3's datasheet latency.
  LatencyBounds stereo_latency = stereo_latency_bounds(60.0, 0.070);
  RangeBounds event_range{2.0, 8.0};  // Sec. C.4.1
  // "VGA, 4 mm" in pixels, backed out of the 12 event rows (with r_o = 0.5 m, Δu = 1 px, d = s):
  // every f from 304.6 to 305.1 px gives all twelve to the printed digit (303.6-305.6 px within
  // 0.01 m/s). 4 mm over 305 px is a 13.1 µm pitch: 640 px across a 92.7° field of view.
  EventCamera event_camera{305.0, 0.5, 1.0};
};

struct TableC1Entry {
  int row = 0;                     // index into kTableC1Published
  int accel_index = 0;             // index into kTableC1Accel_mps2
  TableSensor sensor = TableSensor::MonoFrame;
  double range_m = 0.0;            // the model's inputs for the row (from the case study's bounds)
  double latency_s = 0.0;          // frame rows: the bound or mean; event rows: τ_E of the solve
  double accel_mps2 = 0.0;
  double published_mps = 0.0;
  double computed_mps = 0.0;
  bool match = false;              // |computed − published| ≤ kTableC1Tolerance_mps
  double alt_range_m = kDash;      // from kTableC1Notes, with (C.9) evaluated there
  double alt_computed_mps = kDash;
  bool alt_match = false;
  const char* note = nullptr;      // from kTableC1Notes
};

// Every printed speed of the table (84), in row order, with the model's value.
std::array<TableC1Entry, kTableC1Entries> reproduce_table_c1(const TableC1CaseStudy& study = {});

}  // namespace swiftlet::analysis
