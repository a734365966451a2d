// SPDX-License-Identifier: Apache-2.0
// A vehicle's pose sensor (config/vehicles/*.yaml, section `pose_sensor`): the VIO-like source of
// position and attitude fixes — its rate, its delay and its noise while it tracks. A property of
// the vehicle's camera and VIO, the same for every mission flown with it; the simulator's pose
// sensor draws its fixes from it (sim/pose_sensor.hpp), and how it degrades without landmarks
// depends on the world (the mission's `vio:` section), not here.
#pragma once

namespace swiftlet::msg {

struct PoseSensorSpec {
  double rate_hz = 30.0;
  double latency_s = 0.020;
  double sigma_p_m = 0.005;
  double sigma_q_rad = 0.005;

  template <class V> void visit(V& v) {
    v.num("rate_hz", rate_hz, 0.1, 1000.0, "capture rate, Hz");
    v.num("latency_s", latency_s, 0.0, 1.0, "delay from capture to delivery, s");
    v.num("sigma_p_m", sigma_p_m, 0.0, 10.0, "position noise 1-sigma per axis, m");
    v.num("sigma_q_rad", sigma_q_rad, 0.0, 1.0, "attitude noise 1-sigma per axis, rad");
  }
};

}  // namespace swiftlet::msg
