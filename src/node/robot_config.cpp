#include "activeslam/node/robot_config.hpp"

#include <filesystem>
#include <sstream>

#include "../common/yaml_reader.hpp"
#include "activeslam/common/footprint.hpp"

namespace activeslam::node {

namespace fs = std::filesystem;

namespace {

std::string relative_to(const std::string& p, const std::string& base_dir) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

std::string fmt_m(double v) {
  std::ostringstream o;
  o << v << " m";
  return o.str();
}

}  // namespace

RobotConfig parse_robot_config(const std::string& text, const std::string& source,
                               const std::string& base_dir) {
  const YAML::Node root = common::parse_yaml(text, source);
  RobotConfig c;
  c.source = source;
  if (!root || root.IsNull()) throw ConfigError(source, "", "empty robot configuration");
  common::MapReader r(root, "", source);
  r.expect_keys({"lcm_url", "control_rate_hz", "stale_timeout_s", "plan_timeout_s", "lidar_mount", "start_pose",
                 "limits", "safety", "planner", "slam", "map", "channels"});
  c.lcm_url = r.string("lcm_url", c.lcm_url);
  if (c.lcm_url.rfind("udpm://", 0) != 0 && c.lcm_url.rfind("memq://", 0) != 0 &&
      c.lcm_url.rfind("file://", 0) != 0)
    r.fail("lcm_url", "expected an LCM URL (udpm://...)", r.get("lcm_url"));
  c.control_rate_hz = r.positive("control_rate_hz", c.control_rate_hz);
  if (c.control_rate_hz > 100) r.fail("control_rate_hz", "must be <= 100", r.get("control_rate_hz"));
  c.stale_timeout_s = r.positive("stale_timeout_s", c.stale_timeout_s);
  c.plan_timeout_s = r.positive("plan_timeout_s", c.plan_timeout_s);
  c.X_RL = r.pose("lidar_mount", c.X_RL);
  c.X_MR_start = r.pose("start_pose", c.X_MR_start);
  if (r.has("limits")) {
    common::MapReader l = r.map("limits");
    l.expect_keys({"max_v_mps", "max_omega_radps", "max_accel_mps2", "max_alpha_radps2"});
    c.safety.max_v_mps = l.positive("max_v_mps", c.safety.max_v_mps);
    c.safety.max_omega_radps = l.positive("max_omega_radps", c.safety.max_omega_radps);
    c.safety.max_accel_mps2 = l.positive("max_accel_mps2", c.safety.max_accel_mps2);
    c.safety.max_alpha_radps2 = l.positive("max_alpha_radps2", c.safety.max_alpha_radps2);
  }
  if (r.has("safety")) {
    common::MapReader s = r.map("safety");
    s.expect_keys({"robot_radius_m", "stop_distance_m", "goal_tolerance_m"});
    c.safety.robot_radius_m = s.positive("robot_radius_m", c.safety.robot_radius_m);
    if (c.safety.robot_radius_m > kMaxRobotRadius_m)
      s.fail(s.field("robot_radius_m"), "must be <= " + fmt_m(kMaxRobotRadius_m), s.get("robot_radius_m"));
    c.safety.stop_distance_m = s.non_negative("stop_distance_m", c.safety.stop_distance_m);
    c.goal_tolerance_m = s.positive("goal_tolerance_m", c.goal_tolerance_m);
  }
  if (r.has("planner")) {
    common::MapReader p = r.map("planner");
    p.expect_keys({"mode", "model", "explore"});
    try {
      c.mode = nav::parse_planner_mode(p.string("mode", nav::to_string(c.mode)));
    } catch (const std::invalid_argument&) {
      p.fail("planner.mode", "expected " + common::enum_choices(nav::kPlannerModeNames), p.get("mode"));
    }
    // A path is taken from the file's folder; a bare name (d3qn_goal) the loader finds in models/.
    c.model = p.string("model", c.model);
    if (c.model.find('/') != std::string::npos) c.model = relative_to(c.model, base_dir);
    if (p.has("explore")) {
      common::MapReader e = p.map("explore");
      e.expect_keys({"strategy", "drive", "return_home", "config"});
      try {
        c.explore.explorer.strategy = common::parse_enum(
            nav::kExploreStrategyNames, e.string("strategy", nav::to_string(c.explore.explorer.strategy)), "strategy");
      } catch (const std::invalid_argument&) {
        e.fail(e.field("strategy"), "expected " + common::enum_choices(nav::kExploreStrategyNames), e.get("strategy"));
      }
      const std::string drive = e.string("drive", nav::to_string(c.explore.drive));
      if (drive != nav::to_string(nav::PlannerMode::kClassical) && drive != nav::to_string(nav::PlannerMode::kHybrid))
        e.fail(e.field("drive"), "expected classical or hybrid", e.get("drive"));
      c.explore.drive = nav::parse_planner_mode(drive);
      c.explore.return_home = e.boolean("return_home", c.explore.return_home);
      // The utility's weights, a file of their own (docs/explore.yaml), as activeslam_run's
      // --explore-config reads it.
      const std::string explorer_file = e.string("config", "");
      if (!explorer_file.empty())
        c.explore.explorer = nav::load_explorer_params(relative_to(explorer_file, base_dir), c.explore.explorer);
    }
  }
  if (r.has("slam")) {
    common::MapReader s = r.map("slam");
    s.expect_keys({"config", "particles", "seed", "map_rate_hz"});
    c.particles = s.integer("particles", c.particles, 1, 1000);
    c.slam_config = relative_to(s.string("config", c.slam_config), base_dir);
    c.seed = static_cast<std::uint64_t>(s.integer("seed", static_cast<int>(c.seed), 0, 1 << 30));
    c.map_rate_hz = s.non_negative("map_rate_hz", c.map_rate_hz);
  }
  if (r.has("map")) {
    common::MapReader m = r.map("map");
    m.expect_keys({"dir", "save_period_s"});
    c.map_dir = relative_to(m.string("dir", c.map_dir), base_dir);
    c.map_save_period_s = m.positive("save_period_s", c.map_save_period_s);
  }
  if (r.has("channels")) {
    common::MapReader ch = r.map("channels");
    auto& n = c.channels;
    const std::vector<std::pair<std::string, std::string*>> names = {
        {"scan", &n.scan},   {"odom", &n.odom}, {"cmd_vel", &n.cmd_vel},
        {"pose", &n.pose},   {"initial_pose", &n.initial_pose}, {"map", &n.map},
        {"goal", &n.goal},   {"policy", &n.policy}, {"event", &n.event}};
    std::vector<std::string> keys;
    for (const auto& [k, _] : names) keys.push_back(k);
    ch.expect_keys(keys);
    for (const auto& [k, dst] : names) {
      *dst = ch.string(k, *dst);
      if (dst->empty()) ch.fail(ch.field(k), "must not be empty", ch.get(k));
    }
    // Two streams on one channel would feed one type's bytes to another's decoder.
    for (const auto& [k, dst] : names)
      for (const auto& [k2, other] : names)
        if (other != dst && *other == *dst && ch.has(k))
          ch.fail(ch.field(k), "is also the " + k2 + " channel", ch.get(k));
  }
  return c;
}

RobotConfig load_robot_config(const std::string& path) {
  return parse_robot_config(common::read_text_file(path, "robot configuration"), path, fs::path(path).parent_path().string().empty()
                                                ? "."
                                                : fs::path(path).parent_path().string());
}

}  // namespace activeslam::node
