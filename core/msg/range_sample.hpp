// SPDX-License-Identifier: Apache-2.0
// A downward rangefinder reading (TeraRanger-like time of flight, F.2.6): distance along -z_B to
// whatever is below (ground or the pad). valid = false: out of range or no return.
#pragma once
#include "core/msg/header.hpp"

namespace swiftlet::msg {

struct RangeSample {
  Header header;
  double range_m = 0.0;
  bool valid = false;
};

}  // namespace swiftlet::msg
