// The room the slam module's scan-matching tests scan: 4 x 3 m, walls at x = 0, 4 and y = 0, 3,
// and a pillar, a disc of radius 0.2 m at (2.8, 1.0).
#pragma once

#include <algorithm>
#include <cmath>

namespace activeslam::test {

// The range from (x, y) inside the room along direction a (rad) to the first wall or the pillar.
inline double room_range(double x, double y, double a) {
  const double dx = std::cos(a), dy = std::sin(a);
  double r = 1e9;
  if (dx > 1e-9) r = std::min(r, (4.0 - x) / dx);
  if (dx < -1e-9) r = std::min(r, -x / dx);
  if (dy > 1e-9) r = std::min(r, (3.0 - y) / dy);
  if (dy < -1e-9) r = std::min(r, -y / dy);
  const double px = x - 2.8, py = y - 1.0, b = px * dx + py * dy, c = px * px + py * py - 0.04;
  if (b * b - c > 0 && -b - std::sqrt(b * b - c) > 0) r = std::min(r, -b - std::sqrt(b * b - c));
  return r;
}

}  // namespace activeslam::test
