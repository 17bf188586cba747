#include "activeslam/drivers/rplidar_protocol.hpp"

#include <cstdio>

namespace activeslam::drivers::rplidar {

std::vector<std::uint8_t> encode_request(std::uint8_t cmd) { return {kSync, cmd}; }

std::vector<std::uint8_t> encode_request(std::uint8_t cmd, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> r;
  r.reserve(payload.size() + 4);
  r.push_back(kSync);
  r.push_back(cmd);
  r.push_back(static_cast<std::uint8_t>(payload.size()));
  r.insert(r.end(), payload.begin(), payload.end());
  std::uint8_t cs = 0;
  for (std::uint8_t b : r) cs ^= b;
  r.push_back(cs);
  return r;
}

std::vector<std::uint8_t> encode_set_motor_pwm(std::uint16_t pwm) {
  return encode_request(kCmdSetMotorPwm, {static_cast<std::uint8_t>(pwm & 0xFF), static_cast<std::uint8_t>(pwm >> 8)});
}

std::string DeviceInfo::serial_hex() const {
  std::string s;
  char b[3];
  for (std::uint8_t c : serial) {
    std::snprintf(b, sizeof b, "%02X", c);
    s += b;
  }
  return s;
}

std::optional<Node> decode_node(const std::uint8_t* b) {
  const bool s = b[0] & 0x01, not_s = b[0] & 0x02;
  if (s == not_s) return std::nullopt;  // S and its inverse must differ
  if (!(b[1] & 0x01)) return std::nullopt;  // the check bit C is always 1
  Node n;
  n.start = s;
  n.quality = static_cast<std::uint8_t>(b[0] >> 2);
  n.angle_q6 = static_cast<std::uint16_t>((b[1] >> 1) | (b[2] << 7));
  n.distance_q2 = static_cast<std::uint16_t>(b[3] | (b[4] << 8));
  return n;
}

std::array<std::uint8_t, 5> encode_node(const Node& n) {
  return {static_cast<std::uint8_t>((n.quality << 2) | (n.start ? 0x01 : 0x02)),
          static_cast<std::uint8_t>(((n.angle_q6 & 0x7F) << 1) | 0x01),
          static_cast<std::uint8_t>(n.angle_q6 >> 7), static_cast<std::uint8_t>(n.distance_q2 & 0xFF),
          static_cast<std::uint8_t>(n.distance_q2 >> 8)};
}

namespace {
bool known_descriptor(const std::uint8_t* p) {
  static const std::uint8_t kScanD[5] = {0x05, 0x00, 0x00, 0x40, kTypeScan};
  static const std::uint8_t kInfoD[5] = {0x14, 0x00, 0x00, 0x00, kTypeInfo};
  static const std::uint8_t kHealthD[5] = {0x03, 0x00, 0x00, 0x00, kTypeHealth};
  for (const std::uint8_t* d : {kScanD, kInfoD, kHealthD}) {
    bool same = true;
    for (int k = 0; k < 5; ++k) same = same && p[2 + k] == d[k];
    if (same) return true;
  }
  return false;
}
}  // namespace

void ResponseParser::reset() {
  buf_.clear();
  state_ = State::kIdle;
}

void ResponseParser::feed(const std::uint8_t* data, std::size_t size, std::vector<Response>& out) {
  buf_.insert(buf_.end(), data, data + size);
  std::size_t i = 0;
  const std::size_t n = buf_.size();
  while (i < n) {
    const std::uint8_t* p = buf_.data() + i;
    const std::size_t left = n - i;
    if (state_ == State::kAnswer) {
      if (left < current_.length) break;
      Response r;
      if (current_.type == kTypeInfo && current_.length == 20) {
        r.kind = Response::Kind::kInfo;
        r.info.model = p[0];
        r.info.firmware_minor = p[1];
        r.info.firmware_major = p[2];
        r.info.hardware = p[3];
        for (int k = 0; k < 16; ++k) r.info.serial[k] = p[4 + k];
        ++stats_.answers;
        out.push_back(r);
      } else if (current_.type == kTypeHealth && current_.length == 3) {
        r.kind = Response::Kind::kHealth;
        r.health.status = static_cast<HealthStatus>(p[0] <= 2 ? p[0] : 2);
        r.health.error_code = static_cast<std::uint16_t>(p[1] | (p[2] << 8));
        ++stats_.answers;
        out.push_back(r);
      }
      i += current_.length;
      state_ = State::kIdle;
      continue;
    }
    // A descriptor can come at any time: the answer to a new request. Inside a scan stream
    // only the three known ones count, so a node's bytes that happen to read 0xA5 0x5A after
    // a lost byte cannot switch the parser out of the stream.
    if (p[0] == kSync && (left < 2 || p[1] == kSync2)) {
      if (left < 7) break;
      if (state_ == State::kScan && !known_descriptor(p)) {
        ++stats_.bad_nodes;
        ++stats_.skipped_bytes;
        ++i;
        continue;
      }
      Descriptor d;
      const std::uint32_t w = static_cast<std::uint32_t>(p[2] | (p[3] << 8) | (p[4] << 16)) |
                              (static_cast<std::uint32_t>(p[5]) << 24);
      d.length = w & 0x3FFFFFFF;
      d.mode = static_cast<std::uint8_t>(w >> 30);
      d.type = p[6];
      ++stats_.descriptors;
      i += 7;
      current_ = d;
      if (d.type == kTypeScan && d.mode == 1 && d.length == 5) {
        state_ = State::kScan;
      } else if (d.mode == 0 && d.length <= 1024) {
        state_ = State::kAnswer;
        if (d.type != kTypeInfo && d.type != kTypeHealth) {
          Response r;
          r.kind = Response::Kind::kOtherDescriptor;
          r.descriptor = d;
          out.push_back(r);
        }
      } else {
        Response r;
        r.kind = Response::Kind::kOtherDescriptor;
        r.descriptor = d;
        out.push_back(r);
        state_ = State::kIdle;
      }
      continue;
    }
    if (state_ == State::kScan) {
      if (left < 5) break;
      // A node cut short (by STOP, or a new SCAN) before a descriptor: the descriptor wins.
      std::size_t cut = 0;
      bool wait = false;
      for (std::size_t j = 1; j < 5 && !cut && !wait; ++j) {
        if (p[j] != kSync) continue;
        if (left < j + 7) wait = true;
        else if (p[j + 1] == kSync2 && known_descriptor(p + j)) cut = j;
      }
      if (wait) break;
      if (cut) {
        stats_.skipped_bytes += cut;
        i += cut;
        continue;
      }
      if (auto node = decode_node(p)) {
        Response r;
        r.kind = Response::Kind::kNode;
        r.node = *node;
        ++stats_.nodes;
        out.push_back(r);
        i += 5;
      } else {
        ++stats_.bad_nodes;
        ++stats_.skipped_bytes;
        ++i;
      }
      continue;
    }
    ++stats_.skipped_bytes;  // idle: nothing was asked for
    ++i;
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(i));
}

}  // namespace activeslam::drivers::rplidar
