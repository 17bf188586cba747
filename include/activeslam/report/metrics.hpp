#pragma once
// Figures of a run, shared by the episode loops and the dataset tools.

#include <algorithm>
#include <cmath>
#include <vector>

#include "activeslam/common/pose2.hpp"

namespace activeslam::report {

/// Root mean square of the position differences over the common length (0 when empty).
inline double position_rmse_m(const std::vector<Pose2>& a, const std::vector<Pose2>& b) {
  const size_t n = std::min(a.size(), b.size());
  if (n == 0) return 0.0;
  double s = 0.0;
  for (size_t i = 0; i < n; ++i) s += std::pow(a[i].x - b[i].x, 2) + std::pow(a[i].y - b[i].y, 2);
  return std::sqrt(s / n);
}

/// The middle element (upper middle for an even count); 0 when empty.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// The element at rank round(q * (n - 1)) of the sorted values, q in [0, 1] (q = 0.5 is
/// median()); 0 when empty.
inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::clamp(q, 0.0, 1.0) * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

}  // namespace activeslam::report
