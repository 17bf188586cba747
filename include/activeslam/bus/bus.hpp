#pragma once
// The message bus: typed publish/subscribe over real LCM (lcm::LCM). Every received message
// is bounded, decoded and checked before a handler sees it; what fails is dropped, counted
// per channel and reported with a warning naming the channel - never a crash.
//
// In one process, use kInProcessUrl ("memq://"): messages queue inside this one lcm::LCM
// and handle_pending() delivers them in publish order, so components sharing a Bus run in
// lock-step and deterministically. Across processes, use a udpm:// URL.

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "activeslam/bus/messages.hpp"

namespace activeslam::bus {

constexpr const char* kInProcessUrl = "memq://";

/// LCM's own default: $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0 (ttl=0: packets
/// never leave this host).
std::string default_lcm_url();

struct ChannelStats {
  std::uint64_t received = 0;  ///< messages that reached the bus, good or bad
  std::uint64_t dropped = 0;   ///< of those, rejected before any handler saw them
  std::uint64_t handler_errors = 0;  ///< handlers that threw
  std::string last_error;
};

/// A raw message as LCM delivered it.
struct RawMessage {
  std::string channel;
  const void* data = nullptr;
  std::size_t size = 0;
  std::int64_t recv_utime = 0;  ///< µs, wall clock of reception (LCM's)
};

class Bus {
 public:
  /// Throws std::runtime_error when LCM cannot start on `url`.
  explicit Bus(const std::string& url);
  ~Bus();
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  const std::string& url() const { return url_; }

  /// Publishes a message. A message that fails check_message() is a bug of the publisher:
  /// throws std::invalid_argument naming the channel instead of sending it.
  template <class T>
  void publish(const std::string& channel, const T& msg) {
    if (std::string why = check_message(msg); !why.empty())
      throw std::invalid_argument("refusing to publish a bad " + std::string(T::getTypeName()) +
                                  " on " + channel + ": " + why);
    const int size = msg.getEncodedSize();
    buffer_.resize(static_cast<std::size_t>(size));
    if (msg.encode(buffer_.data(), 0, size) != size)
      throw std::logic_error("encoding " + std::string(T::getTypeName()) + " failed");
    publish_raw(channel, buffer_.data(), buffer_.size());
  }

  /// Publishes bytes as they are (replay, tests).
  void publish_raw(const std::string& channel, const void* data, std::size_t size);

  /// Calls fn with every valid T on `channel` (an LCM regular expression).
  template <class T>
  void subscribe(const std::string& channel, std::function<void(const T&)> fn) {
    auto h = std::make_unique<Typed<T>>(this, std::move(fn));
    lcm_->subscribe(channel, &Typed<T>::on_message, h.get());
    handlers_.push_back(std::move(h));
  }

  /// Calls fn with every message on channels matching `channel_regex`, undecoded.
  void subscribe_raw(const std::string& channel_regex, std::function<void(const RawMessage&)> fn);

  /// Delivers every message queued now (and those its handlers publish), without waiting.
  /// Returns how many were delivered.
  int handle_pending();

  /// Waits up to timeout_ms for one message and delivers it. Returns 1 if one was handled,
  /// 0 on timeout. Throws std::runtime_error if LCM fails.
  int handle(int timeout_ms);

  const std::map<std::string, ChannelStats>& stats() const { return stats_; }
  std::uint64_t total_dropped() const;
  std::uint64_t total_handler_errors() const;

  /// Where warnings go (default: stderr). Each channel's first 5 warnings are passed on,
  /// then every 1000th, so a flood of garbage cannot flood the log.
  void set_warning_sink(std::function<void(const std::string&)> sink) { warn_ = std::move(sink); }

 private:
  struct HandlerBase {
    virtual ~HandlerBase() = default;
  };

  template <class T>
  struct Typed : HandlerBase {
    Typed(Bus* b, std::function<void(const T&)> f) : bus(b), fn(std::move(f)) {}
    Bus* bus;
    std::function<void(const T&)> fn;
    T msg;
    void on_message(const lcm::ReceiveBuffer* rb, const std::string& channel) {
      ChannelStats& st = bus->stats_[channel];
      ++st.received;
      const std::string why = decode_checked(rb->data, rb->data_size, msg);
      if (!why.empty()) {
        bus->drop(channel, st, why);
        return;
      }
      bus->call(channel, st, [&] { fn(msg); });
    }
  };

  struct Raw : HandlerBase {
    Raw(Bus* b, std::function<void(const RawMessage&)> f) : bus(b), fn(std::move(f)) {}
    Bus* bus;
    std::function<void(const RawMessage&)> fn;
    void on_message(const lcm::ReceiveBuffer* rb, const std::string& channel);
  };

  void drop(const std::string& channel, ChannelStats& st, const std::string& why);
  void call(const std::string& channel, ChannelStats& st, const std::function<void()>& f);
  void warn(std::uint64_t nth, const std::string& text);

  std::string url_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::list<std::unique_ptr<HandlerBase>> handlers_;
  std::map<std::string, ChannelStats> stats_;
  std::map<std::string, std::uint64_t> warnings_;
  std::function<void(const std::string&)> warn_;
  std::vector<unsigned char> buffer_;
};

}  // namespace activeslam::bus
