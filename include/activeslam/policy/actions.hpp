#pragma once
// The paper's discrete action space and rewards (Wen et al. 2020, sec. 4.1-4.2), shared by
// training (through the Python binding), evaluation and the robot.

#include <array>

#include "activeslam/common/pose2.hpp"

namespace activeslam::policy {

struct Action {
  double v_mps;
  double omega_radps;
};

/// The ten actions: v in {0.4, 0.2} m/s times omega in {pi/6, pi/12, 0, -pi/12, -pi/6} rad/s,
/// in the paper's order (action 0 = the paper's action 1: 0.4 m/s, pi/6 rad/s).
constexpr int kNumActions = 10;
inline constexpr std::array<Action, kNumActions> kActions{{
    {0.4, kPi / 6}, {0.4, kPi / 12}, {0.4, 0.0}, {0.4, -kPi / 12}, {0.4, -kPi / 6},
    {0.2, kPi / 6}, {0.2, kPi / 12}, {0.2, 0.0}, {0.2, -kPi / 12}, {0.2, -kPi / 6},
}};

/// Throws std::out_of_range for an index outside [0, 10).
const Action& action(int index);

enum class RewardKind {
  kPaper,  ///< r = v cos(omega) dt per step; -10 and the end on collision (sec. 4.2)
  kGoal,   ///< progress toward the goal, a bonus on arrival, the collision penalty
};

struct RewardParams {
  double collision_penalty = -10.0;   ///< the paper's
  double progress_weight = 2.0;       ///< goal: per metre closer to the goal
  double arrival_bonus = 10.0;        ///< goal: on reaching it
  double step_cost = -0.01;           ///< goal: per step, so that dawdling costs
  /// goal: a penalty of clearance_weight * (clearance_safe_m - clearance) per step while the
  /// robot's surface is closer than clearance_safe_m to an obstacle (0 switches it off). The
  /// collision penalty alone arrives too late to teach keeping a margin.
  double clearance_safe_m = 0.3;
  double clearance_weight = 5.0;      ///< per metre inside clearance_safe_m
  /// goal: the same term for walking people, with its own reach (0 weight switches it off).
  /// A person can turn round and walk back at 0.6 m/s, faster than the robot drives and it
  /// cannot stop, so the room to keep from people is wider than from a wall.
  double person_clearance_safe_m = 1.0;
  double person_clearance_weight = 0.0;  ///< per metre inside person_clearance_safe_m
  /// Both rewards, training only: the collision detector fires (the penalty, the end of the
  /// episode) when the robot's surface comes closer than this to an obstacle; 0 is contact.
  /// Like the lidar thresholds of turtlebot3_machine_learning and DRL-robot-navigation, a
  /// margin teaches the policy to leave room for its own errors; evaluation counts contact.
  double collision_margin_m = 0.0;
  /// The same for walking people only (training only; 0: as collision_margin_m). People walk
  /// without looking, so the robot has to keep further from them than from a wall.
  double person_margin_m = 0.0;
};

struct StepOutcome {
  double v_mps = 0.0, omega_radps = 0.0, dt_s = 0.2;
  bool collided = false;
  bool reached_goal = false;
  double goal_distance_before_m = 0.0;
  double goal_distance_after_m = 0.0;
  double clearance_m = 1e9;           ///< robot surface to the nearest obstacle, after the step
  double person_clearance_m = 1e9;    ///< the same to the nearest person
};

double reward(RewardKind kind, const StepOutcome& s, const RewardParams& p = {});

/// Throws std::invalid_argument naming the field and value if a margin, reach or clearance
/// weight is negative or not finite (a negative weight would reward closing in).
void validate_reward_params(const RewardParams& p);

}  // namespace activeslam::policy
