#include "activeslam/node/robot_controller.hpp"

#include <cmath>
#include <utility>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "activeslam/bus/channels.hpp"
#include "activeslam/bus/messages.hpp"
#include "activeslam/report/metrics.hpp"
#include "activeslam/report/outputs.hpp"
#include "activeslam/slam/rbpf_slam.hpp"

namespace activeslam::node {

namespace fs = std::filesystem;

namespace {
constexpr int kPlanningNice = 10;  // the planning thread's nice value over the control thread's
}  // namespace

NavParams robot_nav_params(const RobotConfig& cfg) {
  NavParams params;
  params.planner.mode = cfg.mode;
  params.planner.model = cfg.model;
  params.planner.explore = cfg.explore;
  // The planner plans with the footprint and the limits the safety filter holds it to.
  params.planner.robot_radius_m = cfg.safety.robot_radius_m;
  params.planner.max_speed_mps = cfg.safety.max_v_mps;
  params.planner.max_yaw_rate_radps = cfg.safety.max_omega_radps;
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
                                 Clock wall_utime, Clock monotonic_us, bool quiet, PlanningThread planning)
    : bus_(bus),
      cfg_(cfg),
      wall_utime_(std::move(wall_utime)),
      now_us_(std::move(monotonic_us)),
      quiet_(quiet),
      planning_(planning),
      period_us_(static_cast<std::int64_t>(std::llround(1e6 / cfg.control_rate_hz))),
      safety_(cfg.safety),
      inputs_({cfg.channels.scan, cfg.channels.odom}, cfg.stale_timeout_s, now_us_()) {
  const std::int64_t t0 = now_us_();
  next_us_ = t0 + period_us_;
  last_cycle_us_ = last_save_us_ = t0;

  // The stack runs on its own bus and with no clock of its own: the watchdog is here, on the
  // monotonic clock, so its inputs' ages do not depend on the planning thread keeping up.
  NavParams p = params;
  p.publish_cmd_vel = false;
  nav_ = std::make_unique<NavNode>(inner_, p);
  nav_->planner().on_command = [this](const activeslam::velocity_command_t& c, const nav::Decision&) {
    const std::int64_t now = now_us_();
    std::lock_guard<std::mutex> lock(mu_);
    wish_ = nav::Twist{c.v_mps, c.omega_radps};
    wish_us_ = now;
    if (planning_scan_arrived_us_ >= 0) {
      const double ms = (now - planning_scan_arrived_us_) * 1e-3;
      stats_.latency_ms.push_back(ms);
      if (ms > period_us_ * 1e-3) ++stats_.overruns;
      planning_scan_arrived_us_ = -1;
    }
  };
  for (const std::string& ch : {cfg_.channels.pose, cfg_.channels.map, cfg_.channels.policy, cfg_.channels.event})
    inner_.subscribe_raw(ch, [this](const bus::RawMessage& m) {
      const auto* b = static_cast<const std::uint8_t*>(m.data);
      std::lock_guard<std::mutex> lock(mu_);
      outbox_.emplace_back(m.channel, std::vector<std::uint8_t>(b, b + m.size));
    });

  // The drivers' messages: the watchdog and the safety filter read them here, then they go
  // to the stack. Only what the bus decoded and checked is passed on.
  using Kind = Job::Kind;
  bus_.subscribe<activeslam::laser_scan_t>(cfg_.channels.scan, [this](const activeslam::laser_scan_t& m) {
    const std::int64_t now = now_us_();
    inputs_.seen(cfg_.channels.scan, now);
    scan_points_R_ = sensors::scan_points(bus::from_lcm(m), cfg_.X_RL);
    // The scan that shows an obstacle inside the stop distance stops the robot now, not at
    // the next cycle: the stop's delay is the scan's, not up to a period more.
    if (!estopped_)
      if (const auto stop = safety_.stop_now(scan_points_R_)) {
        publish_cmd(stop->twist);
        announce_stop(stop->reason);
        estopped_ = true;
      }
    post({Kind::kScan, m.utime, now, [this, m] { inner_.publish(cfg_.channels.scan, m); }});
  });
  bus_.subscribe<activeslam::odometry_t>(cfg_.channels.odom, [this](const activeslam::odometry_t& m) {
    inputs_.seen(cfg_.channels.odom, now_us_());
    post({Kind::kOdom, m.utime, now_us_(), [this, m] { inner_.publish(cfg_.channels.odom, m); }});
  });
  bus_.subscribe<activeslam::goal_t>(cfg_.channels.goal, [this](const activeslam::goal_t& m) {
    goal_ = m;
    post({Kind::kOther, m.utime, now_us_(), [this, m] { inner_.publish(cfg_.channels.goal, m); }});
  });
  bus_.subscribe<activeslam::pose_estimate_t>(cfg_.channels.initial_pose, [this](const activeslam::pose_estimate_t& m) {
    post({Kind::kOther, m.utime, now_us_(), [this, m] { inner_.publish(cfg_.channels.initial_pose, m); }});
  });
  if (params.planner.sensor == sensors::SensorKind::kCamera)
    bus_.subscribe<activeslam::camera_image_t>(cfg_.channels.camera, [this](const activeslam::camera_image_t& m) {
      post({Kind::kCamera, m.utime, now_us_(), [this, m] { inner_.publish(cfg_.channels.camera, m); }});
    });

  if (planning_ == PlanningThread::kOwn) worker_ = std::thread([this] { planning_loop(); });
}

RobotController::~RobotController() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void RobotController::post(Job job) {
  if (planning_ == PlanningThread::kInline) {
    std::vector<Job> one;
    one.push_back(std::move(job));
    run_jobs(std::move(one));
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopping_) return;
    inbox_.push_back(std::move(job));
  }
  wake_.notify_one();
}

