#include "activeslam/node/mover_filter.hpp"

#include <cmath>

namespace activeslam::node {

void MoverFilter::restart(const Pose2& X_MR) {
  tracker_.reset();
  map_.reset();
  X_MR_ = X_MR;
  X_OR_.reset();
  map_utime_ = -1;
}

sensors::LaserScan MoverFilter::filter(const sensors::LaserScan& scan, const sensors::OdometryReading& odom) {
  const Pose2 X_MR = X_OR_ ? X_MR_ * (X_OR_->inverse() * odom.X_OR) : X_MR_;
  tracker_.update(scan, X_RL_, X_MR, map_ ? &*map_ : nullptr);
  sensors::LaserScan out = tracker_.without_movers(scan);
  for (size_t i = 0; i < out.ranges_m.size(); ++i)
    withheld_beams_ += std::isnan(out.ranges_m[i]) && !std::isnan(scan.ranges_m[i]);
  return out;
}

void MoverFilter::estimated(const Pose2& X_MR, const sensors::OdometryReading& odom) {
  X_MR_ = X_MR;
  X_OR_ = odom.X_OR;
}

void MoverFilter::refresh_map(const slam::PoseEstimator& estimator, std::int64_t utime, double map_rate_hz) {
  if (map_rate_hz <= 0 || (map_utime_ >= 0 && utime - map_utime_ < 1e6 / map_rate_hz)) return;
  if (auto grid = estimator.map()) {
    map_ = std::move(*grid);
    map_utime_ = utime;
  }
}

}  // namespace activeslam::node
