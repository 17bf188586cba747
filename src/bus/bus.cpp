#include "activeslam/bus/bus.hpp"

#include <cerrno>
#include <cstdlib>
#include <iostream>

namespace activeslam::bus {

std::string default_lcm_url() {
  const char* env = std::getenv("LCM_DEFAULT_URL");
  return env && *env ? env : "udpm://239.255.76.67:7667?ttl=0";
}

Bus::Bus(const std::string& url) : url_(url) {
  lcm_ = std::make_unique<lcm::LCM>(url);
  if (!lcm_->good()) throw std::runtime_error("cannot start LCM on '" + url + "'");
  warn_ = [](const std::string& s) { std::cerr << s << '\n'; };
}

Bus::~Bus() = default;

void Bus::publish_raw(const std::string& channel, const void* data, std::size_t size) {
  if (lcm_->publish(channel, data, static_cast<unsigned int>(size)) != 0)
    throw std::runtime_error("LCM could not publish on " + channel + " (" + url_ + ")");
}

void Bus::subscribe_raw(const std::string& channel_regex,
                        std::function<void(const RawMessage&)> fn) {
  auto h = std::make_unique<Raw>(this, std::move(fn));
  lcm_->subscribe(channel_regex, &Raw::on_message, h.get());
  handlers_.push_back(std::move(h));
}

void Bus::Raw::on_message(const lcm::ReceiveBuffer* rb, const std::string& channel) {
  ChannelStats& st = bus->stats_[channel];
  bus->call(channel, st, [&] {
    fn(RawMessage{channel, rb->data, rb->data_size, rb->recv_utime});
  });
}

int Bus::handle_pending() {
  int n = 0;
  while (handle(0) > 0) ++n;
  return n;
}

int Bus::handle(int timeout_ms) {
  errno = 0;
  const int r = lcm_->handleTimeout(timeout_ms);
  // A signal (SIGINT, SIGTERM: the caller's cue to shut down) interrupts the wait: nothing
  // was handled, nothing failed.
  if (r < 0 && errno == EINTR) return 0;
  if (r < 0) throw std::runtime_error("LCM failed while handling messages (" + url_ + ")");
  return r > 0 ? 1 : 0;
}

std::uint64_t Bus::total_dropped() const {
  std::uint64_t n = 0;
  for (const auto& [ch, st] : stats_) n += st.dropped;
  return n;
}

std::uint64_t Bus::total_handler_errors() const {
  std::uint64_t n = 0;
  for (const auto& [ch, st] : stats_) n += st.handler_errors;
  return n;
}

void Bus::drop(const std::string& channel, ChannelStats& st, const std::string& why) {
  ++st.dropped;
  st.last_error = why;
  warn(st.dropped + st.handler_errors,
       "warning: dropped a message on " + channel + ": " + why + " (" +
           std::to_string(st.dropped) + " dropped on " + channel + " so far)");
}

void Bus::call(const std::string& channel, ChannelStats& st, const std::function<void()>& f) {
  // An exception must not unwind through LCM's C dispatch code.
  try {
    f();
  } catch (const std::exception& e) {
    ++st.handler_errors;
    st.last_error = e.what();
    warn(st.dropped + st.handler_errors,
         "warning: the handler of a message on " + channel + " failed: " + e.what());
  }
}

void Bus::warn(std::uint64_t nth, const std::string& text) {
  if (nth <= 5 || nth % 1000 == 0) warn_(text);
}

}  // namespace activeslam::bus