void RobotController::run_jobs(std::vector<Job> jobs) {
  // Only the newest scan (and camera frame) of a batch is worth planning on; odometry is kept
  // for that scan's utime and the newest, since SLAM and the planner pair them by utime.
  using Kind = Job::Kind;
  std::int64_t newest_scan = -1, newest_odom = -1;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (jobs[i].kind == Kind::kScan) newest_scan = static_cast<std::int64_t>(i);
    if (jobs[i].kind == Kind::kOdom) newest_odom = static_cast<std::int64_t>(i);
  }
  const std::int64_t scan_utime = newest_scan >= 0 ? jobs[newest_scan].utime : -1;
  std::int64_t newest_camera = -1;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (jobs[i].kind == Kind::kCamera && (newest_camera < 0 || jobs[i].utime == scan_utime))
      newest_camera = static_cast<std::int64_t>(i);
  std::uint64_t skipped = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Job& j = jobs[i];
    const auto k = static_cast<std::int64_t>(i);
    if (j.kind == Kind::kScan && k != newest_scan) {
      ++skipped;
      continue;
    }
    // An odometry older than the batch's scan is for a scan that was skipped.
    if (j.kind == Kind::kOdom && j.utime != scan_utime && (k != newest_odom || j.utime < scan_utime)) continue;
    if (j.kind == Kind::kCamera && k != newest_camera) continue;
    if (j.kind == Kind::kScan) {
      std::lock_guard<std::mutex> lock(mu_);
      planning_scan_arrived_us_ = j.arrived_us;
    }
    j.publish();
    inner_.handle_pending();
  }
  if (skipped) {
    std::lock_guard<std::mutex> lock(mu_);
    stats_.scans_skipped += skipped;
  }
}

void RobotController::planning_loop() {
  // On a shared core the control thread must win whenever both are ready: a SLAM update
  // that holds the CPU would otherwise show as command jitter. Linux nices a thread by its
  // tid; failing to (a container's limits) leaves the default.
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kPlanningNice);
  for (;;) {
    std::vector<Job> jobs;
    {
      std::unique_lock<std::mutex> lock(mu_);
      wake_.wait(lock, [this] { return stopping_ || !inbox_.empty(); });
      if (stopping_) return;
      jobs.swap(inbox_);
    }
    try {
      run_jobs(std::move(jobs));
    } catch (const std::exception& e) {
      // The stack failing is a lost plan, not a lost robot: the control side stops it when
      // the plan goes stale.
      std::cerr << "activeslam_robot: planning failed: " << e.what() << '\n';
    }
  }
}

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

void RobotController::announce_stop(const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    ++stats_.emergency_stops;
  }
  publish_event(activeslam::episode_event_t::EMERGENCY_STOP, reason);
  if (!quiet_) std::cerr << "activeslam_robot: stop: " << reason << '\n';
}

void RobotController::publish_cmd(const nav::Twist& t) {
  activeslam::velocity_command_t cmd;
  cmd.utime = wall_utime_();
  cmd.v_mps = t.v_mps;
  cmd.omega_radps = t.omega_radps;
  bus_.publish(cfg_.channels.cmd_vel, cmd);
}

bool RobotController::watch_inputs(std::int64_t now, bool between_cycles) {
  const bool stale = inputs_.any_stale(now);
  for (const auto& line : inputs_.transitions(now))
    std::cerr << "activeslam_robot: " << line << (stale ? "; commanding zero velocity" : "") << '\n';
  if (stale == was_stale_) return stale;
  was_stale_ = stale;
  if (stale) {
    safety_.reset();
    // Between cycles the stop goes out now, when the timeout passes; in a cycle, the cycle's.
    if (between_cycles) publish_cmd({});
  }
  publish_event(stale ? activeslam::episode_event_t::STALE_INPUT : activeslam::episode_event_t::RESUMED,
                stale ? "SCAN or ODOM older than " + std::to_string(cfg_.stale_timeout_s) + " s: zero velocity"
                      : "fresh SCAN and ODOM again");
  return stale;
}

void RobotController::poll() {
  forward_outputs();
  watch_inputs(now_us_(), true);
}

