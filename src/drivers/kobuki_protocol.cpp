#include "activeslam/drivers/kobuki_protocol.hpp"

#include <algorithm>
#include <cmath>

namespace activeslam::drivers::kobuki {
namespace {

std::uint16_t u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::int16_t s16(const std::uint8_t* p) { return static_cast<std::int16_t>(u16(p)); }

std::int16_t saturate16(double x) {
  if (!std::isfinite(x)) return 0;
  return static_cast<std::int16_t>(std::clamp(std::lround(x), -32768L, 32767L));
}

}  // namespace

std::uint8_t checksum(const std::uint8_t* length_and_payload, std::size_t size) {
  std::uint8_t cs = 0;
  for (std::size_t i = 0; i < size; ++i) cs ^= length_and_payload[i];
  return cs;
}

void FeedbackParser::feed(const std::uint8_t* data, std::size_t size, std::vector<Feedback>& out) {
  buf_.insert(buf_.end(), data, data + size);
  std::size_t i = 0;  // start of what is not consumed
  while (i < buf_.size()) {
    if (buf_[i] != kHeader0) {
      ++i;
      ++stats_.skipped_bytes;
      continue;
    }
    if (i + 1 >= buf_.size()) break;
    if (buf_[i + 1] != kHeader1) {
      ++i;
      ++stats_.skipped_bytes;
      continue;
    }
    if (i + 2 >= buf_.size()) break;
    const std::size_t len = buf_[i + 2];
    const std::size_t total = 3 + len + 1;
    if (i + total > buf_.size()) break;  // wait for the rest
    const std::uint8_t* p = buf_.data() + i;
    if (checksum(p + 2, len + 1) != p[3 + len]) {
      ++stats_.bad_checksum;
      // The packet may be a truncated one followed by a good one: look for a header from
      // the byte after this one's first.
      ++i;
      ++stats_.skipped_bytes;
      continue;
    }
    Feedback fb;
    if (decode(p + 3, len, fb)) {
      ++stats_.packets;
      out.push_back(fb);
    } else {
      ++stats_.bad_payload;
    }
    i += total;
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(i));
}

bool FeedbackParser::decode(const std::uint8_t* p, std::size_t len, Feedback& fb) {
  std::size_t i = 0;
  while (i < len) {
    if (i + 2 > len) return false;
    const std::uint8_t id = p[i], sz = p[i + 1];
    const std::uint8_t* d = p + i + 2;
    if (i + 2 + sz > len) return false;
    if (id == kBasicSensorDataId) {
      if (sz != kBasicSensorDataSize) return false;
      BasicSensorData b;
      b.timestamp_ms = u16(d);
      b.bumper = d[2];
      b.wheel_drop = d[3];
      b.cliff = d[4];
      b.left_encoder = u16(d + 5);
      b.right_encoder = u16(d + 7);
      b.left_pwm = static_cast<std::int8_t>(d[9]);
      b.right_pwm = static_cast<std::int8_t>(d[10]);
      b.buttons = d[11];
      b.charger = d[12];
      b.battery_decivolt = d[13];
      b.overcurrent = d[14];
      fb.basic = b;
    } else if (id == kInertialSensorDataId) {
      if (sz != kInertialSensorDataSize) return false;
      InertialSensorData s;
      s.angle_centideg = s16(d);
      s.angle_rate_centidegps = s16(d + 2);
      fb.inertial = s;
    } else {
      ++stats_.unknown_subpayloads;
    }
    i += 2 + sz;
  }
  return true;
}

BaseControl to_base_control(double v_mps, double omega_radps, double wheel_base_m) {
  // The conversion of Yujin's kobuki_driver (DiffDrive::velocityCommands), in mm.
  constexpr double kEps = 1e-4;
  const double b_mm = 1000.0 * wheel_base_m;
  BaseControl c;
  if (!std::isfinite(v_mps) || !std::isfinite(omega_radps)) return c;
  if (std::abs(omega_radps) < kEps) {
    c.speed_mmps = saturate16(1000.0 * v_mps);
    return c;
  }
  const double radius_mm = 1000.0 * v_mps / omega_radps;
  if (std::abs(v_mps) < kEps || std::abs(radius_mm) < 1.5) {  // rounds to 1 or less: the field would read spin/stop
    c.radius_mm = 1;
    c.speed_mmps = saturate16(b_mm * omega_radps / 2.0);
    return c;
  }
  if (std::abs(radius_mm) > 32767.0) {  // too wide a circle for the field: straight
    c.speed_mmps = saturate16(1000.0 * v_mps);
    return c;
  }
  const double speed = radius_mm > 0 ? (radius_mm + b_mm / 2.0) * omega_radps
                                     : (radius_mm - b_mm / 2.0) * omega_radps;
  c.radius_mm = saturate16(radius_mm);
  c.speed_mmps = saturate16(speed);
  return c;
}

std::vector<std::uint8_t> encode_base_control(const BaseControl& c) {
  const auto sp = static_cast<std::uint16_t>(c.speed_mmps);
  const auto r = static_cast<std::uint16_t>(c.radius_mm);
  std::vector<std::uint8_t> p{kHeader0, kHeader1, 2 + kBaseControlSize, kBaseControlId, kBaseControlSize,
                              static_cast<std::uint8_t>(sp & 0xFF), static_cast<std::uint8_t>(sp >> 8),
                              static_cast<std::uint8_t>(r & 0xFF), static_cast<std::uint8_t>(r >> 8)};
  p.push_back(checksum(p.data() + 2, p.size() - 2));
  return p;
}

}  // namespace activeslam::drivers::kobuki
