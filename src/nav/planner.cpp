#include "activeslam/nav/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "activeslam/common/config_error.hpp"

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
  const std::vector<float>& obs = builder_.push(in.scan, in.X_RL, in.X_MR, in.goal_M, in.X_OR);
  const auto q = policy_.q_values(obs);
  forward_us_.push_back(
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  Decision d;
  d.q_values.assign(q.begin(), q.end());
  d.action = policy::greedy_action(q);
  const policy::Action& a = policy::action(d.action);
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

std::vector<Vec2> to_map(const std::vector<Vec2>& pts_R, const Pose2& X_MR) {
  std::vector<Vec2> out;
  out.reserve(pts_R.size());
  for (const auto& p : pts_R) out.push_back(X_MR.transform(p));
  return out;
}

}  // namespace

Decision ClassicalPlanner::decide(const PlanInput& in) {
  const Vec2 here{in.X_MR.x, in.X_MR.y};
  const std::vector<Vec2> pts_R = sensors::scan_points(in.scan, in.X_RL, 3.0);
  if (in.map) {
    const std::vector<Vec2> pts_M = to_map(pts_R, in.X_MR);
    if (path_.empty() || ++since_plan_ >= 5 || path_blocked(path_, pts_M, here, 1.5, 0.25)) {
      if (auto p = plan_grid_path(*in.map, here, in.goal_M, grid_, pts_M)) path_ = *p;
      since_plan_ = 0;
    }
  }
  const Vec2 target_M = path_.empty() ? in.goal_M : lookahead_point(path_, here, 0.8);
  Decision d;
  // Slow down on arrival: at full speed the arcs orbit a goal they cannot turn into.
  DwaParams dwa = dwa_;
  dwa.max_speed_mps = std::clamp(0.5 * distance(here, in.goal_M), 0.06, dwa_.max_speed_mps);
  d.twist = dwa_command(pts_R, in.X_MR.inverse().transform(target_M), dwa);
  d.mode = "classical";
  return d;
}

HybridPlanner::HybridPlanner(const std::string& model, const HybridParams& p, const GridPathParams& grid)
    : p_(p), grid_(grid), avoid_(model), builder_(avoid_.card().observation) {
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
}

Decision HybridPlanner::decide(const PlanInput& in) {
  const Vec2 here{in.X_MR.x, in.X_MR.y};
  const std::vector<Vec2> pts_R = sensors::scan_points(in.scan, in.X_RL, 3.0);
  // The avoidance network's frames stay current whichever mode drives.
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<float>& obs = builder_.push(in.scan, in.X_RL, in.X_MR, in.goal_M, in.X_OR);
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
    const double L = std::max(0.3, std::hypot(t.x, t.y));
    const double w = 2.0 * v * std::sin(alpha) / L;
    int best = 0;
    for (int i = 0; i < policy::kNumActions; ++i) {
      const auto& a = policy::kActions[static_cast<size_t>(i)];
      const auto& b = policy::kActions[static_cast<size_t>(best)];
      if (std::abs(a.v_mps - v) + std::abs(a.omega_radps - w) < std::abs(b.v_mps - v) + std::abs(b.omega_radps - w))
        best = i;
    }
    d.action = best;
    d.mode = "hybrid/path";
  }
  const policy::Action& a = policy::action(d.action);
  d.twist = {a.v_mps, a.omega_radps};
  return d;
}

std::unique_ptr<Planner> make_planner(const PlannerParams& p) {
  if (p.mode == "goal_seeker") return std::make_unique<GoalSeekerPlanner>(p.seeker);
  if (p.mode == "d3qn") return std::make_unique<D3qnPlanner>(p.model.empty() ? "d3qn_goal" : p.model);
  if (p.mode == "classical") return std::make_unique<ClassicalPlanner>();
  if (p.mode == "hybrid")
    return std::make_unique<HybridPlanner>(p.model.empty() ? "d3qn_paper" : p.model, p.hybrid);
  throw std::invalid_argument("unknown planner mode '" + p.mode +
                              "' (known: d3qn, hybrid, classical, goal_seeker)");
}

}  // namespace activeslam::nav
