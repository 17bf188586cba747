#include "activeslam/nav/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "activeslam/common/config_error.hpp"
#include "activeslam/common/footprint.hpp"

namespace activeslam::nav {

Decision GoalSeekerPlanner::decide(const PlanInput& in) {
  Decision d;
  d.twist = seeker_.command(in.X_MR, in.goal_M, in.scan, in.X_RL);
  d.mode = "goal_seeker";
  return d;
}

D3qnPlanner::D3qnPlanner(const std::string& model_path)
    : policy_(model_path), builder_(policy_.card().observation) {
  if (policy_.card().reward != policy::RewardKind::kGoal || !policy_.card().observation.with_goal)
    throw ConfigError(policy_.card().card_path, "reward",
                      "the d3qn mode needs a goal-directed network (reward: goal, with_goal: "
                      "true); " + policy_.card().name + " was trained without the goal");
}

Decision D3qnPlanner::decide(const PlanInput& in) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool camera = policy_.card().sensor == sensors::SensorKind::kCamera;
  if (camera && !in.camera_scan)
    throw std::logic_error("D3qnPlanner: " + policy_.card().name +
                           " was trained on the camera, and no camera pseudo-scan came with the input");
  const std::vector<float>& obs = camera
      ? builder_.push(*in.camera_scan, in.X_RC, in.X_MR, in.goal_M, in.X_OR)
      : builder_.push(in.scan, in.X_RL, in.X_MR, in.goal_M, in.X_OR);
  const auto q = policy_.q_values(obs);
  forward_us_.push_back(
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  Decision d;
  d.q_values.assign(q.begin(), q.end());
  d.action = policy::greedy_action(q);
  const policy::Action& a = policy_.card().action(d.action);  // the card's table
  d.twist = {a.v_mps, a.omega_radps};
  d.mode = "d3qn";
  return d;
}

namespace {

// Whether any point lies within `half_width_m` of the path's first `length_m`.
bool path_blocked(const std::vector<Vec2>& path, const std::vector<Vec2>& pts_M, const Vec2& from,
                  double length_m, double half_width_m) {
  double run = 0;
  Vec2 prev = from;
  for (const auto& q : path) {
    run += distance(prev, q);
    prev = q;
    if (run > length_m) break;
    for (const auto& p : pts_M)
      if (distance(p, q) < half_width_m) return true;
  }
  return false;
}

constexpr double kRolloutStep_s = 0.2;  // one control period

std::vector<Vec2> to_map(const std::vector<Vec2>& pts_R, const Pose2& X_MR) {
  std::vector<Vec2> out;
  out.reserve(pts_R.size());
  for (const auto& p : pts_R) out.push_back(X_MR.transform(p));
  return out;
}

// The scan's returns, in the map frame, less those of moving tracks: what stays put. The
// moving ones are checked where they will be instead.
std::vector<Vec2> still_points_M(const std::vector<Vec2>& pts_R, const Pose2& X_MR,
                                 const ObstacleTracker& tracker) {
  std::vector<Vec2> still_M;
  for (const auto& q : pts_R) {
    const Vec2 q_M = X_MR.transform(q);
    bool on_mover = false;
    for (const auto& t : tracker.tracks())
      if (t.moving)
        for (const auto& m : t.points_M) on_mover = on_mover || distance(m, q_M) < 0.05;
    if (!on_mover) still_M.push_back(q_M);
  }
  return still_M;
}

constexpr double kBackupStep_m = 0.05;

// Whether backing straight up run_m (checked every kBackupStep_m up to run_m) keeps
// the robot farther than the DWA's keep distance from every scan point (robot frame).
bool backup_clear(const std::vector<Vec2>& pts_R, const DwaParams& p, double run_m) {
  const double keep = still_keep_distance_m(pts_R, p);
  for (double s = kBackupStep_m; s <= run_m + 1e-9; s += kBackupStep_m)
    if (!(nearest_distance_m(pts_R, -s, 0.0) > keep)) return false;
  return true;
}

}  // namespace

Decision ClassicalPlanner::decide(const PlanInput& in) {
  const Vec2 here{in.X_MR.x, in.X_MR.y};
  const std::vector<Vec2> pts_R = sensors::scan_points(in.scan, in.X_RL, 3.0);
  if (p_.track_moving) tracker_.update(in.scan, in.X_RL, in.X_MR, in.map);
  const std::vector<Vec2> pts_M = to_map(pts_R, in.X_MR);
  std::vector<MoverPrediction> walkers;
  for (const auto& t : tracker_.tracks())
    if (t.moving && t.has_velocity) walkers.push_back({t.centre_M, t.velocity_M_mps});
  if (in.map) {
    if (path_.empty() || ++since_plan_ >= 5 || path_blocked(path_, pts_M, here, 1.5, 0.25)) {
      if (auto p = plan_grid_path(*in.map, here, in.goal_M, p_.grid, pts_M, walkers, path_)) path_ = *p;
      since_plan_ = 0;
    }
  }
  const Vec2 target_M = path_.empty() ? in.goal_M
                                      : visible_lookahead_point(path_, here, 0.8, pts_M, p_.dwa.robot_radius_m, 0.4);
  Decision d;
  d.mode = "classical";
  const bool movers = p_.track_moving && std::any_of(tracker_.tracks().begin(), tracker_.tracks().end(),
                                                     [](const TrackedObstacle& t) { return t.moving; });
  if (p_.stuck_window_s > 0) {
    const int64_t now = in.scan.utime, window_us = std::llround(p_.stuck_window_s * 1e6);
    if (movers) recent_.clear();  // waiting for a person to pass is progress too
    const Twist backup{-p_.backup_speed_mps, 0.0};
    if (backup_until_utime_ > now) {
      if (!movers && backup_clear(pts_R, p_.dwa, p_.backup_speed_mps * (backup_until_utime_ - now) * 1e-6)) {
        d.twist = backup;
        return d;
      }
      backup_until_utime_ = 0;
    }
    if (!movers) {
      // Keep one position from at or before the window's start: the check spans all of it.
      while (recent_.size() > 1 && recent_[1].first <= now - window_us) recent_.pop_front();
      const bool spans = !recent_.empty() && recent_.front().first <= now - window_us;
      recent_.emplace_back(now, here);
      if (spans && std::all_of(recent_.begin(), recent_.end(), [&](const auto& r) {
            return distance(r.second, here) < p_.stuck_progress_m;
          })) {
        backup_until_utime_ = now + std::llround(p_.backup_s * 1e6);
        recent_.clear();
        path_.clear();
        if (backup_clear(pts_R, p_.dwa, kBackupStep_m)) {
          d.twist = backup;
          return d;
        }
        backup_until_utime_ = 0;
      }
    }
  }
  // Slow down on arrival: at full speed the arcs orbit a goal they cannot turn into.
  DwaParams dwa = p_.dwa;
  if (!p_.wait_in_walkers_way)
    for (const auto& wk : walkers) {
      const double speed = std::hypot(wk.velocity_M_mps.x, wk.velocity_M_mps.y);
      const double ux = wk.velocity_M_mps.x / speed, uy = wk.velocity_M_mps.y / speed;
      const double ax = here.x - wk.position_M.x, ay = here.y - wk.position_M.y;
      if (ax * ux + ay * uy > 0 && std::abs(ay * ux - ax * uy) < p_.grid.mover_band_m) dwa.wait_for_movers = false;
    }
  dwa.max_speed_mps = std::clamp(0.5 * distance(here, in.goal_M), std::min(0.06, p_.dwa.max_speed_mps), p_.dwa.max_speed_mps);
  const Pose2 X_RM = in.X_MR.inverse();
  std::vector<Vec2> still_R = pts_R;
  MovingObstacles moving;
  if (movers) {
    still_R.clear();
    for (const auto& q : still_points_M(pts_R, in.X_MR, tracker_)) still_R.push_back(X_RM.transform(q));
    const int steps = std::max(1, static_cast<int>(std::lround(std::max(dwa.horizon_s, dwa.moving_horizon_s) / dwa.sim_dt_s)));
    const std::vector<Vec2> now_M = tracker_.predicted_points({0.0});
    for (int k = 1; k <= steps; ++k) {
      moving.points_R.emplace_back();
      for (const auto& q : tracker_.predicted_points({k * dwa.sim_dt_s}))
        moving.points_R.back().push_back(X_RM.transform(q));
      if (k * dwa.sim_dt_s <= p_.moving_hold_s + 1e-9)
        for (const auto& q : now_M) moving.points_R.back().push_back(X_RM.transform(q));
    }
  }
  d.twist = dwa_command(still_R, X_RM.transform(target_M), dwa, moving);
  return d;
}

HybridPlanner::HybridPlanner(const std::string& model, const HybridParams& p, const GridPathParams& grid)
    : p_(p), grid_(grid), avoid_(model), builder_(avoid_.card().observation), tracker_(p.tracker) {
  if (!(p.check_horizon_s >= 0 && p.robot_radius_m > 0 && p.safety_margin_m >= 0))
    throw std::invalid_argument("hybrid: check_horizon_s and safety_margin_m must be >= 0 and "
                                "robot_radius_m > 0");
  if (!(p.clear_distance_m >= p.avoid_distance_m))
    throw std::invalid_argument("hybrid: the hand-back distance (" + std::to_string(p.clear_distance_m) +
                                " m) must not be below the hand-over distance (" +
                                std::to_string(p.avoid_distance_m) + " m)");
  if (avoid_.card().observation.with_goal)
    throw ConfigError(avoid_.card().card_path, "observation.with_goal",
                      "the hybrid mode's avoidance network sees no goal (the paper reward); " +
                          avoid_.card().name + " expects one");
}

void HybridPlanner::reset() {
  path_.clear();
  since_plan_ = 1 << 20;
  avoiding_ = false;
  builder_.reset();
  tracker_.reset();
}

Decision HybridPlanner::decide(const PlanInput& in) {
  const Vec2 here{in.X_MR.x, in.X_MR.y};
  const std::vector<Vec2> pts_R = sensors::scan_points(in.scan, in.X_RL, 3.0);
  // The avoidance network's frames stay current whichever mode drives.
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<float>& obs = builder_.push(in.scan, in.X_RL, in.X_MR, in.goal_M, in.X_OR);
  tracker_.update(in.scan, in.X_RL, in.X_MR, in.map);
  double ahead = std::numeric_limits<double>::infinity();
  for (const auto& q : pts_R)
    if (std::abs(std::atan2(q.y, q.x)) < p_.avoid_half_angle_rad) ahead = std::min(ahead, std::hypot(q.x, q.y));
  avoiding_ = avoiding_ ? ahead < p_.clear_distance_m : ahead < p_.avoid_distance_m;
  Decision d;
  if (avoiding_) {
    const auto q = avoid_.q_values(obs);
    forward_us_.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    d.q_values.assign(q.begin(), q.end());
    d.action = policy::greedy_action(q);
    const policy::Action& a = avoid_.card().action(d.action);  // the network's card's table
    d.twist = {a.v_mps, a.omega_radps};
    d.mode = "hybrid/avoid";
    since_plan_ = 1 << 20;  // back on the path, plan afresh from wherever avoiding led
  } else {
    if (in.map) {
      const std::vector<Vec2> pts_M = to_map(pts_R, in.X_MR);
      if (path_.empty() || ++since_plan_ >= p_.replan_steps || path_blocked(path_, pts_M, here, 1.5, 0.25)) {
        if (auto p = plan_grid_path(*in.map, here, in.goal_M, grid_, pts_M)) path_ = *p;
        since_plan_ = 0;
      }
    }
    const Vec2 target_M = path_.empty() ? in.goal_M : lookahead_point(path_, here, p_.lookahead_m);
    const Vec2 t = in.X_MR.inverse().transform(target_M);
    // Pure pursuit's turn rate for the slower speed when the target is off to the side, then
    // the paper's action nearest to it.
    const double alpha = std::atan2(t.y, t.x);
    const double v = std::abs(alpha) > 0.8 ? 0.2 : 0.4;
    // A far target (no map yet: the goal itself) is pursued as if at the lookahead, or the
    // turn rate for a goal off to the side would round to going straight.
    const double L = std::clamp(std::hypot(t.x, t.y), 0.3, p_.lookahead_m);
    const double w = 2.0 * v * std::sin(alpha) / L;
    d.action = safe_action(in.X_MR, pts_R, v, w);
    const policy::Action& a = policy::kActions[static_cast<size_t>(d.action)];  // the paper's ten
    d.twist = {a.v_mps, a.omega_radps};
    d.mode = "hybrid/path";
  }
  return d;
}

int HybridPlanner::safe_action(const Pose2& X_MR, const std::vector<Vec2>& pts_R, double v,
                               double w) const {
  auto gap = [&](int i) {
    const auto& a = policy::kActions[static_cast<size_t>(i)];
    return std::abs(a.v_mps - v) + std::abs(a.omega_radps - w);
  };
  std::vector<int> order(policy::kNumActions);
  for (int i = 0; i < policy::kNumActions; ++i) order[static_cast<size_t>(i)] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return gap(a) < gap(b); });
  if (!(p_.check_horizon_s > 0)) return order.front();

  const std::vector<Vec2> still_M = still_points_M(pts_R, X_MR, tracker_);
  std::vector<double> times_s;
  std::vector<std::vector<Vec2>> movers_M;  // at each moment of the rollout
  for (double t = kRolloutStep_s; t <= p_.check_horizon_s + 1e-9; t += kRolloutStep_s) {
    times_s.push_back(t);
    movers_M.push_back(tracker_.predicted_points({t}));
  }
  const double need = p_.robot_radius_m + p_.safety_margin_m;
  int best = order.front();
  double best_clear = -1;
  for (int i : order) {
    const auto& a = policy::kActions[static_cast<size_t>(i)];
    double clear = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < times_s.size(); ++k) {
      const double t = times_s[k];
      // The unicycle's arc, exact for a held action.
      const double th = X_MR.yaw + a.omega_radps * t;
      const Vec2 c = std::abs(a.omega_radps) < 1e-9
                         ? Vec2{X_MR.x + a.v_mps * t * std::cos(X_MR.yaw), X_MR.y + a.v_mps * t * std::sin(X_MR.yaw)}
                         : Vec2{X_MR.x + a.v_mps / a.omega_radps * (std::sin(th) - std::sin(X_MR.yaw)),
                                X_MR.y - a.v_mps / a.omega_radps * (std::cos(th) - std::cos(X_MR.yaw))};
      for (const auto& q : still_M) clear = std::min(clear, distance(c, q));
      for (const auto& q : movers_M[k]) clear = std::min(clear, distance(c, q));
    }
    if (clear >= need) return i;  // the nearest to pure pursuit that keeps clear
    if (clear > best_clear + 1e-9) {
      best_clear = clear;
      best = i;
    }
  }
  return best;  // nothing keeps clear for the whole horizon: the one that stays farthest
}

