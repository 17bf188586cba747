#pragma once
// Camera frames along random drives through random worlds: the depth network's training and
// test data (through the Python binding) and activeslam_depth_eval's held-out frames, made
// by one function so that both see the same distribution.

#include <cstdint>
#include <functional>

#include "activeslam/sensors/camera.hpp"

namespace activeslam::training {

struct DriveFramesParams {
  int frames = 1000;
  std::uint64_t seed = 0;  ///< world k of the run has seed + k; drives and noise from seed
  int every = 4;           ///< a frame every this many control steps
  int people_max = 2;      ///< walking people per world, 0..this
  int steps_per_world = 200;  ///< a new world after this, or on a collision
};

/// Calls sink(frame) params.frames times. Random drives: one of the paper's ten actions,
/// redrawn every 5 steps. Throws std::invalid_argument on settings that make no frames.
void drive_frames(const DriveFramesParams& params, const sensors::CameraParams& camera,
                  const std::function<void(const sensors::CameraFrame&)>& sink);

}  // namespace activeslam::training
