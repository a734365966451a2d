// SPDX-License-Identifier: Apache-2.0
// Recorded messages decode to exactly what was encoded (replay and report rely on it), and a
// missing field is named in the error.
#include <gtest/gtest.h>

#include "core/msg_codec.hpp"

namespace swiftlet::codec {
namespace {

TEST(MsgCodec, GapSightingRoundTripsExactly) {
  msg::GapSighting g;
  g.header.stamp_ns = 987654321;
  g.center_W = Eigen::Vector3d(3.0, 1.0 / 3.0, 1.5);
  g.q_WG = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  g.width_m = 0.8000000000000002;
  g.height_m = 0.3;
  g.distance_m = 1.5;
  g.reprojection_px = 0.125;
  const nlohmann::json j = nlohmann::json::parse(Codec<msg::GapSighting>::encode(g).dump());
  msg::GapSighting back;
  std::string err;
  ASSERT_TRUE(Codec<msg::GapSighting>::decode(j, back, err)) << err;
  EXPECT_EQ(back.header.stamp_ns, g.header.stamp_ns);
  EXPECT_EQ(back.center_W, g.center_W);
  EXPECT_EQ(back.q_WG.coeffs(), g.q_WG.coeffs());
  EXPECT_EQ(back.width_m, g.width_m);
  EXPECT_EQ(back.height_m, g.height_m);
  EXPECT_EQ(back.distance_m, g.distance_m);
  EXPECT_EQ(back.reprojection_px, g.reprojection_px);
  nlohmann::json missing = j;
  missing.erase("width_m");
  EXPECT_FALSE(Codec<msg::GapSighting>::decode(missing, back, err));
  EXPECT_NE(err.find("width_m"), std::string::npos) << err;
}

TEST(MsgCodec, TargetDetectionRoundTripsExactly) {
  msg::TargetDetection d;
  d.header.stamp_ns = 1234567890123;
  d.header.seq = 7;
  d.p_W = Eigen::Vector3d(0.1, -2.0 / 3.0, 1e-17);
  d.distance_m = 3.000000000000001;
  d.reprojection_px = 0.25;
  d.id = 582;
  const nlohmann::json j = nlohmann::json::parse(Codec<msg::TargetDetection>::encode(d).dump());
  msg::TargetDetection back;
  std::string err;
  ASSERT_TRUE(Codec<msg::TargetDetection>::decode(j, back, err)) << err;
  EXPECT_EQ(back.header.stamp_ns, d.header.stamp_ns);
  EXPECT_EQ(back.header.seq, d.header.seq);
  EXPECT_EQ(back.p_W, d.p_W);
  EXPECT_EQ(back.distance_m, d.distance_m);
  EXPECT_EQ(back.reprojection_px, d.reprojection_px);
  EXPECT_EQ(back.id, 582);
}

TEST(MsgCodec, RangeSampleRoundTripsAndNamesAMissingField) {
  msg::RangeSample r;
  r.header.stamp_ns = 42;
  r.range_m = 0.0999;
  r.valid = true;
  nlohmann::json j = nlohmann::json::parse(Codec<msg::RangeSample>::encode(r).dump());
  msg::RangeSample back;
  std::string err;
  ASSERT_TRUE(Codec<msg::RangeSample>::decode(j, back, err)) << err;
  EXPECT_EQ(back.range_m, r.range_m);
  EXPECT_TRUE(back.valid);
  j.erase("range_m");
  EXPECT_FALSE(Codec<msg::RangeSample>::decode(j, back, err));
  EXPECT_NE(err.find("range_m"), std::string::npos) << err;
}

}  // namespace
}  // namespace swiftlet::codec
