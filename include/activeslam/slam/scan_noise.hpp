#pragma once
// What a scan says about its own sensor: the range noise, measured from the scan itself, so
// that the filter's likelihood and scan matching can be set for the lidar at hand rather
// than for the one they were tuned on.

#include "activeslam/sensors/lidar.hpp"

namespace activeslam::slam {

/// The std of the range noise, m, from the second differences of neighbouring ranges
/// (r[i-1] - 2 r[i] + r[i+1] has variance 6 sigma^2 on a smooth surface) through the median
/// absolute deviation, so edges and corners do not count. NaN when the scan has fewer than
/// 20 runs of three valid neighbouring beams.
double estimate_range_noise_std_m(const sensors::LaserScan& scan);

}  // namespace activeslam::slam
