#pragma once
// What a planner is to the navigation stack: each control step it gets the scan, the pose
// estimate and the goal (what a real robot has; never ground truth) and decides a velocity.
// The modes of activeslam_run are implementations of this interface.

#include <memory>
#include <string>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/nav/goal_seeker.hpp"
#include "activeslam/policy/observation.hpp"
#include "activeslam/policy/q_policy.hpp"
#include "activeslam/sensors/lidar.hpp"

namespace activeslam::nav {

struct PlanInput {
  const sensors::LaserScan& scan;  ///< laser frame
  Pose2 X_RL;                      ///< the lidar's mount in base_link
  Pose2 X_MR;                      ///< the robot's pose estimate in the map frame
  Vec2 goal_M;                     ///< the goal in the map frame
};

struct Decision {
  Twist twist;
  int action = -1;            ///< index into policy::kActions; -1 for a continuous command
  std::string mode;           ///< what decided: "goal_seeker", "d3qn", ...
  std::vector<float> q_values;  ///< the network's, when one decided
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual Decision decide(const PlanInput& in) = 0;
  /// A new goal or episode: forget what was committed to (stacked frames, directions).
  virtual void reset() = 0;
  /// Network forward times so far, µs (empty for planners without a network).
  const std::vector<double>& forward_us() const { return forward_us_; }

 protected:
  std::vector<double> forward_us_;
};

/// The reactive goal seeker (nav::GoalSeeker).
class GoalSeekerPlanner : public Planner {
 public:
  explicit GoalSeekerPlanner(const GoalSeekerParams& p = {}) : seeker_(p) {}
  Decision decide(const PlanInput& in) override;
  void reset() override { seeker_.reset(); }

 private:
  GoalSeeker seeker_;
};

/// The goal-directed D3QN end to end: the observation the network was trained on (built by
/// policy::ObservationBuilder with the card's settings, here on the pose estimate) and the
/// greedy action. Throws ConfigError for a bad model or one not trained on the goal reward.
class D3qnPlanner : public Planner {
 public:
  explicit D3qnPlanner(const std::string& model_path);
  Decision decide(const PlanInput& in) override;
  void reset() override { builder_.reset(); }
  const policy::ModelCard& card() const { return policy_.card(); }

 private:
  policy::QPolicy policy_;
  policy::ObservationBuilder builder_;
};

struct PlannerParams {
  std::string mode = "goal_seeker";  ///< d3qn | goal_seeker
  std::string model;          ///< for d3qn; empty: models/d3qn_goal
  GoalSeekerParams seeker;
};

/// Throws std::invalid_argument for an unknown mode, ConfigError for a bad model.
std::unique_ptr<Planner> make_planner(const PlannerParams& p);

}  // namespace activeslam::nav
