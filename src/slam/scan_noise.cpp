#include "activeslam/slam/scan_noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace activeslam::slam {

double estimate_range_noise_std_m(const sensors::LaserScan& scan) {
  const auto& r = scan.ranges_m;
  auto ok = [&](size_t i) {
    return std::isfinite(r[i]) && r[i] >= scan.range_min_m && r[i] <= scan.range_max_m;
  };
  std::vector<double> d2;
  d2.reserve(r.size());
  for (size_t i = 1; i + 1 < r.size(); ++i)
    if (ok(i - 1) && ok(i) && ok(i + 1))
      d2.push_back(std::fabs(double(r[i - 1]) - 2.0 * r[i] + r[i + 1]));
  if (d2.size() < 20) return std::numeric_limits<double>::quiet_NaN();
  auto mid = d2.begin() + static_cast<std::ptrdiff_t>(d2.size() / 2);
  std::nth_element(d2.begin(), mid, d2.end());
  // 1.4826 * MAD is the std of a Gaussian; the second difference has sqrt(6) times it.
  return 1.4826 * *mid / std::sqrt(6.0);
}

}  // namespace activeslam::slam