ExplorePlanner::ExplorePlanner(const ExploreParams& p, std::unique_ptr<Planner> drive)
    : p_(p), drive_(std::move(drive)), explorer_(p.explorer) {}

void ExplorePlanner::reset() {
  drive_->reset();
  explorer_.reset();
  target_.reset();
  home_.reset();
  blacklist_.clear();
  since_choice_ = 1 << 20;
  since_progress_ = 0;
  empty_steps_ = 0;
  choices_ = loop_closures_ = 0;
  going_home_ = finished_ = false;
}

void ExplorePlanner::choose(const PlanInput& in, const Vec2& here) {
  since_choice_ = 0;
  const auto next = explorer_.choose(*in.map, here, in.uncertainty, blacklist_, p_.blacklist_radius_m,
                                     target_ ? std::optional<Vec2>(target_->viewpoint_M) : std::nullopt);
  if (!next) {
    target_.reset();
    if (++empty_steps_ >= p_.empty_steps_to_finish) {
      going_home_ = p_.return_home;
      finished_ = !p_.return_home;
      drive_->goal_changed();
    }
    return;
  }
  empty_steps_ = 0;
  if (!target_ || distance(target_->viewpoint_M, next->viewpoint_M) > p_.reached_m) {
    drive_->goal_changed();
    best_distance_m_ = distance(here, next->viewpoint_M);
    since_progress_ = 0;
    ++choices_;
    loop_closures_ += next->loop_closure;
  }
  target_ = next;
}

