#pragma once
// The devices' side of the two serial protocols, written from the specifications for the
// tests and the emulator (never from the drivers' code): Kobuki feedback packets and base
// control decoding, RPLIDAR descriptors, answers and measurement nodes.

#include <cmath>
#include <cstdint>
#include <vector>

namespace activeslam::testing::wire {

using Bytes = std::vector<std::uint8_t>;

inline void put16(Bytes& b, int v) {
  b.push_back(static_cast<std::uint8_t>(v & 0xFF));
  b.push_back(static_cast<std::uint8_t>((v >> 8) & 0xFF));
}

// --- Kobuki ------------------------------------------------------------------------------
struct KobukiState {
  std::uint16_t timestamp_ms = 0;
  std::uint8_t bumper = 0, wheel_drop = 0, cliff = 0;
  std::uint16_t left_ticks = 0, right_ticks = 0;
  std::uint8_t battery_decivolt = 160;
  std::int16_t angle_centideg = 0, angle_rate_centidegps = 0;
};

// 0xAA 0x55, length, sub-payloads 1 (basic sensor data, 15 bytes) and 4 (inertial, 7),
// XOR of length and payload.
inline Bytes kobuki_feedback(const KobukiState& s, bool with_inertial = true) {
  Bytes p{1, 15};
  put16(p, s.timestamp_ms);
  p.push_back(s.bumper);
  p.push_back(s.wheel_drop);
  p.push_back(s.cliff);
  put16(p, s.left_ticks);
  put16(p, s.right_ticks);
  p.push_back(0);  // left PWM
  p.push_back(0);  // right PWM
  p.push_back(0);  // buttons
  p.push_back(0);  // charger
  p.push_back(s.battery_decivolt);
  p.push_back(0);  // overcurrent
  if (with_inertial) {
    p.push_back(4);
    p.push_back(7);
    put16(p, static_cast<std::uint16_t>(s.angle_centideg));
    put16(p, static_cast<std::uint16_t>(s.angle_rate_centidegps));
    p.push_back(0);
    p.push_back(0);
    p.push_back(0);
  }
  Bytes out;
  out.reserve(p.size() + 4);
  out.push_back(0xAA);
  out.push_back(0x55);
  out.push_back(static_cast<std::uint8_t>(p.size()));
  for (std::uint8_t x : p) out.push_back(x);
  std::uint8_t cs = 0;
  for (std::size_t i = 2; i < out.size(); ++i) cs ^= out[i];
  out.push_back(cs);
  return out;
}

// What the base does with a base control command (speed mm/s, radius mm; the
// specification's special cases radius 0 and 1): v m/s, omega rad/s.
inline void base_control_to_twist(int speed_mmps, int radius_mm, double track_m, double& v, double& omega) {
  const double b_mm = track_m * 1000.0;
  if (radius_mm == 0) {
    v = speed_mmps / 1000.0;
    omega = 0.0;
  } else if (radius_mm == 1) {
    v = 0.0;
    omega = 2.0 * speed_mmps / b_mm;
  } else {
    omega = speed_mmps / (radius_mm + (radius_mm > 0 ? b_mm / 2 : -b_mm / 2));
    v = omega * radius_mm / 1000.0;
  }
}

// --- RPLIDAR -----------------------------------------------------------------------------
inline Bytes rplidar_descriptor(std::uint32_t len, std::uint8_t mode, std::uint8_t type) {
  const std::uint32_t w = (len & 0x3FFFFFFF) | (static_cast<std::uint32_t>(mode) << 30);
  return {0xA5, 0x5A, static_cast<std::uint8_t>(w), static_cast<std::uint8_t>(w >> 8),
          static_cast<std::uint8_t>(w >> 16), static_cast<std::uint8_t>(w >> 24), type};
}
inline Bytes rplidar_scan_descriptor() { return rplidar_descriptor(5, 1, 0x81); }
inline Bytes rplidar_health(std::uint8_t status, std::uint16_t code) {
  Bytes b = rplidar_descriptor(3, 0, 0x06);
  b.push_back(status);
  put16(b, code);
  return b;
}
inline Bytes rplidar_info(std::uint8_t model, std::uint8_t fw_major, std::uint8_t fw_minor, std::uint8_t hw) {
  Bytes b = rplidar_descriptor(20, 0, 0x04);
  b.push_back(model);
  b.push_back(fw_minor);
  b.push_back(fw_major);
  b.push_back(hw);
  for (int i = 0; i < 16; ++i) b.push_back(static_cast<std::uint8_t>(0xA0 + i));
  return b;
}
// byte0 quality<<2 | !S<<1 | S; byte1 angle_q6[6:0]<<1 | C=1; byte2 angle_q6[14:7];
// bytes 3-4 distance_q2 (mm * 4), little-endian.
inline void rplidar_node(Bytes& b, bool start, int quality, double angle_deg, double distance_m) {
  const int a = static_cast<int>(std::lround(angle_deg * 64.0)) & 0x7FFF;
  const int d = static_cast<int>(std::lround(distance_m * 4000.0));
  b.push_back(static_cast<std::uint8_t>((quality << 2) | (start ? 1 : 2)));
  b.push_back(static_cast<std::uint8_t>(((a & 0x7F) << 1) | 1));
  b.push_back(static_cast<std::uint8_t>(a >> 7));
  put16(b, d < 0 ? 0 : (d > 0xFFFF ? 0xFFFF : d));
}

}  // namespace activeslam::testing::wire
