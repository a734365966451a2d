// SPDX-License-Identifier: Apache-2.0
// Table C.1 recomputed from the case study's parameters: the rows' printed range and latency are
// the case study's levels; exactly the entries pinned here match to 0.01 m/s (64 of 84) and each
// other one has its note (18 reproduce at the range the note names, 2 are likely typos); the
// focal length behind the event rows is pinned by scanning it; and the two readings of the
// parameters the table needs (stereo 1/60 s, not 0.017; mono 0.026, not C.9.2's 0.0254) matter.
#include "pipelines/analysis/table_c1.hpp"

#include <cmath>
#include <set>
#include <utility>

#include <gtest/gtest.h>

namespace swiftlet::analysis {
namespace {

int matches(const std::array<TableC1Entry, kTableC1Entries>& entries) {
  int n = 0;
  for (const TableC1Entry& e : entries) n += e.match ? 1 : 0;
  return n;
}

TEST(TableC1, RowsAreTheCaseStudysLevels) {
  const auto entries = reproduce_table_c1();
  std::set<int> rows;
  for (const TableC1Entry& e : entries) {
    const TableC1PublishedRow& printed = kTableC1Published[static_cast<size_t>(e.row)];
    rows.insert(e.row);
    EXPECT_EQ(e.sensor, printed.sensor);
    EXPECT_DOUBLE_EQ(e.range_m, printed.range_m) << e.row;
    // Frame rows: the level, printed to 1 ms (0.0433 as 0.043, 1/60 as 0.017). Event rows: the
    // latency the solve gives, which the thesis printed as its output.
    const double tolerance = e.sensor == TableSensor::MonoEvent ? kTableC1LatencyTolerance_s : 0.0005;
    EXPECT_NEAR(e.latency_s, printed.latency_s, tolerance + 1e-12) << e.row;
    EXPECT_DOUBLE_EQ(e.accel_mps2, kTableC1Accel_mps2[static_cast<size_t>(e.accel_index)]);
  }
  EXPECT_EQ(rows.size(), 30u);
}

TEST(TableC1, ExactlyThePinnedEntriesMatch) {
  // (row, ū column) of every entry the row's own parameters do not reproduce.
  const std::set<std::pair<int, int>> expected_mismatches = {
      {1, 3},                                  // mono 2 m, 0.033 s, 200 m/s²: 12.83 (12.864)
      {3, 0}, {3, 1}, {3, 2}, {4, 0}, {4, 1}, {4, 2}, {5, 0}, {5, 1}, {5, 2},  // mono 4 m: at 3 m
      {6, 0}, {6, 1}, {6, 2}, {7, 0}, {7, 1}, {7, 2}, {8, 0}, {8, 1}, {8, 2},  // mono 6 m: at 4 m
      {13, 0},                                 // stereo 5 m, 0.043 s, 10 m/s²: 8.50 (8.459)
  };
  const auto entries = reproduce_table_c1();
  std::set<std::pair<int, int>> mismatches;
  int stereo = 0, event = 0, mono = 0;
  for (const TableC1Entry& e : entries) {
    if (!e.match) {
      mismatches.insert({e.row, e.accel_index});
      EXPECT_NE(e.note, nullptr) << e.row << " " << e.accel_index;  // every mismatch is explained
    } else {
      EXPECT_EQ(e.note, nullptr) << e.row << " " << e.accel_index;
      EXPECT_LE(std::abs(e.computed_mps - e.published_mps), kTableC1Tolerance_mps + 1e-9);
      (e.sensor == TableSensor::MonoFrame ? mono : (e.sensor == TableSensor::StereoFrame ? stereo : event))++;
    }
  }
  EXPECT_EQ(mismatches, expected_mismatches);
  EXPECT_EQ(matches(entries), 64);
  EXPECT_EQ(mono, 17);
  EXPECT_EQ(stereo, 35);
  EXPECT_EQ(event, 12);
  // Most entries agree after rounding to the printed digit; the rest are one digit off (truncated).
  int rounded = 0;
  for (const TableC1Entry& e : entries) rounded += e.match && std::abs(e.computed_mps - e.published_mps) <= 0.005 ? 1 : 0;
  EXPECT_EQ(rounded, 58);
}

TEST(TableC1, MismatchesReproduceWhereTheNoteSays) {
  for (const TableC1Entry& e : reproduce_table_c1()) {
    if (e.match) continue;
    if (std::isnan(e.alt_range_m)) {
      // The likely typos: nothing near the row's parameters gives them; off by more than 0.03.
      EXPECT_GT(std::abs(e.computed_mps - e.published_mps), 0.03) << e.row;
      EXPECT_FALSE(e.alt_match);
    } else {
      EXPECT_TRUE(e.alt_match) << e.row << " " << e.accel_index << ": " << e.alt_computed_mps;
      EXPECT_DOUBLE_EQ(e.alt_range_m, e.range_m == 4.0 ? 3.0 : 4.0);
    }
  }
  // The 200 m/s² column of those rows does match at the printed 4 m and 6 m.
  for (const TableC1Entry& e : reproduce_table_c1()) {
    if (e.sensor == TableSensor::MonoFrame && e.accel_index == 3 && e.row != 1) {
      EXPECT_TRUE(e.match) << e.row;
    }
  }
}

TEST(TableC1, FocalLengthBackedOutOfTheEventRows) {
  // Scan f: the focal lengths that reproduce all twelve event rows, to the table's tolerance and
  // to the printed digit after rounding; the chosen 305 px is inside both.
  double lo = 0.0, hi = 0.0, lo_rounded = 0.0, hi_rounded = 0.0;
  for (double f = 300.0; f <= 310.0; f += 0.01) {
    TableC1CaseStudy study;
    study.event_camera.focal_px = f;
    int ok = 0, ok_rounded = 0;
    for (const TableC1Entry& e : reproduce_table_c1(study)) {
      if (e.sensor != TableSensor::MonoEvent) continue;
      ok += e.match ? 1 : 0;
      ok_rounded += std::abs(e.computed_mps - e.published_mps) <= 0.005 ? 1 : 0;
    }
    if (ok == 12) {
      if (lo == 0.0) lo = f;
      hi = f;
    }
    if (ok_rounded == 12) {
      if (lo_rounded == 0.0) lo_rounded = f;
      hi_rounded = f;
    }
  }
  EXPECT_NEAR(lo, 303.64, 0.015);
  EXPECT_NEAR(hi, 305.60, 0.015);
  EXPECT_NEAR(lo_rounded, 304.64, 0.015);
  EXPECT_NEAR(hi_rounded, 305.10, 0.015);
  const double f = TableC1CaseStudy{}.event_camera.focal_px;
  EXPECT_GT(f, lo_rounded);
  EXPECT_LT(f, hi_rounded);
}

TEST(TableC1, TheTableNeedsItsOwnReadingOfThePrintedLatencies) {
  const int all = matches(reproduce_table_c1());
  // Stereo at the printed 0.017 s instead of 1/60 s: eleven more entries fail.
  TableC1CaseStudy printed_stereo;
  printed_stereo.stereo_latency.lower_s = 0.017;
  EXPECT_EQ(matches(reproduce_table_c1(printed_stereo)), all - 11);
  // Mono at C.9.2's lower bound for the stated camera, 0.0254 s, instead of 0.026: six more.
  TableC1CaseStudy derived_mono;
  derived_mono.mono_latency.lower_s = 0.0254;
  EXPECT_EQ(matches(reproduce_table_c1(derived_mono)), all - 6);
}

}  // namespace
}  // namespace swiftlet::analysis
