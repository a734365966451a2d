// SPDX-License-Identifier: Apache-2.0
#include "pipelines/analysis/table_c1.hpp"

#include <cmath>

namespace swiftlet::analysis {

const char* sensor_label(TableSensor sensor) {
  switch (sensor) {
    case TableSensor::MonoFrame: return "mono frame";
    case TableSensor::StereoFrame: return "stereo frame";
    case TableSensor::MonoEvent: return "mono event";
  }
  return "?";
}

const char* sensor_key(TableSensor sensor) {
  switch (sensor) {
    case TableSensor::MonoFrame: return "mono_frame";
    case TableSensor::StereoFrame: return "stereo_frame";
    case TableSensor::MonoEvent: return "mono_event";
  }
  return "?";
}

namespace {

// Lower bound, mean, upper bound (Sec. C.4.4), by index 0, 1, 2.
double level(double lower, double upper, int i) { return i == 0 ? lower : (i == 1 ? 0.5 * (lower + upper) : upper); }

bool within(double a, double b, double tolerance) { return std::abs(a - b) <= tolerance + 1e-9; }

}  // namespace

std::array<TableC1Entry, kTableC1Entries> reproduce_table_c1(const TableC1CaseStudy& study) {
  std::array<TableC1Entry, kTableC1Entries> out{};
  size_t n = 0;
  // Rows within a sensor's block: frame cameras range-major over three levels of range and of
  // latency; the event camera four agilities per range, 200 m/s² first.
  int block_row = 0;
  TableSensor block = kTableC1Published[0].sensor;
  for (int row = 0; row < kTableC1Rows; ++row) {
    const TableC1PublishedRow& printed = kTableC1Published[static_cast<size_t>(row)];
    if (printed.sensor != block) {
      block = printed.sensor;
      block_row = 0;
    }
    for (int a = 0; a < 4; ++a) {
      if (std::isnan(printed.speed_mps[static_cast<size_t>(a)])) continue;
      TableC1Entry& e = out[n++];
      e.row = row;
      e.accel_index = a;
      e.sensor = printed.sensor;
      e.accel_mps2 = kTableC1Accel_mps2[static_cast<size_t>(a)];
      e.published_mps = printed.speed_mps[static_cast<size_t>(a)];
      const Agility agility{e.accel_mps2, study.radius_m};
      if (printed.sensor == TableSensor::MonoEvent) {
        e.range_m = level(study.event_range.lower_m, study.event_range.upper_m, block_row / 4);
        const EventSpeed solved = event_max_speed(e.range_m, agility, study.event_camera);
        e.computed_mps = solved.speed_mps;
        e.latency_s = solved.latency_s;
      } else {
        const bool mono = printed.sensor == TableSensor::MonoFrame;
        const RangeBounds range = mono ? study.mono_range : study.stereo_range;
        const LatencyBounds latency = mono ? study.mono_latency : study.stereo_latency;
        e.range_m = level(range.lower_m, range.upper_m, block_row / 3);
        e.latency_s = level(latency.lower_s, latency.upper_s, block_row % 3);
        e.computed_mps = max_speed_mps({e.range_m, e.latency_s}, agility);
      }
      e.match = within(e.computed_mps, e.published_mps, kTableC1Tolerance_mps);
      for (const TableC1Note& note : kTableC1Notes) {
        if (note.row != row || note.accel_index != a) continue;
        e.note = note.note;
        e.alt_range_m = note.alt_range_m;
        if (!std::isnan(note.alt_range_m)) {
          // Only the range differs; a frame row keeps its latency.
          e.alt_computed_mps = max_speed_mps({note.alt_range_m, e.latency_s}, agility);
          e.alt_match = within(e.alt_computed_mps, e.published_mps, kTableC1Tolerance_mps);
        }
      }
    }
    ++block_row;
  }
  return out;
}

}  // namespace swiftlet::analysis
