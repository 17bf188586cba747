#pragma once
// Scans for tests: every beam at one range, all round (angle_min -pi, REP-117 +inf for none).

#include <cstdint>
#include <limits>

#include "activeslam/sensors/lidar.hpp"

namespace activeslam::test {

inline sensors::LaserScan ring_scan(int beams, float range_m, std::int64_t utime) {
  sensors::LaserScan s;
  s.utime = utime;
  s.angle_min_rad = -kPi;
  s.angle_increment_rad = 2 * kPi / beams;
  s.range_min_m = 0.15;
  s.range_max_m = 12;
  s.ranges_m.assign(static_cast<size_t>(beams), range_m);
  return s;
}

/// Nothing in sight.
inline sensors::LaserScan open_scan(int beams, std::int64_t utime) {
  return ring_scan(beams, std::numeric_limits<float>::infinity(), utime);
}

}  // namespace activeslam::test