void RobotController::forward_outputs() {
  std::deque<std::pair<std::string, std::vector<std::uint8_t>>> out;
  {
    std::lock_guard<std::mutex> lock(mu_);
    out.swap(outbox_);
  }
  for (const auto& [channel, bytes] : out) {
    if (channel == cfg_.channels.pose) {
      activeslam::pose_estimate_t m;
      if (m.decode(bytes.data(), 0, static_cast<int>(bytes.size())) > 0) pose_ = m;
    }
    bus_.publish_raw(channel, bytes.data(), bytes.size());
  }
}

void RobotController::cycle() {
  const std::int64_t now = now_us_();
  forward_outputs();
  std::optional<nav::Twist> wish;
  std::int64_t wish_us;
  {
    std::lock_guard<std::mutex> lock(mu_);
    ++stats_.cycles;
    if (stats_.cycles > 1) stats_.period_ms.push_back((now - last_cycle_us_) * 1e-3);
    if (now - next_us_ > period_us_) ++stats_.late_wakeups;
    wish = wish_;
    wish_us = wish_us_;
  }
  const double dt_s = (now - last_cycle_us_) * 1e-6;
  last_cycle_us_ = now;
  next_us_ += period_us_;
  if (next_us_ < now) next_us_ = now;

  const bool stale = watch_inputs(now, false);
  // Zero while the inputs are stale or the latest plan is (SLAM or the planner stuck).
  nav::Twist want;
  const bool plan_stale = wish && (now - wish_us) * 1e-6 > cfg_.plan_timeout_s;
  if (!stale && wish && !plan_stale) want = *wish;
  if (plan_stale && !plan_stale_ && !stale) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      ++stats_.stale_plan_stops;
    }
    publish_event(activeslam::episode_event_t::STALE_INPUT,
                  "no plan for " + std::to_string(cfg_.plan_timeout_s) + " s: zero velocity");
    if (!quiet_) std::cerr << "activeslam_robot: no plan for " << cfg_.plan_timeout_s << " s: zero velocity\n";
  }
  plan_stale_ = plan_stale;
  // Arrived: stand still; a new goal sets it going again.
  if (pose_ && goal_) {
    const bool at = std::hypot(pose_->x_m - goal_->x_m, pose_->y_m - goal_->y_m) <= cfg_.goal_tolerance_m;
    if (at && !arrived_) {
      publish_event(activeslam::episode_event_t::GOAL, "arrived at the goal");
      if (!quiet_) std::cerr << "activeslam_robot: arrived at the goal\n";
    }
    arrived_ = at;
    if (at) want = {};
  }
  const nav::SafetyResult r = stale ? nav::SafetyResult{} : safety_.filter(want, scan_points_R_, dt_s);
  publish_cmd(r.twist);
  if (r.stopped && !estopped_) announce_stop(r.reason);
  estopped_ = r.stopped;

  if ((now - last_save_us_) * 1e-6 >= cfg_.map_save_period_s) {
    last_save_us_ = now;
    post({Job::Kind::kOther, 0, now, [this] {
            try {
              save_map();
            } catch (const std::exception& e) {
              std::cerr << "activeslam_robot: saving the map failed (keeps running): " << e.what() << '\n';
            }
          }});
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
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
  forward_outputs();
  save_map();
  publish_event(activeslam::episode_event_t::SHUTDOWN, "map saved to " + cfg_.map_dir);
  publish_cmd({});  // the last word, after everything else
}

ControlStats RobotController::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stats_;
}

std::string RobotController::summary() const {
  const ControlStats st = stats();
  std::vector<double> jitter_ms;
  for (double p : st.period_ms) jitter_ms.push_back(std::abs(p - period_us_ * 1e-3));
  std::ostringstream o;
  o << "safety loop: " << st.cycles << " control cycles of " << period_us_ * 1e-3 << " ms, period jitter median "
    << report::median(jitter_ms) << " ms, p99 " << report::percentile(jitter_ms, 0.99) << " ms, "
    << st.late_wakeups << " late wake-ups, " << st.emergency_stops << " emergency stops, " << st.stale_plan_stops
    << " stops for a stale plan; planning: " << st.latency_ms.size() << " decisions, latency median "
    << report::median(st.latency_ms) << " ms, p99 " << report::percentile(st.latency_ms, 0.99) << " ms, "
    << st.overruns << " over the period, " << st.scans_skipped << " scans skipped while busy; "
    << bus_.total_dropped() << " bad messages dropped";
  if (!worker_.joinable()) {
    const auto& slam = nav_->slam();
    const auto& planner = nav_->planner();
    o << ", " << slam.out_of_order() + planner.out_of_order() << " out-of-order SCAN/ODOM dropped, "
      << slam.clock_restarts() << " clock restarts, " << slam.initial_poses_ignored() << " INITIAL_POSE ignored";
  }
  o << "; map in " << cfg_.map_dir;
  return o.str();
}

}  // namespace activeslam::node
