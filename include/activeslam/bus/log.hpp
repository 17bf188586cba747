#pragma once
// LCM event logs: the standard format that lcm-logger writes and lcm-logplayer replays.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "activeslam/bus/bus.hpp"

namespace lcm {
class LogFile;
}

namespace activeslam::bus {

/// Records every message on a bus to an event log. Each event is stamped by `clock_utime`
/// (µs); pass the simulated clock for in-process runs, so that the same seed writes the same
/// log and lcm-logplayer paces it at simulated speed. Events are flushed as they are written,
/// so a crash loses at most the event being written.
class LogWriter {
 public:
  /// Throws std::runtime_error naming `path` when it cannot be created.
  LogWriter(Bus& bus, const std::string& path, std::function<std::int64_t()> clock_utime);
  ~LogWriter();
  std::uint64_t events() const { return events_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<lcm::LogFile> log_;
  std::function<std::int64_t()> clock_;
  std::uint64_t events_ = 0;
};

struct LoggedEvent {
  std::int64_t timestamp_utime = 0;
  std::string channel;
  std::vector<unsigned char> data;
};

struct LogContents {
  std::vector<LoggedEvent> events;
  /// Empty for a log read to its end; otherwise why reading stopped early (a corrupt or
  /// truncated tail), with the byte offset. The events before it are kept.
  std::string error;
};

/// Reads a whole event log. Throws std::runtime_error naming `path` when it cannot be opened.
LogContents read_log(const std::string& path);

}  // namespace activeslam::bus