Decision ExplorePlanner::decide(const PlanInput& in) {
  const Vec2 here{in.X_MR.x, in.X_MR.y};
  if (!home_) home_ = here;
  explorer_.observe(here);
  if (going_home_ && distance(here, *home_) < p_.reached_m) finished_ = true;
  Decision d;
  d.mode = "explore";
  if (finished_) return d;  // stands still
  if (in.map && !going_home_) {
    if (target_) {
      // A viewpoint the drive cannot get nearer to (behind a person, a gap the map shows
      // wider than it is) is given up on.
      const double to_go = distance(here, target_->viewpoint_M);
      if (to_go < best_distance_m_ - p_.progress_m) {
        best_distance_m_ = to_go;
        since_progress_ = 0;
      } else if (++since_progress_ >= p_.stuck_steps) {
        blacklist_.push_back(target_->viewpoint_M);
        target_.reset();
      }
    }
    const bool reached = target_ && distance(here, target_->viewpoint_M) < p_.reached_m;
    // A frontier still there once its viewpoint is reached is one the lidar cannot clear
    // from there (a sliver behind a leg of furniture): not that viewpoint again.
    if (reached) {
      blacklist_.push_back(target_->viewpoint_M);
      target_.reset();
    }
    if (!target_ || ++since_choice_ >= p_.choose_steps) choose(in, here);
  }
  if (!target_ && !going_home_) {
    // Nothing to drive to yet: turning in place shows the lidar the rest of the room.
    d.twist = {0.0, p_.spin_radps};
    return d;
  }
  PlanInput to_viewpoint = in;
  to_viewpoint.goal_M = going_home_ ? *home_ : target_->viewpoint_M;
  return drive_->decide(to_viewpoint);
}

