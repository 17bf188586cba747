#include "activeslam/node/robot_controller.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "activeslam/bus/channels.hpp"
#include "activeslam/bus/messages.hpp"
#include "activeslam/report/metrics.hpp"
#include "activeslam/report/outputs.hpp"
#include "activeslam/slam/rbpf_slam.hpp"

namespace activeslam::node {

namespace fs = std::filesystem;

NavParams robot_nav_params(const RobotConfig& cfg) {
  NavParams params;
  params.planner.mode = cfg.mode;
  params.planner.model = cfg.model;
  params.seed = cfg.seed;
  params.X_RL = cfg.X_RL;
  params.stale_timeout_s = cfg.stale_timeout_s;
  params.map_rate_hz = cfg.map_rate_hz;
  params.publish_cmd_vel = false;
  params.initial_pose_once = true;
  params.default_start = cfg.X_MR_start;  // unless a driver sends INITIAL_POSE first
  params.log_prefix = "activeslam_robot";
  params.accept_clock_restart = true;
  params.channels = cfg.channels;
  if (!cfg.slam_config.empty()) params.slam = slam::load_rbpf_params(cfg.slam_config, params.slam);
  if (cfg.particles > 0) params.slam.particles = cfg.particles;
  nav::make_planner(params.planner);  // a missing or mismatched model fails here, not later
  return params;
}

RobotController::RobotController(bus::Bus& bus, const RobotConfig& cfg, const NavParams& params,
                                 Clock wall_utime, Clock monotonic_us, bool quiet)
    : bus_(bus),
      cfg_(cfg),
      wall_utime_(std::move(wall_utime)),
      now_us_(std::move(monotonic_us)),
      quiet_(quiet),
      period_us_(static_cast<std::int64_t>(std::llround(1e6 / cfg.control_rate_hz))),
      safety_(cfg.safety) {
  const std::int64_t t0 = now_us_();
  next_us_ = t0 + period_us_;
  last_cycle_us_ = last_save_us_ = t0;
  // Subscribed before the navigation stack, so a scan's arrival is seen before SLAM and the
  // planner run on it: the latency is from here to the planner's decision.
  bus_.subscribe<activeslam::laser_scan_t>(cfg_.channels.scan, [this](const activeslam::laser_scan_t&) {
    scan_arrived_us_ = now_us_();
  });
  nav_ = std::make_unique<NavNode>(bus_, params, wall_utime_);
  nav_->planner().on_command = [this](const activeslam::velocity_command_t& c, const nav::Decision&) {
    wish_ = nav::Twist{c.v_mps, c.omega_radps};
    wish_us_ = now_us_();
    if (scan_arrived_us_) {
      const double ms = (wish_us_ - *scan_arrived_us_) * 1e-3;
      stats_.latency_ms.push_back(ms);
      if (ms > period_us_ * 1e-3) ++stats_.overruns;
      scan_arrived_us_.reset();
    }
  };
}

RobotController::~RobotController() = default;

void RobotController::send_goal(double x_m, double y_m) {
  activeslam::goal_t g;
  g.utime = wall_utime_();
  g.x_m = x_m;
  g.y_m = y_m;
  g.tolerance_m = cfg_.goal_tolerance_m;
  bus_.publish(cfg_.channels.goal, g);
}

std::int64_t RobotController::until_next_cycle_us() const { return next_us_ - now_us_(); }

void RobotController::publish_event(std::int8_t type, const std::string& detail) {
  activeslam::episode_event_t e;
  e.utime = wall_utime_();
  e.step = static_cast<std::int32_t>(stats_.cycles);
  e.type = type;
  e.seed = 0;
  e.world = "robot";
  e.detail = detail;
  bus_.publish(cfg_.channels.event, e);
}

void RobotController::publish_cmd(const nav::Twist& t) {
  activeslam::velocity_command_t cmd;
  cmd.utime = wall_utime_();
  cmd.v_mps = t.v_mps;
  cmd.omega_radps = t.omega_radps;
  bus_.publish(cfg_.channels.cmd_vel, cmd);
}

void RobotController::cycle() {
  const std::int64_t now = now_us_();
  ++stats_.cycles;
  const double dt_s = (now - last_cycle_us_) * 1e-6;
  last_cycle_us_ = now;
  if (now - next_us_ > period_us_) ++stats_.late_wakeups;
  next_us_ += period_us_;
  if (next_us_ < now) next_us_ = now;

  const bool stale = nav_->check_inputs();
  // Zero while the inputs are stale or the latest plan is (SLAM or the planner stuck).
  nav::Twist want;
  if (!stale && wish_ && (now - wish_us_) * 1e-6 <= cfg_.stale_timeout_s) want = *wish_;
  // Arrived: stand still; a new goal sets it going again.
  const auto& pose = nav_->planner().last_pose();
  const auto& goal = nav_->planner().goal();
  if (pose && goal) {
    const bool at = std::hypot(pose->x_m - goal->x_m, pose->y_m - goal->y_m) <= cfg_.goal_tolerance_m;
    if (at && !arrived_) {
      publish_event(activeslam::episode_event_t::GOAL, "arrived at the goal");
      if (!quiet_) std::cerr << "activeslam_robot: arrived at the goal\n";
    }
    arrived_ = at;
    if (at) want = {};
  }
  std::vector<Vec2> pts;
  if (const auto& s = nav_->planner().last_scan()) pts = sensors::scan_points(bus::from_lcm(*s), cfg_.X_RL);
  const nav::SafetyResult r = stale ? nav::SafetyResult{} : safety_.filter(want, pts, dt_s);
  if (stale) safety_.reset();
  if (stale != was_stale_) {
    publish_event(stale ? activeslam::episode_event_t::STALE_INPUT : activeslam::episode_event_t::RESUMED,
                  stale ? "SCAN or ODOM older than " + std::to_string(cfg_.stale_timeout_s) + " s: zero velocity"
                        : "fresh SCAN and ODOM again");
    was_stale_ = stale;
  }
  if (r.stopped && !estopped_) {
    ++stats_.emergency_stops;
    publish_event(activeslam::episode_event_t::EMERGENCY_STOP, r.reason);
    if (!quiet_) std::cerr << "activeslam_robot: stop: " << r.reason << '\n';
  }
  estopped_ = r.stopped;
  publish_cmd(r.twist);

  if ((now - last_save_us_) * 1e-6 >= cfg_.map_save_period_s) {
    last_save_us_ = now;
    try {
      save_map();
    } catch (const std::exception& e) {
      std::cerr << "activeslam_robot: saving the map failed (keeps running): " << e.what() << '\n';
    }
  }
}

void RobotController::save_map() const {
  const auto grid = nav_->estimator().map();
  const fs::path dir(cfg_.map_dir);
  const fs::path tmp = dir / ".saving";
  fs::create_directories(tmp);
  std::vector<std::string> names;
  if (grid) {
    report::write_map(tmp.string(), *grid);
    names = {"map.pgm", "map.png", "map.yaml"};  // the yaml last: it names the image
  }
  std::vector<std::int64_t> utime;
  std::vector<Pose2> poses;
  for (const auto& e : nav_->estimates()) {
    utime.push_back(e.utime);
    poses.push_back(e.X_MR);
  }
  report::write_tum((tmp / "trajectory.tum").string(), utime, poses);
  names.push_back("trajectory.tum");
  for (const auto& n : names) fs::rename(tmp / n, dir / n);
}

void RobotController::shutdown() {
  publish_cmd({});  // the robot stands before anything else is done
  save_map();
  publish_event(activeslam::episode_event_t::SHUTDOWN, "map saved to " + cfg_.map_dir);
  publish_cmd({});  // the last word, after everything else
}

std::string RobotController::summary() const {
  std::ostringstream o;
  o << stats_.cycles << " control cycles, " << stats_.latency_ms.size() << " decisions; latency median "
    << report::median(stats_.latency_ms) << " ms, p99 " << report::percentile(stats_.latency_ms, 0.99)
    << " ms; " << stats_.overruns << " over the " << period_us_ * 1e-3 << " ms period, "
    << stats_.late_wakeups << " late wake-ups; " << stats_.emergency_stops << " emergency stops; "
    << bus_.total_dropped() << " bad messages dropped, " << nav_->slam().initial_poses_ignored()
    << " INITIAL_POSE ignored; map in " << cfg_.map_dir;
  return o.str();
}

}  // namespace activeslam::node
