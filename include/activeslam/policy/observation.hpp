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
  /// How many control steps back each stacked frame is, newest first (size stack, starting
  /// at 0, increasing); empty: 0, 1, ..., stack - 1. Spaced-out offsets (0, 1, 2, 4, 8) give
  /// a walking person's track over a longer time at the same input size.
  std::vector<int> frame_offsets{};
  bool with_goal = true;          ///< append goal distance and bearing
  double goal_distance_max_m = 8.0;  ///< distance / this, clipped to 1
  /// Older frames re-projected into the current robot frame with the pose given to push():
  /// static obstacles then read the same in every frame and only what moves changes, so
  /// that a walking person's motion is not hidden by the robot's own.
  bool motion_compensated = false;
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
  /// goal distance (0..1), goal bearing (-1..1, bearing / pi)]. X_WR and goal_W may be in
  /// any fixed frame (world, SLAM map). Motion compensation moves the older frames with
  /// X_FR, the robot in a frame that moves smoothly (odometry) where one is given (a SLAM
  /// estimate may jump between particles), and with X_WR otherwise.
  const std::vector<float>& push(const sensors::LaserScan& scan, const Pose2& X_RL,
                                 const Pose2& X_WR, const Vec2& goal_W,
                                 const Pose2* X_FR = nullptr);

 private:
  ObservationParams p_;
  std::vector<int> offsets_;  ///< frame_offsets, or 0..stack-1
  /// The last offsets_.back() + 1 frames: their sectors, or (motion_compensated) their returns
  /// in the fixed frame.
  std::deque<std::vector<float>> frames_;
  std::deque<std::vector<Vec2>> points_F_;
  // One frame's sectors, written to out[0 .. sectors).
  void pool(const std::vector<Vec2>& points_F, const Pose2& X_FR, float* out);
  std::vector<double> scratch_, best_d2_;  // pool()'s, kept to spare allocations
  std::vector<size_t> best_;
  // Each beam's (cos, sin), for the scan geometry they were computed for.
  std::vector<Vec2> beam_dirs_;
  double beam_angle_min_rad_ = 0, beam_increment_rad_ = 0;
  std::vector<float> obs_;
};

namespace detail {
/// atan2(y, x) to within 2.5e-7 rad, by the polynomial the motion-compensated pooling uses
/// for its sector lookup (exposed for observation_test, which checks the bound).
double approx_atan2(double y, double x);
}  // namespace detail

}  // namespace activeslam::policy
