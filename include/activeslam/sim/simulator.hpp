#pragma once
// Deterministic planar simulator of a Turtlebot2 in a room (Box2D 2.4 inside; no Box2D
// type crosses this header). One step() is one control period: the command is held for
// `substeps` physics steps, people walk their paths, then odometry and a scan are taken.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/sensors/camera.hpp"
#include "activeslam/sensors/lidar.hpp"
#include "activeslam/sensors/odometry.hpp"
#include "activeslam/sim/world_spec.hpp"
#include "activeslam/sim/world_validate.hpp"

namespace activeslam::sim {

struct VelocityCommand {
  double v_mps = 0.0;        ///< forward, clamped to +-max_speed_mps
  double omega_radps = 0.0;  ///< counter-clockwise, clamped to +-max_yaw_rate_radps
};

enum class Outcome { kRunning, kGoal, kCollision, kTimeout };
const char* to_string(Outcome o);

struct ObstaclePose {
  int index = 0;             ///< into WorldSpec::obstacles
  ObstacleType type = ObstacleType::kCylinder;
  Pose2 X_WO;
};

/// Evaluation-only truth: SLAM and planners must never read it.
struct GroundTruth {
  std::int64_t utime = 0;    ///< µs since the episode started
  Pose2 X_WR;                ///< robot in world
  double v_mps = 0.0;        ///< velocity actually applied (after limits)
  double omega_radps = 0.0;
  std::vector<ObstaclePose> obstacles;
};

/// What happened in the last step.
struct StepResult {
  int step = 0;              ///< control steps taken so far (1 after the first step)
  double t_s = 0.0;          ///< simulated time
  Outcome outcome = Outcome::kRunning;
  std::string collided_with; ///< e.g. "obstacles[2] (box)" when outcome is kCollision
  bool done() const { return outcome != Outcome::kRunning; }
};

class Simulator : public sensors::RayCaster, public sensors::SurfaceCaster {
 public:
  /// Validates the world (validate_world) and starts an episode seeded with `seed`.
  Simulator(const WorldSpec& world, std::uint64_t seed);
  ~Simulator() override;
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Starts a new episode of the same world: robot at its start, people at their offsets,
  /// odometry at the identity, every random stream re-seeded from `seed`.
  void reset(std::uint64_t seed);

  /// Advances one control period. Throws std::invalid_argument on a non-finite command and
  /// std::logic_error when the episode is already over.
  const StepResult& step(const VelocityCommand& cmd);

  /// Whether reaching the goal ends the episode (default true). The paper's obstacle-
  /// avoidance task has no goal: with its reward an episode runs to collision or max_steps.
  void set_goal_ends_episode(bool ends);

  const WorldSpec& world() const;
  const StepResult& last_result() const;
  const GroundTruth& ground_truth() const;
  const sensors::LaserScan& scan() const;
  const sensors::OdometryReading& odometry() const;

  /// Distance between the robot's surface and the nearest other surface, m.
  double clearance_m() const;
  /// The same to the nearest walking person's surface; +inf without people.
  double person_clearance_m() const;

  /// Closest hit along a ray through the Box2D world, ignoring the robot; +inf for none.
  double cast_ray(const Vec2& origin, double dir_x, double dir_y,
                  double max_range_m) const override;

  /// Every surface along a ray (people included, the robot not), nearest first: the camera's.
  void cast_all(const Vec2& origin, double dir_x, double dir_y, double max_range_m,
                std::vector<sensors::SurfaceHit>& hits) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace activeslam::sim