std::string default_model(PlannerMode mode, sensors::SensorKind sensor) {
  switch (mode) {
    case PlannerMode::kD3qn: return sensor == sensors::SensorKind::kCamera ? "d3qn_camera" : "d3qn_goal";
    case PlannerMode::kHybrid: return kHybridDefaultModel;
    case PlannerMode::kExplore:  // the drive's network: default_model(explore.drive, sensor)
    case PlannerMode::kClassical:
    case PlannerMode::kGoalSeeker: break;
  }
  return "";
}

std::unique_ptr<Planner> make_planner(const PlannerParams& p) {
  if (!(p.robot_radius_m > 0 && p.robot_radius_m <= kMaxRobotRadius_m))
    throw std::invalid_argument("planner: robot_radius_m must be in (0, " + std::to_string(kMaxRobotRadius_m) +
                                "] m, not " + std::to_string(p.robot_radius_m));
  if (!(p.max_speed_mps > 0 && p.max_yaw_rate_radps > 0))
    throw std::invalid_argument("planner: max_speed_mps and max_yaw_rate_radps must be > 0, not " +
                                std::to_string(p.max_speed_mps) + " and " + std::to_string(p.max_yaw_rate_radps));
  const std::string model = p.model.empty() ? default_model(p.mode, p.sensor) : p.model;
  if (p.sensor == sensors::SensorKind::kCamera) {
    if (p.mode != PlannerMode::kD3qn)
      throw std::invalid_argument(std::string("the camera sensor drives the d3qn mode only (a network trained on "
                                  "pseudo-scans), not '") + to_string(p.mode) + "'");
    auto planner = std::make_unique<D3qnPlanner>(model);
    if (planner->card().sensor != sensors::SensorKind::kCamera)
      throw ConfigError(planner->card().card_path, "observation.sensor",
                        planner->card().name + " was trained on the " + to_string(planner->card().sensor) +
                            "; camera mode needs a camera-trained network such as d3qn_camera");
    return planner;
  }
  // The footprint. A*'s lethal band keeps its margin over the radius (its default is the
  // default radius's, the DWA's).
  const double r = p.robot_radius_m;
  GridPathParams grid;
  grid.lethal_m += r - DwaParams{}.robot_radius_m;
  switch (p.mode) {
    case PlannerMode::kGoalSeeker: {
      GoalSeekerParams seeker = p.seeker;
      seeker.robot_radius_m = r;
      seeker.max_speed_mps = std::min(seeker.max_speed_mps, p.max_speed_mps);
      seeker.max_yaw_rate_radps = std::min(seeker.max_yaw_rate_radps, p.max_yaw_rate_radps);
      return std::make_unique<GoalSeekerPlanner>(seeker);
    }
    case PlannerMode::kD3qn: {
      auto planner = std::make_unique<D3qnPlanner>(model);
      if (planner->card().sensor != sensors::SensorKind::kLidar)
        throw ConfigError(planner->card().card_path, "observation.sensor",
                          planner->card().name + " was trained on the " + to_string(planner->card().sensor) +
                              "; run it with --sensor " + to_string(planner->card().sensor));
      return planner;
    }
    case PlannerMode::kClassical: {
      ClassicalParams classical;
      DwaParams& dwa = classical.dwa;
      dwa.robot_radius_m = r;
      dwa.max_speed_mps = std::min(dwa.max_speed_mps, p.max_speed_mps);
      dwa.max_yaw_rate_radps = std::min(dwa.max_yaw_rate_radps, p.max_yaw_rate_radps);
      dwa.escape_max_speed_mps = std::min(dwa.escape_max_speed_mps, p.max_speed_mps);
      dwa.escape_max_yaw_rate_radps = std::min(dwa.escape_max_yaw_rate_radps, p.max_yaw_rate_radps);
      dwa.escape_reverse_speed_mps = std::min(dwa.escape_reverse_speed_mps, p.max_speed_mps);
      classical.grid = grid;
      return std::make_unique<ClassicalPlanner>(classical);
    }
    case PlannerMode::kHybrid: {
      HybridParams hybrid = p.hybrid;
      hybrid.robot_radius_m = r;
      return std::make_unique<HybridPlanner>(model, hybrid, grid);
    }
    case PlannerMode::kExplore: {
      if (p.explore.drive != PlannerMode::kHybrid && p.explore.drive != PlannerMode::kClassical)
        throw std::invalid_argument(std::string("explore mode drives with hybrid or classical, not '") +
                                    to_string(p.explore.drive) + "'");
      PlannerParams drive = p;
      drive.mode = p.explore.drive;
      ExploreParams explore = p.explore;
      explore.explorer.robot_radius_m = r;
      return std::make_unique<ExplorePlanner>(explore, make_planner(drive));
    }
  }
  throw std::logic_error("make_planner: a planner mode without a planner");
}

}  // namespace activeslam::nav
