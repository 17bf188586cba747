#include "activeslam/sensors/lidar.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace activeslam::sensors {

Lidar::Lidar(const LidarParams& params) : params_(params) {
  if (params.beams < 1)
    throw std::invalid_argument("lidar.beams must be >= 1, got " + std::to_string(params.beams));
  if (!(params.range_min_m >= 0.0 && params.range_min_m < params.range_max_m &&
        std::isfinite(params.range_max_m)))
    throw std::invalid_argument("lidar range_min_m must be in [0, range_max_m)");
  if (!(params.noise_std_m >= 0.0) || !(params.dropout_prob >= 0.0 && params.dropout_prob <= 1.0))
    throw std::invalid_argument("lidar noise_std_m must be >= 0 and dropout_prob in [0, 1]");
  if (!(params.angle_noise_std_rad >= 0.0 && std::isfinite(params.angle_noise_std_rad)))
    throw std::invalid_argument("lidar angle_noise_std_rad must be >= 0 and finite, got " +
                                std::to_string(params.angle_noise_std_rad));
  angle_increment_rad_ = 2.0 * kPi / params.beams;
  angle_min_rad_ = -kPi;
  cos_.resize(params.beams);
  sin_.resize(params.beams);
  for (int i = 0; i < params.beams; ++i) {
    cos_[i] = std::cos(beam_angle_rad(i));
    sin_[i] = std::sin(beam_angle_rad(i));
  }
}

LaserScan Lidar::scan(const Pose2& X_WR, const RayCaster& caster, Rng& rng,
                      std::int64_t utime) const {
  LaserScan out;
  scan_into(X_WR, caster, rng, utime, out);
  return out;
}

void Lidar::scan_into(const Pose2& X_WR, const RayCaster& caster, Rng& rng, std::int64_t utime,
                      LaserScan& out) const {
  const Pose2 X_WL = X_WR * params_.X_RL;
  const double c = std::cos(X_WL.yaw), s = std::sin(X_WL.yaw);
  const Vec2 origin{X_WL.x, X_WL.y};
  constexpr float kInf = std::numeric_limits<float>::infinity();

  out.utime = utime;
  out.angle_min_rad = angle_min_rad_;
  out.angle_increment_rad = angle_increment_rad_;
  out.range_min_m = params_.range_min_m;
  out.range_max_m = params_.range_max_m;
  out.ranges_m.resize(params_.beams);
  for (int i = 0; i < params_.beams; ++i) {
    const double noise = rng.gaussian() * params_.noise_std_m;
    const bool dropped = rng.uniform() < params_.dropout_prob;
    double bx = cos_[i], by = sin_[i];
    if (params_.angle_noise_std_rad > 0.0) {
      // The beam's true direction is off by da; the scan still reports the nominal angle.
      const double da = rng.gaussian() * params_.angle_noise_std_rad;
      const double cd = std::cos(da), sd = std::sin(da);
      bx = cos_[i] * cd - sin_[i] * sd;
      by = sin_[i] * cd + cos_[i] * sd;
    }
    const double dx = c * bx - s * by;
    const double dy = s * bx + c * by;
    const double truth = caster.cast_ray(origin, dx, dy, params_.range_max_m);
    if (dropped || !std::isfinite(truth)) {
      out.ranges_m[i] = kInf;
      continue;
    }
    const double r = truth + noise;
    if (r > params_.range_max_m)
      out.ranges_m[i] = kInf;
    else if (r < params_.range_min_m)
      out.ranges_m[i] = -kInf;
    else
      out.ranges_m[i] = static_cast<float>(r);
  }
}

std::vector<Vec2> scan_points(const LaserScan& scan, const Pose2& X_RL, double max_range_m) {
  std::vector<Vec2> pts;
  pts.reserve(scan.ranges_m.size());
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    double r = scan.ranges_m[i];
    if (std::isnan(r) || r == std::numeric_limits<float>::infinity() || r > max_range_m) continue;
    if (r < scan.range_min_m) r = scan.range_min_m;
    const double a = scan.angle_min_rad + i * scan.angle_increment_rad;
    pts.push_back(X_RL.transform({r * std::cos(a), r * std::sin(a)}));
  }
  return pts;
}

}  // namespace activeslam::sensors
