// The drivers' YAML: the documented file reads back as the defaults, unknown keys and bad
// values are refused naming file, line, key and value.

#include <gtest/gtest.h>

#include "activeslam/common/config_error.hpp"
#include "activeslam/drivers/drivers_config.hpp"

using namespace activeslam::drivers;

TEST(DriversConfig, TheDocumentedFileIsTheDefaults) {
  const DriversConfig c = load_drivers_config(ACTIVESLAM_DOCS_DIR "/turtlebot2.yaml");
  const DriversConfig d;
  EXPECT_EQ(c.kobuki.device, d.kobuki.device);
  EXPECT_EQ(c.kobuki.baud, d.kobuki.baud);
  EXPECT_DOUBLE_EQ(c.kobuki.base.wheel_base_m, 0.230);
  EXPECT_DOUBLE_EQ(c.kobuki.base.tick_to_m, 0.000085292090497737556558);
  EXPECT_EQ(c.kobuki.base.yaw_source, YawSource::kEncoders);
  EXPECT_DOUBLE_EQ(c.kobuki.base.cmd_timeout_s, 0.5);
  EXPECT_EQ(c.kobuki.odom_publish, OdomPublish::kWithScan);
  EXPECT_EQ(c.rplidar.device, d.rplidar.device);
  EXPECT_EQ(c.rplidar.motor_pwm, 660);
  EXPECT_EQ(c.rplidar.scan.beams, 360);
  EXPECT_TRUE(c.rplidar.scan.clockwise);
  EXPECT_EQ(c.channels.scan, "SCAN");
  EXPECT_EQ(c.channels.cmd_vel, "CMD_VEL");
}

TEST(DriversConfig, RefusesUnknownKeysAndBadValues) {
  struct Case {
    const char* yaml;
    const char* says;
  };
  for (const Case& c : {Case{"kobuki: {wheel_bas_m: 0.2}", "wheel_bas_m"},
                        Case{"rplidar:\n  motor_pwm: 2000", "rplidar.motor_pwm"},
                        Case{"kobuki: {yaw_source: compass}", "kobuki.yaw_source"},
                        Case{"rplidar: {range_min_m: 5, range_max_m: 2}", "rplidar.range_min_m"},
                        Case{"lcm_url: tcp://x", "lcm_url"},
                        Case{"channels: {scan: ''}", "channels.scan"},
                        Case{"kobuki: {cmd_timeout_s: -1}", "kobuki.cmd_timeout_s"},
                        Case{"extra: 1", "extra"}}) {
    try {
      parse_drivers_config(c.yaml, "t.yaml");
      ADD_FAILURE() << c.yaml << " was accepted";
    } catch (const activeslam::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("t.yaml"), std::string::npos) << e.what();
    }
  }
}
