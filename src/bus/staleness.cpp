#include "activeslam/bus/staleness.hpp"

#include <cstdio>

namespace activeslam::bus {

StalenessMonitor::StalenessMonitor(std::vector<std::string> channels, double timeout_s,
                                   std::int64_t start_utime)
    : timeout_s_(timeout_s) {
  for (const auto& c : channels) {
    last_[c] = start_utime;
    reported_stale_[c] = false;
  }
}

void StalenessMonitor::seen(const std::string& channel, std::int64_t now_utime) {
  auto it = last_.find(channel);
  if (it != last_.end() && now_utime > it->second) it->second = now_utime;
}

std::vector<std::string> StalenessMonitor::stale(std::int64_t now_utime) const {
  std::vector<std::string> out;
  for (const auto& [c, t] : last_)
    if ((now_utime - t) * 1e-6 > timeout_s_) out.push_back(c);
  return out;
}

std::vector<std::string> StalenessMonitor::transitions(std::int64_t now_utime) {
  std::vector<std::string> out;
  for (const auto& [c, t] : last_) {
    const double age_s = (now_utime - t) * 1e-6;
    const bool stale = age_s > timeout_s_;
    if (stale == reported_stale_[c]) continue;
    reported_stale_[c] = stale;
    char buf[160];
    if (stale)
      std::snprintf(buf, sizeof buf, "%s: no message for %.2f s (timeout %.2f s)", c.c_str(),
                    age_s, timeout_s_);
    else
      std::snprintf(buf, sizeof buf, "%s: receiving again", c.c_str());
    out.emplace_back(buf);
  }
  return out;
}

}  // namespace activeslam::bus
