#pragma once
// Notices inputs that stopped arriving: a channel is stale when nothing valid arrived on
// it for longer than the timeout (or, before its first message, since the monitor started).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace activeslam::bus {

class StalenessMonitor {
 public:
  /// `channels` are the inputs to watch; times are µs on any one clock.
  StalenessMonitor(std::vector<std::string> channels, double timeout_s, std::int64_t start_utime);

  void seen(const std::string& channel, std::int64_t now_utime);

  /// The watched channels that are stale now.
  std::vector<std::string> stale(std::int64_t now_utime) const;
  bool any_stale(std::int64_t now_utime) const { return !stale(now_utime).empty(); }

  /// Changes since the last call, as lines to log: "SCAN: no message for 0.61 s (timeout
  /// 0.5 s)" when a channel goes stale, "SCAN: receiving again" when it comes back.
  std::vector<std::string> transitions(std::int64_t now_utime);

  double timeout_s() const { return timeout_s_; }

 private:
  double timeout_s_;
  std::map<std::string, std::int64_t> last_;
  std::map<std::string, bool> reported_stale_;
};

}  // namespace activeslam::bus
