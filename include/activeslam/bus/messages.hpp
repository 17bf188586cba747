#pragma once
// Checks on LCM messages, and conversions between them and the plain structs of the
// algorithm modules (which never see LCM types).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include <activeslam/episode_event_t.hpp>
#include <activeslam/goal_t.hpp>
#include <activeslam/ground_truth_t.hpp>
#include <activeslam/laser_scan_t.hpp>
#include <activeslam/occupancy_grid_t.hpp>
#include <activeslam/odometry_t.hpp>
#include <activeslam/policy_decision_t.hpp>
#include <activeslam/pose_estimate_t.hpp>
#include <activeslam/velocity_command_t.hpp>

#include "activeslam/common/pose2.hpp"
#include "activeslam/sensors/lidar.hpp"
#include "activeslam/sensors/odometry.hpp"
#include "activeslam/sim/simulator.hpp"

namespace activeslam::bus {

/// Where an array count sits in an encoded message (after the 8-byte type hash), and the
/// fewest bytes one element can take. Every count comes before any string or array, so its
/// offset is fixed; a receiver bounds counts by the buffer size before decoding, because the
/// generated decode() allocates the array before it checks that the bytes are there.
struct CountField {
  int offset;
  int min_element_bytes;
};

template <class T>
struct MessageTraits {
  static constexpr std::array<CountField, 0> counts{};
};
template <>
struct MessageTraits<activeslam::laser_scan_t> {
  static constexpr std::array<CountField, 1> counts{{{16, 4}}};
};
template <>
struct MessageTraits<activeslam::occupancy_grid_t> {
  static constexpr std::array<CountField, 3> counts{{{16, 0}, {20, 0}, {24, 1}}};
};
template <>
struct MessageTraits<activeslam::ground_truth_t> {
  static constexpr std::array<CountField, 1> counts{{{16, 29}}};
};
template <>
struct MessageTraits<activeslam::policy_decision_t> {
  static constexpr std::array<CountField, 1> counts{{{16, 4}}};
};

/// Empty when every count can be satisfied by `size` bytes, else why not.
template <class T>
std::string check_counts(const void* data, std::size_t size) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (const CountField& f : MessageTraits<T>::counts) {
    if (size < static_cast<std::size_t>(f.offset) + 4) return "truncated before its counts";
    const std::int32_t c = static_cast<std::int32_t>(
        (std::uint32_t{b[f.offset]} << 24) | (std::uint32_t{b[f.offset + 1]} << 16) |
        (std::uint32_t{b[f.offset + 2]} << 8) | std::uint32_t{b[f.offset + 3]});
    if (c < 0) return "negative array count " + std::to_string(c);
    if (static_cast<std::uint64_t>(c) * f.min_element_bytes > size)
      return "array count " + std::to_string(c) + " needs more than the " + std::to_string(size) +
             " bytes received";
  }
  return "";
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

// Conversions. utime is in µs throughout.
activeslam::laser_scan_t to_lcm(const sensors::LaserScan& s, double scan_time_s,
                                const std::string& frame_id = "laser");
sensors::LaserScan from_lcm(const activeslam::laser_scan_t& m);

activeslam::odometry_t to_lcm(const sensors::OdometryReading& o);
sensors::OdometryReading from_lcm(const activeslam::odometry_t& m);

activeslam::ground_truth_t to_lcm(const sim::GroundTruth& gt);

activeslam::pose_estimate_t make_pose(std::int64_t utime, const Pose2& X_MR,
                                      const std::array<double, 9>& covariance,
                                      int num_particles, double effective_sample_size);
inline Pose2 pose_of(const activeslam::pose_estimate_t& m) { return {m.x_m, m.y_m, m.yaw_rad}; }

}  // namespace activeslam::bus
