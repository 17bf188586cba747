#include "activeslam/sensors/odometry.hpp"

#include <cmath>
#include <stdexcept>

namespace activeslam::sensors {

RtrMotion decompose(const Pose2& delta) {
  RtrMotion m;
  m.trans_m = std::hypot(delta.x, delta.y);
  m.rot1_rad = m.trans_m > kMinTranslationForHeading_m ? std::atan2(delta.y, delta.x) : 0.0;
  m.rot2_rad = wrap_angle(delta.yaw - m.rot1_rad);
  // A backwards step reads as a reversed translation rather than two half turns.
  if (std::fabs(m.rot1_rad) > kPi / 2) {
    m.rot1_rad = wrap_angle(m.rot1_rad + kPi);
    m.trans_m = -m.trans_m;
    m.rot2_rad = wrap_angle(delta.yaw - m.rot1_rad);
  }
  return m;
}

Pose2 compose(const RtrMotion& m) {
  return {m.trans_m * std::cos(m.rot1_rad), m.trans_m * std::sin(m.rot1_rad),
          wrap_angle(m.rot1_rad + m.rot2_rad)};
}

Pose2 sample_odometry_increment(const Pose2& delta, const OdometryParams& p, Rng& rng) {
  const RtrMotion m = decompose(delta);
  const double r1 = m.rot1_rad * m.rot1_rad, r2 = m.rot2_rad * m.rot2_rad,
               t = m.trans_m * m.trans_m;
  const auto& a = p.alpha;
  // Always three draws, so the stream does not depend on the motion.
  const double n1 = rng.gaussian(), n2 = rng.gaussian(), n3 = rng.gaussian();
  RtrMotion noisy;
  noisy.rot1_rad = m.rot1_rad + n1 * std::sqrt(a[0] * r1 + a[1] * t);
  noisy.trans_m = m.trans_m + n2 * std::sqrt(a[2] * t + a[3] * (r1 + r2));
  noisy.rot2_rad = m.rot2_rad + n3 * std::sqrt(a[0] * r2 + a[1] * t);
  return compose(noisy);
}

WheelOdometry::WheelOdometry(const OdometryParams& params) : params_(params) {
  for (double a : params.alpha)
    if (!(a >= 0.0) || !std::isfinite(a))
      throw std::invalid_argument("odometry.alpha values must be finite and >= 0");
}

void WheelOdometry::reset() { reading_ = OdometryReading{}; }

const OdometryReading& WheelOdometry::update(const Pose2& X_WR_prev, const Pose2& X_WR_now,
                                             double dt_s, std::int64_t utime, Rng& rng) {
  const Pose2 delta = X_WR_prev.inverse() * X_WR_now;
  const Pose2 noisy = sample_odometry_increment(delta, params_, rng);
  reading_.X_OR = reading_.X_OR * noisy;
  reading_.utime = utime;
  const RtrMotion m = decompose(noisy);
  reading_.v_mps = m.trans_m / dt_s;
  reading_.omega_radps = noisy.yaw / dt_s;
  return reading_;
}

}  // namespace activeslam::sensors
