#pragma once
// Recorded ROS data, whatever its container: a ROS 1 bag (format 2.0; chunks uncompressed,
// bz2 or lz4), an MCAP file, or a rosbag2 folder (metadata.yaml beside .mcap or .db3 files).

#include <cstdint>
#include <string>
#include <vector>

#include "activeslam/interop/ros_serialize.hpp"

namespace activeslam::interop {

struct BagTopic {
  std::string name;      ///< "/scan"
  std::string type;      ///< as the file spells it: "sensor_msgs/LaserScan" or "sensor_msgs/msg/LaserScan"
  Encoding encoding = Encoding::kCdr;
  std::string encoding_name;  ///< "cdr", "ros1", or what else the file said (then unusable)
  std::size_t messages = 0;
};

struct BagMessage {
  std::size_t topic = 0;          ///< index into Bag::topics
  std::int64_t log_time_ns = 0;   ///< when it was recorded
  Bytes data;                     ///< serialized in its topic's encoding
};

struct Bag {
  std::string path;
  std::string format;  ///< "rosbag1", "mcap" or "rosbag2-sqlite3"
  std::vector<BagTopic> topics;
  std::vector<BagMessage> messages;  ///< in the order of log time (stable)
  /// The topic of that name, or nullptr.
  const BagTopic* find(const std::string& name) const;
};

/// Reads the whole bag. Throws std::runtime_error naming the file (and the byte offset where
/// it applies) when it is missing, is none of the formats, is truncated or corrupt, or uses a
/// compression that is not supported.
Bag read_bag(const std::string& path);

/// Reads a ROS 1 bag file (format 2.0).
Bag read_ros1_bag(const std::string& path);

/// Decodes message i of `bag` as T, which must be of type `t`. Throws std::runtime_error
/// naming the file, the topic and the message's index and time when it does not decode.
template <class T>
T decode_message(const Bag& bag, const BagMessage& m, std::size_t index_on_topic) {
  const BagTopic& topic = bag.topics[m.topic];
  T out;
  try {
    decode(m.data.data(), m.data.size(), topic.encoding, out);
  } catch (const DecodeError& e) {
    throw std::runtime_error(bag.path + ": " + topic.name + " message " +
                             std::to_string(index_on_topic) + " (log time " +
                             std::to_string(m.log_time_ns * 1e-9) + " s) does not decode as " +
                             topic.type + ": " + e.what());
  }
  return out;
}

}  // namespace activeslam::interop
