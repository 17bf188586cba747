#include "activeslam/node/mover_filter.hpp"

#include <cmath>

namespace activeslam::node {

void MoverFilter::restart(const Pose2& X_MR) {
  tracker_.reset();
  map_.reset();
  X_MR_ = X_MR;
  X_OR_.reset();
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

}  // namespace activeslam::node
