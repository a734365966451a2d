// SPDX-License-Identifier: Apache-2.0
// Owns the channels of a graph: created once at wiring, listed for the summary's counters.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/channel.hpp"

namespace swiftlet {

class ChannelSet {
 public:
  template <class T>
  Channel<T>& make(const std::string& name, size_t capacity) {
    auto ch = std::make_unique<Channel<T>>(name, capacity);
    Channel<T>& ref = *ch;
    channels_.push_back(std::move(ch));
    return ref;
  }
  std::vector<const ChannelBase*> list() const {
    std::vector<const ChannelBase*> out;
    for (const auto& c : channels_) out.push_back(c.get());
    return out;
  }

 private:
  std::vector<std::unique_ptr<ChannelBase>> channels_;
};

}  // namespace swiftlet
