#include "activeslam/bus/log.hpp"

#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <sys/stat.h>

namespace activeslam::bus {

LogWriter::LogWriter(Bus& bus, const std::string& path, std::function<std::int64_t()> clock)
    : path_(path), clock_(std::move(clock)) {
  log_ = std::make_unique<lcm::LogFile>(path, "w");
  if (!log_->good()) throw std::runtime_error("cannot create the LCM log " + path);
  bus.subscribe_raw(".*", [this](const RawMessage& m) {
    lcm::LogEvent ev;
    ev.eventnum = static_cast<int64_t>(events_);
    ev.timestamp = clock_ ? clock_() : m.recv_utime;
    ev.channel = m.channel;
    ev.datalen = static_cast<int32_t>(m.size);
    ev.data = const_cast<void*>(m.data);
    if (log_->writeEvent(&ev) != 0) throw std::runtime_error("cannot write to " + path_);
    std::fflush(log_->getFilePtr());
    ++events_;
  });
}

LogWriter::~LogWriter() = default;

LogContents read_log(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) throw std::runtime_error("cannot open the LCM log " + path);
  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error("cannot open the LCM log " + path);
  LogContents out;
  long good_end = 0;  // where the last complete event ended
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    LoggedEvent e;
    e.timestamp_utime = ev->timestamp;
    e.channel = ev->channel;
    const auto* d = static_cast<const unsigned char*>(ev->data);
    e.data.assign(d, d + ev->datalen);
    out.events.push_back(std::move(e));
    good_end = std::ftell(log.getFilePtr());
  }
  const long pos = good_end;
  if (pos < st.st_size)
    out.error = path + ": corrupt or truncated after event " + std::to_string(out.events.size()) +
                " (byte " + std::to_string(pos) + " of " + std::to_string(st.st_size) + ")";
  return out;
}

}  // namespace activeslam::bus
