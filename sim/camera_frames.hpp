// SPDX-License-Identifier: Apache-2.0
// One simulated camera frame into the flight graph's frame pool: render the scene at T_WC, copy
// the image into a free buffer and publish it stamped with its capture time (the render is
// instantaneous). Shared by the sim's camera tasks (landing's down camera, the gap's fisheye).
#pragma once
#include <cstdint>

#include <Eigen/Geometry>

#include "core/frame_pool.hpp"
#include "sim/render/camera_renderer.hpp"
#include "sim/render/scene.hpp"

namespace swiftlet::sim {

// False when the detector holds every buffer: the frame is dropped (the pool counts it).
bool render_into(FramePool& frames, CameraRenderer& camera, const Scene& scene, const Eigen::Isometry3d& T_WC,
                 uint64_t frame_index, int64_t stamp_ns, uint64_t seq);

}  // namespace swiftlet::sim
