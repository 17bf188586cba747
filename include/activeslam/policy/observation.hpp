#pragma once
// What the learned policy sees: the lidar min-pooled into sectors and normalised, a few
// stacked past frames, and (for the goal-directed policy) the goal's distance and bearing in
// the robot frame. One implementation for training (through the Python binding), evaluation
// and the robot, so that deployment sees exactly what training saw.

#include <deque>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/sensors/lidar.hpp"

namespace activeslam::policy {

struct ObservationParams {
  int sectors = 24;               ///< equal sectors over 360 deg, sector 0 starting behind (-pi)
  double clip_range_m = 3.5;      ///< ranges are clipped here and divided by it: 0 near, 1 far
  int stack = 3;                  ///< frames, newest first
  bool with_goal = true;          ///< append goal distance and bearing
  double goal_distance_max_m = 8.0;  ///< distance / this, clipped to 1
};

class ObservationBuilder {
 public:
  /// Throws std::invalid_argument on settings that make no observation.
  explicit ObservationBuilder(const ObservationParams& params = {});

  /// Number of floats in an observation.
  int size() const;
  const ObservationParams& params() const { return p_; }

  /// Forgets past frames: the next push() fills the whole stack with its frame.
  void reset();

  /// Min-pools one scan (laser frame, mounted at X_RL) into sectors of the robot frame:
  /// +inf (no return) counts as clip_range_m, -inf (too close) as 0, NaN beams are skipped,
  /// a sector without any valid beam reads clip_range_m.
  std::vector<float> sectors(const sensors::LaserScan& scan, const Pose2& X_RL = {}) const;

  /// Adds a frame and returns the observation: [newest sectors, ..., oldest sectors,
  /// goal distance (0..1), goal bearing (-1..1, bearing / pi)].
  const std::vector<float>& push(const sensors::LaserScan& scan, const Pose2& X_RL,
                                 const Pose2& X_WR, const Vec2& goal_W);

 private:
  ObservationParams p_;
  std::deque<std::vector<float>> frames_;
  std::vector<float> obs_;
};

}  // namespace activeslam::policy
