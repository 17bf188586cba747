#pragma once
// The RPLIDAR's serial protocol (Slamtec, "RPLIDAR Interface Protocol and Application
// Notes"). Requests:  0xA5 | command | [payload size | payload | checksum]  with the checksum
// the XOR of every byte before it. Responses start with a descriptor
//   0xA5 0x5A | 30-bit data length + 2-bit send mode (little-endian u32) | data type
// followed by the data: one answer (mode 0) or a stream of answers (mode 1).
// Implemented: STOP (0x25), RESET (0x40), SCAN (0x20, 5-byte measurement nodes),
// GET_INFO (0x50, 20 bytes), GET_HEALTH (0x52, 3 bytes) and the A2's SET_MOTOR_PWM (0xF0).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace activeslam::drivers::rplidar {

constexpr std::uint8_t kSync = 0xA5;
constexpr std::uint8_t kSync2 = 0x5A;
constexpr std::uint8_t kCmdStop = 0x25;
constexpr std::uint8_t kCmdReset = 0x40;
constexpr std::uint8_t kCmdScan = 0x20;
constexpr std::uint8_t kCmdGetInfo = 0x50;
constexpr std::uint8_t kCmdGetHealth = 0x52;
constexpr std::uint8_t kCmdSetMotorPwm = 0xF0;
constexpr std::uint8_t kTypeScan = 0x81;
constexpr std::uint8_t kTypeInfo = 0x04;
constexpr std::uint8_t kTypeHealth = 0x06;
constexpr std::uint16_t kDefaultMotorPwm = 660;  ///< the SDK's default for the A2

/// A request without payload (STOP, RESET, SCAN, GET_INFO, GET_HEALTH).
std::vector<std::uint8_t> encode_request(std::uint8_t cmd);
/// A request with a payload, its size byte and checksum.
std::vector<std::uint8_t> encode_request(std::uint8_t cmd, const std::vector<std::uint8_t>& payload);
/// SET_MOTOR_PWM: 0 stops the motor, up to 1023.
std::vector<std::uint8_t> encode_set_motor_pwm(std::uint16_t pwm);

struct Descriptor {
  std::uint32_t length = 0;  ///< bytes of one answer (30 bits)
  std::uint8_t mode = 0;     ///< 0 single answer, 1 a stream of answers
  std::uint8_t type = 0;
};

struct DeviceInfo {
  std::uint8_t model = 0;
  std::uint8_t firmware_minor = 0;
  std::uint8_t firmware_major = 0;
  std::uint8_t hardware = 0;
  std::array<std::uint8_t, 16> serial{};
  std::string serial_hex() const;
};

enum class HealthStatus : std::uint8_t { kGood = 0, kWarning = 1, kError = 2 };
struct DeviceHealth {
  HealthStatus status = HealthStatus::kGood;
  std::uint16_t error_code = 0;
};

/// One measurement node of SCAN.
struct Node {
  bool start = false;          ///< S: the first node of a new revolution
  std::uint8_t quality = 0;    ///< 0..63
  std::uint16_t angle_q6 = 0;  ///< degrees * 64, clockwise seen from above
  std::uint16_t distance_q2 = 0;  ///< mm * 4; 0: no return
  double angle_deg() const { return angle_q6 / 64.0; }
  double distance_m() const { return distance_q2 / 4000.0; }
};

/// Decodes 5 bytes as a node; nothing when the S/!S or C check bits fail.
std::optional<Node> decode_node(const std::uint8_t* b);
/// The 5 bytes of a node (what a device sends).
std::array<std::uint8_t, 5> encode_node(const Node& n);

struct ParserStats {
  std::uint64_t descriptors = 0;
  std::uint64_t nodes = 0;            ///< valid nodes delivered
  std::uint64_t bad_nodes = 0;        ///< 5-byte windows failing the check bits (sync lost)
  std::uint64_t skipped_bytes = 0;    ///< bytes dropped to find sync again
  std::uint64_t answers = 0;          ///< GET_INFO / GET_HEALTH answers
};

/// What the parser has for the driver.
struct Response {
  enum class Kind { kNode, kInfo, kHealth, kOtherDescriptor } kind = Kind::kNode;
  Node node;
  DeviceInfo info;
  DeviceHealth health;
  Descriptor descriptor;
};

/// Incremental parser of the device's responses: descriptors, the answers they announce,
/// and the stream of scan nodes. A node that fails its check bits means a lost or extra
/// byte: the parser drops one byte and tries again (counted), so it is back in step within
/// five bytes of clean data. A descriptor (0xA5 0x5A ...) is recognised anywhere, so a
/// restarted scan resynchronises on its descriptor.
class ResponseParser {
 public:
  void feed(const std::uint8_t* data, std::size_t size, std::vector<Response>& out);
  const ParserStats& stats() const { return stats_; }
  /// Forgets everything (after STOP, RESET or reopening the device).
  void reset();

 private:
  enum class State { kIdle, kScan, kAnswer };
  std::vector<std::uint8_t> buf_;
  State state_ = State::kIdle;
  Descriptor current_;
  ParserStats stats_;
};

}  // namespace activeslam::drivers::rplidar
