#pragma once
// Wheel odometry with the odometry motion model of Thrun, Burgard and Fox,
// Probabilistic Robotics (2005), Table 5.6: each true increment is split into
// rotation-translation-rotation and every part is perturbed with a variance that grows
// with the motion, so the odometry pose drifts from the truth as a real Kobuki's does.

#include <array>
#include <cstdint>

#include "activeslam/common/pose2.hpp"
#include "activeslam/common/rng.hpp"

namespace activeslam::sensors {

/// The `odometry:` block of a world file.
struct OdometryParams {
  /// Variance weights, dimensionless:
  ///   var(rot1)  = a1*rot1^2 + a2*trans^2
  ///   var(trans) = a3*trans^2 + a4*(rot1^2 + rot2^2)
  ///   var(rot2)  = a1*rot2^2 + a2*trans^2
  std::array<double, 4> alpha{0.05, 0.01, 0.05, 0.01};
};

/// Rotation-translation-rotation decomposition of a relative motion.
struct RtrMotion {
  double rot1_rad = 0.0;
  double trans_m = 0.0;
  double rot2_rad = 0.0;
};

/// Below this translation the heading of the motion is undefined; all rotation goes into rot2.
constexpr double kMinTranslationForHeading_m = 1e-6;

RtrMotion decompose(const Pose2& delta);
Pose2 compose(const RtrMotion& m);

/// Samples a noisy version of the true relative motion `delta` (in the previous body frame).
Pose2 sample_odometry_increment(const Pose2& delta, const OdometryParams& params, Rng& rng);

/// What a wheel-odometry driver reports: pose in the odom frame (identity at start) and
/// the body-frame velocities over the last control period.
struct OdometryReading {
  std::int64_t utime = 0;  ///< µs since the episode started
  Pose2 X_OR{};            ///< robot (base_link) in the odom frame
  double v_mps = 0.0;      ///< forward velocity
  double omega_radps = 0.0;
};

class WheelOdometry {
 public:
  explicit WheelOdometry(const OdometryParams& params);
  void reset();
  /// Integrates one control period of true motion from X_WR_prev to X_WR_now.
  const OdometryReading& update(const Pose2& X_WR_prev, const Pose2& X_WR_now, double dt_s,
                                std::int64_t utime, Rng& rng);
  const OdometryReading& reading() const { return reading_; }

 private:
  OdometryParams params_;
  OdometryReading reading_;
};

}  // namespace activeslam::sensors
