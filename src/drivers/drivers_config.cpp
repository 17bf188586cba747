#include "activeslam/drivers/drivers_config.hpp"


#include "../common/yaml_reader.hpp"

namespace activeslam::drivers {

DriversConfig parse_drivers_config(const std::string& text, const std::string& source) {
  const YAML::Node root = common::parse_yaml(text, source);
  DriversConfig c;
  c.source = source;
  if (!root || root.IsNull()) return c;
  common::MapReader r(root, "", source);
  r.expect_keys({"lcm_url", "kobuki", "rplidar", "channels"});
  c.lcm_url = r.string("lcm_url", c.lcm_url);
  if (!c.lcm_url.empty() && c.lcm_url.rfind("udpm://", 0) != 0 && c.lcm_url.rfind("memq://", 0) != 0)
    r.fail("lcm_url", "expected a udpm:// or memq:// URL", r.get("lcm_url"));
  const int kBaudMax = 921600;
  if (r.has("kobuki")) {
    common::MapReader k = r.map("kobuki");
    k.expect_keys({"device", "baud", "wheel_base_m", "tick_to_m", "yaw_source", "cmd_timeout_s", "max_v_mps",
                   "max_omega_radps", "history_s", "max_extrapolation_s", "odom_publish", "command_period_s",
                   "reconnect_period_s", "feedback_timeout_s"});
    KobukiConfig& o = c.kobuki;
    o.device = k.string("device", o.device);
    o.baud = k.integer("baud", o.baud, 9600, kBaudMax);
    o.base.wheel_base_m = k.positive("wheel_base_m", o.base.wheel_base_m);
    o.base.tick_to_m = k.positive("tick_to_m", o.base.tick_to_m);
    const std::string yaw = k.string("yaw_source", "encoders");
    if (yaw == "encoders") o.base.yaw_source = YawSource::kEncoders;
    else if (yaw == "gyro") o.base.yaw_source = YawSource::kGyro;
    else k.fail(k.field("yaw_source"), "expected encoders or gyro", k.get("yaw_source"));
    o.base.cmd_timeout_s = k.positive("cmd_timeout_s", o.base.cmd_timeout_s);
    o.base.max_v_mps = k.positive("max_v_mps", o.base.max_v_mps);
    o.base.max_omega_radps = k.positive("max_omega_radps", o.base.max_omega_radps);
    o.base.history_s = k.positive("history_s", o.base.history_s);
    o.base.max_extrapolation_s = k.non_negative("max_extrapolation_s", o.base.max_extrapolation_s);
    const std::string pub = k.string("odom_publish", "with_scan");
    if (pub == "with_scan") o.odom_publish = OdomPublish::kWithScan;
    else if (pub == "every_packet") o.odom_publish = OdomPublish::kEveryPacket;
    else k.fail(k.field("odom_publish"), "expected with_scan or every_packet", k.get("odom_publish"));
    o.command_period_s = k.positive("command_period_s", o.command_period_s);
    o.reconnect_period_s = k.positive("reconnect_period_s", o.reconnect_period_s);
    o.feedback_timeout_s = k.positive("feedback_timeout_s", o.feedback_timeout_s);
  }
  if (r.has("rplidar")) {
    common::MapReader l = r.map("rplidar");
    l.expect_keys({"device", "baud", "motor_pwm", "beams", "range_min_m", "range_max_m", "clockwise", "min_nodes",
                   "frame_id", "scan_timeout_s", "reconnect_period_s", "spin_up_s"});
    RplidarConfig& o = c.rplidar;
    o.device = l.string("device", o.device);
    o.baud = l.integer("baud", o.baud, 9600, kBaudMax);
    o.motor_pwm = static_cast<std::uint16_t>(l.integer("motor_pwm", o.motor_pwm, 1, 1023));
    o.scan.beams = l.integer("beams", o.scan.beams, 1, 100000);
    o.scan.range_min_m = l.non_negative("range_min_m", o.scan.range_min_m);
    o.scan.range_max_m = l.positive("range_max_m", o.scan.range_max_m);
    if (!(o.scan.range_min_m < o.scan.range_max_m))
      l.fail(l.field("range_min_m"), "must be below range_max_m", l.has("range_min_m") ? l.get("range_min_m") : l.get("range_max_m"));
    o.scan.clockwise = l.boolean("clockwise", o.scan.clockwise);
    o.scan.min_nodes = l.integer("min_nodes", o.scan.min_nodes, 1, 100000);
    o.frame_id = l.string("frame_id", o.frame_id);
    if (o.frame_id.empty()) l.fail(l.field("frame_id"), "must not be empty", l.get("frame_id"));
    o.scan_timeout_s = l.positive("scan_timeout_s", o.scan_timeout_s);
    o.reconnect_period_s = l.positive("reconnect_period_s", o.reconnect_period_s);
    o.spin_up_s = l.non_negative("spin_up_s", o.spin_up_s);
  }
  if (r.has("channels")) {
    common::MapReader ch = r.map("channels");
    ch.expect_keys({"scan", "odom", "cmd_vel", "event"});
    for (auto [k, dst] : {std::pair<const char*, std::string*>{"scan", &c.channels.scan},
                          {"odom", &c.channels.odom}, {"cmd_vel", &c.channels.cmd_vel},
                          {"event", &c.channels.event}}) {
      *dst = ch.string(k, *dst);
      if (dst->empty()) ch.fail(ch.field(k), "must not be empty", ch.get(k));
    }
  }
  return c;
}

DriversConfig load_drivers_config(const std::string& path) {
  return parse_drivers_config(common::read_text_file(path, "drivers' configuration"), path);
}

}  // namespace activeslam::drivers
