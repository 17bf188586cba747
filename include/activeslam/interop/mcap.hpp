#pragma once
// MCAP files (https://mcap.dev/spec): a writer of the rosbag2 profile ("ros2" profile,
// "ros2msg" schemas, "cdr" messages) in uncompressed, indexed chunks with CRCs, which
// Foxglove, RViz's rosbag2 player and `ros2 bag` open; and a reader of any MCAP file's
// schemas, channels and messages (chunks uncompressed, zstd or lz4).

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "activeslam/interop/ros_msgs.hpp"
#include "activeslam/interop/ros_serialize.hpp"

namespace activeslam::interop {

class McapWriter {
 public:
  /// Throws std::runtime_error naming `path` when it cannot be created.
  explicit McapWriter(const std::string& path, std::size_t chunk_bytes = 1 << 20);
  ~McapWriter();  ///< closes the file if close() was not called (errors then go unreported)
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// A topic of type t (one schema per type, shared by its topics). Returns its channel id.
  std::uint16_t add_channel(const std::string& topic, RosType t);
  /// One message; log_time_ns must not go back (rosbag2's readers want time order).
  void write(std::uint16_t channel, std::uint64_t log_time_ns, const Bytes& cdr);
  /// Writes the last chunk, the summary (schemas, channels, statistics, chunk indexes) and
  /// the footer. Throws std::runtime_error naming the file when writing fails.
  void close();

  std::uint64_t messages() const { return message_count_; }

  struct Topic {
    std::string name, type, offered_qos_profiles;
    std::uint64_t messages = 0;
  };
  /// What rosbag2's metadata.yaml lists: the topics in the order they were added, and the
  /// log times of the first and last message (0 when there are none).
  std::vector<Topic> topics() const;
  std::uint64_t first_time_ns() const;
  std::uint64_t last_time_ns() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t message_count_ = 0;
};

/// Writes `folder`/metadata.yaml (rosbag2 format version 5, storage "mcap") for the one file
/// `mcap_name` in it that `w` wrote and closed, so that ros2 bag play and info open the folder
/// on every ROS 2 distribution. Throws std::runtime_error naming the file when it cannot.
void write_rosbag2_metadata(const std::string& folder, const std::string& mcap_name,
                            const McapWriter& w);

struct McapSchema {
  std::uint16_t id = 0;
  std::string name, encoding;
  std::string data;
};

struct McapChannel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapMessage {
  std::uint16_t channel = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  Bytes data;
};

struct McapContents {
  std::string profile;
  std::map<std::uint16_t, McapSchema> schemas;
  std::map<std::uint16_t, McapChannel> channels;
  std::vector<McapMessage> messages;  ///< in the order of log time (stable)
};

/// Reads every record of the data section. Throws std::runtime_error naming the file and the
/// byte offset for a missing file, a bad magic, a truncated file (a record running past the
/// end, no footer), a chunk whose CRC or size is wrong, or a compression it does not know.
McapContents read_mcap(const std::string& path);

}  // namespace activeslam::interop
