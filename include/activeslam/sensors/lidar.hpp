#pragma once
// Raycast 2D lidar modelled on the Slamtec Rplidar A2 (360 deg, 0.15-12 m).
// The lidar knows nothing of the physics engine: it asks a RayCaster for the true
// distance along each beam and adds the sensor's imperfections.

#include <cstdint>
#include <limits>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/common/rng.hpp"

namespace activeslam::sensors {

/// Lidar settings; the `lidar:` block of a world file.
struct LidarParams {
  int beams = 360;                 ///< beams per revolution, >= 1
  double range_min_m = 0.15;       ///< closer returns are reported as -inf (REP-117)
  double range_max_m = 12.0;       ///< farther or missing returns are +inf (REP-117)
  double noise_std_m = 0.01;       ///< std of additive Gaussian range noise
  double dropout_prob = 0.0;       ///< probability that a beam returns nothing (+inf)
  double angle_noise_std_rad = 0.0;  ///< std of a Gaussian error in each beam's true direction
                                   ///< (the reported angles stay nominal: an encoder error)
  Pose2 X_RL{};                    ///< lidar mount pose in the robot (base_link) frame
};

/// One revolution, with the fields of ROS sensor_msgs/LaserScan.
/// Beam i points at angle_min_rad + i * angle_increment_rad in the laser frame.
struct LaserScan {
  std::int64_t utime = 0;          ///< µs since the episode started
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  std::vector<float> ranges_m;     ///< +inf: no return; -inf: closer than range_min
};

/// Gives the distance from `origin` along the unit direction (dir_x, dir_y) to the closest
/// surface within max_range_m, or +inf if there is none. Must ignore the robot's own body.
class RayCaster {
 public:
  virtual ~RayCaster() = default;
  virtual double cast_ray(const Vec2& origin, double dir_x, double dir_y,
                          double max_range_m) const = 0;
};

class Lidar {
 public:
  /// Throws std::invalid_argument on settings that make no sensor.
  explicit Lidar(const LidarParams& params);

  const LidarParams& params() const { return params_; }

  /// Angle of beam i in the laser frame. A full revolution spaced 2*pi/N, starting at -pi.
  double beam_angle_rad(int i) const { return angle_min_rad_ + i * angle_increment_rad_; }

  /// Scans from robot pose X_WR. Draws exactly two random numbers per beam, hit or miss,
  /// so the noise sequence does not depend on the geometry, and a third, the angle error,
  /// only when angle_noise_std_rad > 0.
  LaserScan scan(const Pose2& X_WR, const RayCaster& caster, Rng& rng,
                 std::int64_t utime) const;

  /// Scans into an existing message to avoid reallocating in the control loop.
  void scan_into(const Pose2& X_WR, const RayCaster& caster, Rng& rng, std::int64_t utime,
                 LaserScan& out) const;

 private:
  LidarParams params_;
  double angle_min_rad_;
  double angle_increment_rad_;
  std::vector<double> cos_, sin_;  // beam directions in the laser frame
};

/// Beam endpoints in the robot frame, the laser mounted at X_RL. No return (+inf) and NaN
/// beams are left out, as are returns beyond max_range_m; too close (-inf) counts as an
/// obstacle at range_min_m: something right at the sensor.
std::vector<Vec2> scan_points(const LaserScan& scan, const Pose2& X_RL,
                              double max_range_m = std::numeric_limits<double>::infinity());

}  // namespace activeslam::sensors
