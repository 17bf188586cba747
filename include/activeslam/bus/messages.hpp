#pragma once
// Checks on LCM messages, and conversions between them and the plain structs of the
// algorithm modules (which never see LCM types).

#include <array>
#include <vector>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <activeslam/camera_image_t.hpp>
#include <activeslam/episode_event_t.hpp>
#include <activeslam/goal_t.hpp>
#include <activeslam/ground_truth_t.hpp>
#include <activeslam/laser_scan_t.hpp>
#include <activeslam/occupancy_grid_t.hpp>
#include "activeslam/slam/occupancy_grid.hpp"
#include <activeslam/odometry_t.hpp>
#include <activeslam/policy_decision_t.hpp>
#include <activeslam/pose_estimate_t.hpp>
#include <activeslam/velocity_command_t.hpp>

#include "activeslam/common/pose2.hpp"
#include "activeslam/sensors/camera.hpp"
#include "activeslam/sensors/lidar.hpp"
#include "activeslam/sensors/odometry.hpp"
#include "activeslam/sim/simulator.hpp"

namespace activeslam::bus {

/// The wire layout of a message type, as lcm-gen encodes it after the 8-byte type hash.
/// A receiver walks it before decoding, because the generated decode() trusts array counts
/// and string lengths: it allocates the array before checking that the bytes are there, and
/// a corrupt string length overflows. Each field is one of:
///   kFixed  `bytes` of scalars;
///   kCount  an int32 array count, stored in slot `slot`;
///   kArray  count[slot] elements of `bytes` each (fixed-size elements only);
///   kString an int32 length (including the NUL) and the characters.
struct WireField {
  enum Kind { kFixed, kCount, kArray, kString } kind;
  int bytes = 0;
  int slot = 0;
};
using WireLayout = std::vector<WireField>;

template <class T>
const WireLayout& wire_layout();

/// Empty when `size` bytes can hold a T with the counts and lengths they claim, else why not.
std::string check_wire(const WireLayout& layout, const void* data, std::size_t size);

template <class T>
std::string check_wire(const void* data, std::size_t size) {
  return check_wire(wire_layout<T>(), data, size);
}

/// Empty when the message is usable, else what is wrong: non-finite numbers where a number
/// is required, counts that disagree with array lengths, values out of their domain.
std::string check_message(const activeslam::laser_scan_t& m);
std::string check_message(const activeslam::odometry_t& m);
std::string check_message(const activeslam::velocity_command_t& m);
std::string check_message(const activeslam::pose_estimate_t& m);
std::string check_message(const activeslam::occupancy_grid_t& m);
std::string check_message(const activeslam::goal_t& m);
std::string check_message(const activeslam::ground_truth_t& m);
std::string check_message(const activeslam::policy_decision_t& m);
std::string check_message(const activeslam::episode_event_t& m);
std::string check_message(const activeslam::camera_image_t& m);

/// Decodes `size` bytes into `msg` the way every receiver must: the wire layout walked
/// first, a fresh message (lcm-gen's decode leaves a variable-length array alone when its
/// count is 0, so a reused one would keep the previous elements), then check_message.
/// Empty when `msg` is usable, else why not.
template <class T>
std::string decode_checked(const void* data, std::size_t size, T& msg) {
  std::string why = check_wire<T>(data, size);
  if (!why.empty()) return why;
  msg = T{};
  try {
    if (msg.decode(data, 0, static_cast<int>(size)) < 0)
      return "cannot decode as " + std::string(T::getTypeName()) +
             " (truncated, corrupt or another type)";
  } catch (const std::exception& e) {  // e.g. a corrupt string length
    return "cannot decode as " + std::string(T::getTypeName()) + ": " + e.what();
  }
  return check_message(msg);
}

// Conversions. utime is in µs throughout.
activeslam::laser_scan_t to_lcm(const sensors::LaserScan& s, double scan_time_s,
                                const std::string& frame_id = "laser");
sensors::LaserScan from_lcm(const activeslam::laser_scan_t& m);

/// The frame's RGB with the camera's intrinsics and mount (depth stays in the simulator).
activeslam::camera_image_t to_lcm(const sensors::CameraFrame& f, const sensors::Camera& camera);
/// The RGB frame (depth empty) of a checked message.
sensors::CameraFrame from_lcm(const activeslam::camera_image_t& m);
/// The camera a checked message says it came from: size, focal length, mount; the rest
/// (obstacle heights, noise) as CameraParams' defaults.
sensors::CameraParams camera_params_of(const activeslam::camera_image_t& m);

activeslam::odometry_t to_lcm(const sensors::OdometryReading& o);
sensors::OdometryReading from_lcm(const activeslam::odometry_t& m);

activeslam::ground_truth_t to_lcm(const sim::GroundTruth& gt);

activeslam::occupancy_grid_t to_lcm(const slam::OccupancyGrid& g, std::int64_t utime);
slam::OccupancyGrid from_lcm(const activeslam::occupancy_grid_t& m);

activeslam::pose_estimate_t make_pose(std::int64_t utime, const Pose2& X_MR,
                                      const std::array<double, 9>& covariance,
                                      int num_particles, double effective_sample_size);
inline Pose2 pose_of(const activeslam::pose_estimate_t& m) { return {m.x_m, m.y_m, m.yaw_rad}; }

}  // namespace activeslam::bus
