#pragma once
// ROS message serialization: ROS 2's CDR (little-endian, the 4-byte encapsulation header
// 00 01 00 00, every primitive aligned to its size counted from after that header) and
// ROS 1's (little-endian, packed, Header with seq, strings without the NUL).

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "activeslam/interop/ros_msgs.hpp"

namespace activeslam::interop {

enum class Encoding { kCdr, kRos1 };

/// A message that does not decode: what is wrong and at which byte.
class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Bytes = std::vector<std::uint8_t>;

Bytes encode_cdr(const LaserScan& m);
Bytes encode_cdr(const Odometry& m);
Bytes encode_cdr(const PoseWithCovarianceStamped& m);
Bytes encode_cdr(const OccupancyGrid& m);
Bytes encode_cdr(const TFMessage& m);
Bytes encode_cdr(const Twist& m);
Bytes encode_cdr(const PoseStamped& m);
Bytes encode_cdr(const Image& m);

/// ROS 1 serialization, for tests and tools that write ROS 1 bags (Header seq 0).
Bytes encode_ros1(const LaserScan& m);
Bytes encode_ros1(const Odometry& m);

/// Throws DecodeError when the bytes are too few, too many, or say impossible counts.
void decode(const std::uint8_t* data, std::size_t size, Encoding e, LaserScan& out);
void decode(const std::uint8_t* data, std::size_t size, Encoding e, Odometry& out);
void decode(const std::uint8_t* data, std::size_t size, Encoding e, PoseWithCovarianceStamped& out);
void decode(const std::uint8_t* data, std::size_t size, Encoding e, OccupancyGrid& out);
void decode(const std::uint8_t* data, std::size_t size, Encoding e, TFMessage& out);
void decode(const std::uint8_t* data, std::size_t size, Encoding e, Twist& out);
void decode(const std::uint8_t* data, std::size_t size, Encoding e, PoseStamped& out);
void decode(const std::uint8_t* data, std::size_t size, Encoding e, Image& out);

}  // namespace activeslam::interop
