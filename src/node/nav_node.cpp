#include "activeslam/node/nav_node.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

#include "activeslam/bus/channels.hpp"

namespace activeslam::node {

namespace ch = bus::channel;

namespace {
// Sensor time going back this far is a driver that started over, not a late message.
constexpr std::int64_t kClockRestart_us = 1'000'000;

// A message older than the last one handled is old news, unless (with
// accept_clock_restart) its time went back so far that the drivers started over.
bool old_news(std::int64_t utime, std::int64_t last_utime, bool accept_clock_restart) {
  if (utime >= last_utime) return false;
  return !accept_clock_restart || last_utime - utime < kClockRestart_us;
}
}  // namespace

std::unique_ptr<slam::PoseEstimator> make_estimator(const NavParams& p) {
  switch (p.estimator) {
    case slam::EstimatorKind::kRbpf: {
      slam::RbpfParams sp = p.slam;
      sp.X_RL = p.X_RL;
      return std::make_unique<slam::RbpfSlam>(sp, p.seed);
    }
    case slam::EstimatorKind::kDeadReckoning:
      return std::make_unique<slam::DeadReckoningEstimator>(p.odometry_noise);
  }
  throw std::logic_error("make_estimator: an estimator kind without an estimator");
}

// --- SLAM --------------------------------------------------------------------------------

SlamNode::SlamNode(bus::Bus& bus, const NavParams& params)
    : bus_(bus), params_(params), estimator_(make_estimator(params)), movers_(params.X_RL) {
  bus_.subscribe<activeslam::pose_estimate_t>(
      params_.channels.initial_pose, [this](const activeslam::pose_estimate_t& m) {
        // Latched: repeats carry the same utime and change nothing.
        if (initial_pose_utime_ == m.utime) return;
        if (initial_pose_utime_ && params_.initial_pose_once) {
          ++initial_poses_ignored_;
          return;
        }
        initial_pose_utime_ = m.utime;
        estimator_->initialize(bus::pose_of(m));
        movers_.restart(bus::pose_of(m));
      });
  bus_.subscribe<activeslam::laser_scan_t>(params_.channels.scan, [this](const activeslam::laser_scan_t& m) {
    if (!estimator_->initialized() && params_.default_start) {
      estimator_->initialize(*params_.default_start);
      movers_.restart(*params_.default_start);
      initial_pose_utime_ = m.utime;  // a later INITIAL_POSE is a re-start, as any other
    }
    scan_ = m;
    maybe_tick();
  });
  bus_.subscribe<activeslam::odometry_t>(params_.channels.odom, [this](const activeslam::odometry_t& m) {
    odom_ = bus::from_lcm(m);
    maybe_tick();
  });
}

void SlamNode::maybe_tick() {
  if (!scan_ || !odom_ || scan_->utime != odom_->utime || !estimator_->initialized()) return;
  const std::int64_t utime = scan_->utime;
  if (last_pose_msg_ && utime == last_pose_msg_->utime) {
    // The robot repeats a step (its answer may have been lost): the same estimate again,
    // without running the filter twice on one scan.
    bus_.publish(params_.channels.pose, *last_pose_msg_);
    return;
  }
  if (last_pose_msg_ && utime < last_pose_msg_->utime) {
    if (old_news(utime, last_pose_msg_->utime, params_.accept_clock_restart)) {
      ++out_of_order_;
      return;
    }
    ++clock_restarts_;
    // A restarted driver: the map and the estimate carry on from where they were.
    std::cerr << params_.log_prefix << ": SCAN/ODOM time went back "
              << (last_pose_msg_->utime - utime) * 1e-6 << " s: a restarted driver; carrying on\n";
  }
  const bool without_movers =
      params_.slam_without_movers && params_.estimator == slam::EstimatorKind::kRbpf;
  const sensors::LaserScan scan = bus::from_lcm(*scan_);
  const slam::PoseEstimate est = estimator_->update(without_movers ? movers_.filter(scan, *odom_) : scan, *odom_);
  movers_.estimated(est.X_MR, *odom_);
  if (params_.after_slam_update) params_.after_slam_update();
  estimates_.push_back(est);
  last_pose_msg_ = bus::make_pose(utime, est.X_MR, est.covariance, est.num_particles,
                                  est.effective_sample_size);
  bus_.publish(params_.channels.pose, *last_pose_msg_);
  if (const auto* rbpf = dynamic_cast<const slam::RbpfSlam*>(estimator_.get())) {
    const auto& st = rbpf->stats();
    if (st.diverged != slam_diverged_) {
      slam_diverged_ = st.diverged;
      activeslam::episode_event_t e;
      e.utime = utime;
      e.step = static_cast<std::int32_t>(estimates_.size());
      e.type = st.diverged ? activeslam::episode_event_t::SLAM_DIVERGED
                           : activeslam::episode_event_t::SLAM_RECOVERED;
      e.seed = static_cast<std::int64_t>(params_.seed);
      e.world = "";
      e.detail = st.diverged ? st.last_warning : "the scans fit the map again";
      bus_.publish(params_.channels.event, e);
    }
  }
  if (params_.map_rate_hz > 0 &&
      (last_map_utime_ < 0 || utime - last_map_utime_ >= 1e6 / params_.map_rate_hz)) {
    if (auto grid = estimator_->map()) {
      bus_.publish(params_.channels.map, bus::to_lcm(*grid, utime));
      last_map_utime_ = utime;
      if (without_movers) movers_.set_map(std::move(*grid));
    }
  }
}

// --- planner -----------------------------------------------------------------------------

PlannerNode::PlannerNode(bus::Bus& bus, const NavParams& params,
                         std::function<std::int64_t()> wall_clock_utime)
    : bus_(bus),
      params_(params),
      planner_(nav::make_planner(params.planner)),
      inputs_({params.channels.scan, params.channels.odom}, params.stale_timeout_s,
              wall_clock_utime ? wall_clock_utime() : 0),
      clock_(std::move(wall_clock_utime)) {
  bus_.subscribe<activeslam::goal_t>(params_.channels.goal, [this](const activeslam::goal_t& m) {
    if (!goal_ || goal_->utime != m.utime || goal_->x_m != m.x_m || goal_->y_m != m.y_m) {
      goal_ = m;
      planner_->reset();
    }
  });
  bus_.subscribe<activeslam::laser_scan_t>(params_.channels.scan, [this](const activeslam::laser_scan_t& m) {
    inputs_.seen(params_.channels.scan, clock_ ? clock_() : m.utime);
    scan_ = m;
    maybe_tick();
  });
  bus_.subscribe<activeslam::occupancy_grid_t>(params_.channels.map, [this](const activeslam::occupancy_grid_t& m) {
    map_ = bus::from_lcm(m);
  });
  // The planner steers on POSE; odometry feeds the watchdog and the learned policies'
  // motion-compensated frame stack (smooth where the SLAM estimate may jump).
  bus_.subscribe<activeslam::odometry_t>(params_.channels.odom, [this](const activeslam::odometry_t& m) {
    inputs_.seen(params_.channels.odom, clock_ ? clock_() : m.utime);
    odom_.push_back(bus::from_lcm(m));
    if (odom_.size() > 16) odom_.pop_front();
    // Over UDP the step's ODOM may come after its SCAN and POSE; the step waits for it.
    if (m.utime != last_tick_utime_) maybe_tick();
  });
  bus_.subscribe<activeslam::pose_estimate_t>(params_.channels.pose, [this](const activeslam::pose_estimate_t& m) {
    pose_ = m;
    maybe_tick();
  });
  if (params_.planner.sensor == sensors::SensorKind::kCamera) {
    depth_ = std::make_unique<sensors::DepthNet>(params_.depth_model);
    bus_.subscribe<activeslam::camera_image_t>(params_.channels.camera, [this](const activeslam::camera_image_t& m) {
      image_ = m;
      maybe_tick();
    });
  }
  bus_.subscribe<activeslam::episode_event_t>(params_.channels.event, [this](const activeslam::episode_event_t& e) {
    using E = activeslam::episode_event_t;
    if (e.type == E::GOAL || e.type == E::COLLISION || e.type == E::TIMEOUT) episode_over_ = true;
  });
}

void PlannerNode::maybe_tick() {
  if (!scan_ || !pose_ || scan_->utime != pose_->utime) return;
  if (!goal_ && nav::needs_goal(params_.planner.mode)) return;
  if (depth_ && (!image_ || image_->utime != scan_->utime)) return;  // camera mode: its frame too
  const std::int64_t utime = scan_->utime;
  if (utime == last_tick_utime_) {
    // Asked again: the answer may have been lost on the way (UDP). Same answer.
    if (last_cmd_ && params_.publish_cmd_vel) bus_.publish(params_.channels.cmd_vel, *last_cmd_);
    return;
  }
  if (old_news(utime, last_tick_utime_, params_.accept_clock_restart)) {
    ++out_of_order_;
    return;
  }
  // The step's own odometry too: without it the learned policies' frames would be moved with
  // the SLAM pose instead, and the decision would depend on which message came first.
  const Pose2* X_OR = nullptr;
  for (auto it = odom_.rbegin(); it != odom_.rend() && !X_OR; ++it)
    if (it->utime == utime) X_OR = &it->X_OR;
  if (!X_OR) return;
  last_tick_utime_ = utime;
  ++ticks_;
  const sensors::LaserScan scan = bus::from_lcm(*scan_);
  const Vec2 goal_M = goal_ ? Vec2{goal_->x_m, goal_->y_m} : Vec2{};
  nav::PlanInput in{scan, params_.X_RL, bus::pose_of(*pose_), goal_M, map_ ? &*map_ : nullptr, X_OR};
  in.uncertainty.position_std_m = std::sqrt(std::max(0.0, pose_->covariance[0][0] + pose_->covariance[1][1]));
  if (pose_->num_particles > 0)
    in.uncertainty.ess_fraction = pose_->effective_sample_size / pose_->num_particles;
  sensors::LaserScan camera_scan;
  if (depth_) {
    // The camera the frame says it came from; one the network was not trained for is refused.
    const sensors::Camera camera(bus::camera_params_of(*image_));
    depth_->check_camera(camera);
    depth_->predict(bus::from_lcm(*image_), predicted_depth_);
    camera_scan = sensors::pseudo_scan(camera, predicted_depth_, params_.pseudo_scan, utime);
    in.camera_scan = &camera_scan;
    in.X_RC = camera.params().X_RC;
  }
  const nav::Decision d = planner_->decide(in);
  const nav::Twist& t = d.twist;
  activeslam::policy_decision_t p;
  p.utime = utime;
  p.num_q = static_cast<std::int32_t>(d.q_values.size());
  p.q_values = d.q_values;
  p.action = d.action;
  p.v_mps = t.v_mps;
  p.omega_radps = t.omega_radps;
  p.mode = d.mode;
  bus_.publish(params_.channels.policy, p);
  activeslam::velocity_command_t cmd;
  cmd.utime = utime;
  cmd.v_mps = t.v_mps;
  cmd.omega_radps = t.omega_radps;
  if (params_.publish_cmd_vel) bus_.publish(params_.channels.cmd_vel, cmd);
  if (on_command) on_command(cmd, d);
  last_cmd_ = cmd;
}

bool PlannerNode::check_inputs() {
  if (!clock_) return false;
  const std::int64_t now = clock_();
  for (const auto& line : inputs_.transitions(now))
    std::cerr << params_.log_prefix << ": " << line
              << (inputs_.any_stale(now) ? "; commanding zero velocity" : "") << '\n';
  if (!inputs_.any_stale(now)) return false;
  // Before the first tick no command has gone out, so there is nothing to stop; a stop
  // stamped 0 would read as the answer to a simulator's first step.
  if (params_.publish_cmd_vel && last_tick_utime_ >= 0 && now - last_stop_utime_ >= 100000) {
    last_stop_utime_ = now;
    // Stamped with the last sensor time it had, like every command it sends.
    const std::int64_t stamp = last_tick_utime_;
    activeslam::velocity_command_t cmd;
    cmd.utime = stamp;
    cmd.v_mps = 0.0;
    cmd.omega_radps = 0.0;
    bus_.publish(params_.channels.cmd_vel, cmd);
    activeslam::policy_decision_t p;
    p.utime = stamp;
    p.num_q = 0;
    p.action = -1;
    p.v_mps = p.omega_radps = 0.0;
    p.mode = "stale_input";
    bus_.publish(params_.channels.policy, p);
  }
  return true;
}

}  // namespace activeslam::node
