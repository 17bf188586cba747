#pragma once
// The Kobuki base's serial protocol (Yujin Robot, "Kobuki Protocol Specification"):
// a byte stream of packets
//   0xAA 0x55 | length (1 byte: bytes of payload) | payload: sub-payloads | checksum
// where the checksum is the XOR of the length byte and every payload byte, and each
// sub-payload is  id (1 byte) | size (1 byte) | data. Multi-byte fields are little-endian.
// Implemented feedback sub-payloads: basic sensor data (id 1, 15 bytes) and inertial sensor
// data (id 4, 7 bytes); the others are skipped by their size. Implemented command: base
// control (id 1, 4 bytes: speed mm/s, radius mm).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace activeslam::drivers::kobuki {

constexpr std::uint8_t kHeader0 = 0xAA;
constexpr std::uint8_t kHeader1 = 0x55;
constexpr std::uint8_t kBasicSensorDataId = 1;
constexpr std::uint8_t kBasicSensorDataSize = 15;
constexpr std::uint8_t kInertialSensorDataId = 4;
constexpr std::uint8_t kInertialSensorDataSize = 7;
constexpr std::uint8_t kBaseControlId = 1;
constexpr std::uint8_t kBaseControlSize = 4;

// Flag bits of the basic sensor data (the specification's tables).
constexpr std::uint8_t kBumperRight = 0x01, kBumperCentral = 0x02, kBumperLeft = 0x04;
constexpr std::uint8_t kWheelDropRight = 0x01, kWheelDropLeft = 0x02;
constexpr std::uint8_t kCliffRight = 0x01, kCliffCentral = 0x02, kCliffLeft = 0x04;

// The Kobuki's geometry as the specification gives it.
constexpr double kWheelRadius_m = 0.035;
constexpr double kWheelBase_m = 0.230;  ///< track: between the wheels' contact points
constexpr double kTickToMeter = 0.000085292090497737556558;  ///< 11.7 ticks per mm

/// Sub-payload 1, sent at 50 Hz.
struct BasicSensorData {
  std::uint16_t timestamp_ms = 0;  ///< the base's clock, wraps at 65536
  std::uint8_t bumper = 0;
  std::uint8_t wheel_drop = 0;
  std::uint8_t cliff = 0;
  std::uint16_t left_encoder = 0;   ///< ticks, wraps
  std::uint16_t right_encoder = 0;  ///< ticks, wraps
  std::int8_t left_pwm = 0;
  std::int8_t right_pwm = 0;
  std::uint8_t buttons = 0;
  std::uint8_t charger = 0;
  std::uint8_t battery_decivolt = 0;  ///< 0.1 V
  std::uint8_t overcurrent = 0;
};

/// Sub-payload 4.
struct InertialSensorData {
  std::int16_t angle_centideg = 0;       ///< heading, 0.01 deg, counter-clockwise
  std::int16_t angle_rate_centidegps = 0;  ///< 0.01 deg/s
};

/// One packet's implemented sub-payloads.
struct Feedback {
  std::optional<BasicSensorData> basic;
  std::optional<InertialSensorData> inertial;
};

struct ParserStats {
  std::uint64_t packets = 0;          ///< valid packets delivered
  std::uint64_t bad_checksum = 0;     ///< packets dropped for their checksum
  std::uint64_t bad_payload = 0;      ///< packets whose sub-payloads overran the length
  std::uint64_t skipped_bytes = 0;    ///< bytes outside any packet (garbage, lost sync)
  std::uint64_t unknown_subpayloads = 0;  ///< skipped by their size
};

/// Incremental parser: feed bytes as they arrive, in pieces of any size; complete, valid
/// packets come out. A bad checksum drops the packet and resynchronises on the next header
/// after the first header byte, so a header inside a corrupt packet is found.
class FeedbackParser {
 public:
  /// Appends what `data` completes to `out`.
  void feed(const std::uint8_t* data, std::size_t size, std::vector<Feedback>& out);
  const ParserStats& stats() const { return stats_; }
  /// Bytes held for a packet not yet complete.
  std::size_t pending() const { return buf_.size(); }
  /// Forgets a partial packet (the device was reopened).
  void reset() { buf_.clear(); }

 private:
  bool decode(const std::uint8_t* payload, std::size_t len, Feedback& fb);
  std::vector<std::uint8_t> buf_;
  ParserStats stats_;
};

/// Speed and radius of a base control command, as the specification defines them:
/// radius 0 drives straight at speed; radius 1 turns in place, speed then being the wheel
/// speed (positive counter-clockwise); otherwise speed is the outer wheel's and the centre
/// moves on a circle of that radius (positive to the left).
struct BaseControl {
  std::int16_t speed_mmps = 0;
  std::int16_t radius_mm = 0;
};

/// v (m/s forward), omega (rad/s counter-clockwise) to a base control command for a base
/// with the given track; saturates at the int16 range.
BaseControl to_base_control(double v_mps, double omega_radps, double wheel_base_m = kWheelBase_m);
/// A whole packet (headers, length, sub-payload, checksum) carrying one base control command.
std::vector<std::uint8_t> encode_base_control(const BaseControl& c);
/// The checksum the specification defines, over the length byte and the payload.
std::uint8_t checksum(const std::uint8_t* length_and_payload, std::size_t size);

/// Encoder difference over a wrap of the uint16 counter: the shorter way round.
inline int tick_delta(std::uint16_t now, std::uint16_t before) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(now - before));
}

}  // namespace activeslam::drivers::kobuki
