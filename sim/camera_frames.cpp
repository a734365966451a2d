// SPDX-License-Identifier: Apache-2.0
#include "sim/camera_frames.hpp"

#include <cstring>

namespace swiftlet::sim {

bool render_into(FramePool& frames, CameraRenderer& camera, const Scene& scene, const Eigen::Isometry3d& T_WC,
                 uint64_t frame_index, int64_t stamp_ns, uint64_t seq) {
  uint32_t slot = 0;
  if (!frames.acquire(slot)) return false;
  const GrayImage& img = camera.render(scene, T_WC, frame_index);
  uint8_t* dst = frames.data(slot);
  for (int y = 0; y < img.height; ++y) {
    std::memcpy(dst + static_cast<size_t>(y) * static_cast<size_t>(img.width),
                img.data.data() + static_cast<size_t>(y) * static_cast<size_t>(img.stride), static_cast<size_t>(img.width));
  }
  msg::CameraFrame f;
  f.header.stamp_ns = stamp_ns;
  f.header.seq = seq;
  f.slot = slot;
  f.width = img.width;
  f.height = img.height;
  f.stride = img.width;
  frames.publish(f);
  return true;
}

}  // namespace swiftlet::sim
