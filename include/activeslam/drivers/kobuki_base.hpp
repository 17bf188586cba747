#pragma once
// The Kobuki base behind the LCM contract, with no LCM in it: wheel odometry integrated from
// the encoder ticks of each basic-sensor-data packet (the specification's wheel radius and
// track, optionally the gyro's heading), the history of those poses to answer "where was
// the base at this scan's time" by interpolation, the velocity command with its watchdog,
// and the bumper, cliff and wheel-drop hazards that override it.
// Two clocks (µs): the wall clock stamps odometry, as the lidar driver stamps scans; a
// monotonic one ages the command.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "activeslam/drivers/kobuki_protocol.hpp"

namespace activeslam::drivers {

enum class YawSource {
  kEncoders,  ///< heading from the wheel ticks' difference over the track
  kGyro,      ///< heading change from the inertial sensor's angle; translation from the ticks
};

struct KobukiParams {
  double wheel_base_m = kobuki::kWheelBase_m;
  double tick_to_m = kobuki::kTickToMeter;
  YawSource yaw_source = YawSource::kEncoders;
  double cmd_timeout_s = 0.5;      ///< no CMD_VEL this long: stop
  double max_v_mps = 0.7;          ///< commands clamped to these (the Kobuki's limits)
  double max_omega_radps = 3.14;
  double history_s = 2.0;          ///< odometry kept for pairing with scans
  double max_extrapolation_s = 0.1;  ///< a scan this far past the newest packet still pairs
};

/// Wheel odometry of base_link in odom at one time.
struct OdomSample {
  std::int64_t utime = 0;  ///< µs, wall clock
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  double v_mps = 0.0, omega_radps = 0.0;
};

enum class Hazard { kBumper, kCliff, kWheelDrop };
const char* to_string(Hazard h);

/// A hazard sensor's change: `active` when it starts (or its sides change), not when cleared.
struct HazardEvent {
  Hazard hazard = Hazard::kBumper;
  bool active = false;
  std::string detail;  ///< e.g. "bumper left central", "cliff cleared"
};

/// Why the command sent is zero.
enum class StopReason { kNone, kNoCommand, kStaleCommand, kHazard };

struct KobukiStats {
  std::uint64_t packets = 0;
  std::uint64_t stale_command_stops = 0;  ///< transitions into a stop for want of CMD_VEL
  std::uint64_t hazard_stops = 0;         ///< hazard onsets
  std::uint64_t paired = 0;               ///< scans answered with odometry
  std::uint64_t unpaired = 0;             ///< scans outside the odometry kept
};

class KobukiBase {
 public:
  explicit KobukiBase(const KobukiParams& params = {});

  /// One packet of feedback received at `utime` (wall clock). Appends hazard changes to
  /// `events`; a hazard onset drops the current command (motion resumes on a newer one).
  void on_feedback(const kobuki::Feedback& fb, std::int64_t utime, std::vector<HazardEvent>& events);
  /// The next packet starts a new encoder baseline (the device was reopened); the pose
  /// carries on.
  void restart_stream();

  /// The latest CMD_VEL, received at `now_us` (monotonic).
  void set_command(double v_mps, double omega_radps, std::int64_t now_us);
  /// What to send at `now_us` (monotonic): the command, or zero with the reason.
  kobuki::BaseControl command(std::int64_t now_us, StopReason* why = nullptr);

  /// The odometry at `utime` (wall clock): interpolated between the packets around it,
  /// extrapolated with the newest velocities up to max_extrapolation_s past the newest;
  /// nothing outside that (counted as unpaired).
  std::optional<OdomSample> odometry_at(std::int64_t utime);
  /// The newest sample; nothing before the first packet.
  std::optional<OdomSample> latest() const;

  const KobukiStats& stats() const { return stats_; }
  const KobukiParams& params() const { return params_; }
  bool hazard_active() const { return bumper_ || cliff_ || wheel_drop_; }

 private:
  KobukiParams params_;
  std::deque<OdomSample> history_;
  std::optional<kobuki::BasicSensorData> last_basic_;
  std::optional<std::int16_t> last_gyro_;
  OdomSample pose_;
  std::uint8_t bumper_ = 0, cliff_ = 0, wheel_drop_ = 0;
  double v_cmd_ = 0.0, omega_cmd_ = 0.0;
  std::optional<std::int64_t> cmd_us_;
  bool stale_ = false;
  KobukiStats stats_;
};

}  // namespace activeslam::drivers
