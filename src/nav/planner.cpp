#include "activeslam/nav/planner.hpp"

#include <chrono>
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
  const std::vector<float>& obs = builder_.push(in.scan, in.X_RL, in.X_MR, in.goal_M);
  const auto q = policy_.q_values(obs);
  forward_us_.push_back(
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  Decision d;
  d.q_values.assign(q.begin(), q.end());
  d.action = 0;
  for (int i = 1; i < policy::kNumActions; ++i)
    if (q[static_cast<size_t>(i)] > q[static_cast<size_t>(d.action)]) d.action = i;
  const policy::Action& a = policy::action(d.action);
  d.twist = {a.v_mps, a.omega_radps};
  d.mode = "d3qn";
  return d;
}

std::unique_ptr<Planner> make_planner(const PlannerParams& p) {
  if (p.mode == "goal_seeker") return std::make_unique<GoalSeekerPlanner>(p.seeker);
  if (p.mode == "d3qn") return std::make_unique<D3qnPlanner>(p.model.empty() ? "d3qn_goal" : p.model);
  throw std::invalid_argument("unknown planner mode '" + p.mode + "' (known: d3qn, goal_seeker)");
}

}  // namespace activeslam::nav
