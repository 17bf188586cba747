#pragma once
// Settings of the two Turtlebot2 drivers (activeslam_kobuki, activeslam_rplidar), read from
// one YAML file (docs/turtlebot2.yaml lists every key with its default). Unknown keys and bad
// values are ConfigError naming file, line, key and value.

#include <cstdint>
#include <string>

#include "activeslam/drivers/kobuki_base.hpp"
#include "activeslam/drivers/scan_assembler.hpp"

namespace activeslam::drivers {

/// When the Kobuki driver publishes ODOM.
enum class OdomPublish {
  kWithScan,     ///< one per SCAN, at the scan's utime (the contract activeslam_robot keeps)
  kEveryPacket,  ///< one per feedback packet (50 Hz), its own utime: for monitoring only
};

struct KobukiConfig {
  std::string device = "/dev/kobuki";
  int baud = 115200;
  KobukiParams base;
  OdomPublish odom_publish = OdomPublish::kWithScan;
  double command_period_s = 0.02;   ///< base control sent this often (the feedback rate)
  double reconnect_period_s = 0.5;  ///< a lost device is reopened this often
  double feedback_timeout_s = 0.5;  ///< no valid packet this long: the device is reopened
};

struct RplidarConfig {
  std::string device = "/dev/rplidar";
  int baud = 115200;
  std::uint16_t motor_pwm = 660;   ///< SET_MOTOR_PWM while scanning, 1..1023
  ScanParams scan;
  std::string frame_id = "laser";
  double scan_timeout_s = 1.0;     ///< no node this long while scanning: the scan is restarted
  double reconnect_period_s = 0.5;
  double spin_up_s = 0.5;          ///< between starting the motor and SCAN
};

struct DriverChannels {
  std::string scan = "SCAN";
  std::string odom = "ODOM";
  std::string cmd_vel = "CMD_VEL";
  std::string event = "EVENT";
};

struct DriversConfig {
  std::string source;   ///< the file, for messages
  std::string lcm_url;  ///< empty: LCM's default
  KobukiConfig kobuki;
  RplidarConfig rplidar;
  DriverChannels channels;
};

DriversConfig parse_drivers_config(const std::string& text, const std::string& source);
/// Throws ConfigError (also for a file that cannot be read).
DriversConfig load_drivers_config(const std::string& path);

}  // namespace activeslam::drivers
