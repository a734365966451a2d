// SPDX-License-Identifier: Apache-2.0
// Sim-backed implementations of the driver interfaces: thin views on the SPSC channels between
// the plant task and the flight graph, so the executive cannot tell sim from hardware.
#pragma once
#include "core/channel.hpp"
#include "drivers/interfaces.hpp"

namespace swiftlet::sim {

template <class Msg, class Interface>
class ChannelSource final : public Interface {
 public:
  explicit ChannelSource(Channel<Msg>& ch) : ch_(ch) {}
  bool read(Msg& out) override { return ch_.pop(out); }

 private:
  Channel<Msg>& ch_;
};

template <class Msg, class Interface>
class ChannelSink final : public Interface {
 public:
  explicit ChannelSink(Channel<Msg>& ch) : ch_(ch) {}
  void write(const Msg& m) override { ch_.push(m); }

 private:
  Channel<Msg>& ch_;
};

using SimImuSource = ChannelSource<msg::ImuSample, drivers::ImuSource>;
using SimPoseSource = ChannelSource<msg::PoseMeasurement, drivers::PoseSource>;
using SimRangeSource = ChannelSource<msg::RangeSample, drivers::RangeSource>;
using SimMotorSink = ChannelSink<msg::MotorCommand, drivers::MotorSink>;
using SimServoSink = ChannelSink<msg::ArmCommand, drivers::ServoSink>;

}  // namespace swiftlet::sim
