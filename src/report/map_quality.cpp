#include "activeslam/report/map_quality.hpp"

#include <cmath>
#include <set>

#include "activeslam/sim/static_geometry.hpp"

namespace activeslam::report {

MapQuality evaluate_map(const slam::OccupancyGrid& m, const sim::WorldSpec& world,
                        const std::vector<Pose2>& X_WR_true, int beams) {
  const sim::StaticGeometry geo(world);
  const double res = m.resolution_m;
  const auto cell_of = [&](const Vec2& p, int& ix, int& iy) {
    ix = static_cast<int>(std::floor((p.x - m.origin_x_m) / res));
    iy = static_cast<int>(std::floor((p.y - m.origin_y_m) / res));
    return ix >= 0 && iy >= 0 && ix < m.width && iy < m.height;
  };
  const auto centre = [&](int ix, int iy) {
    return Vec2{m.origin_x_m + (ix + 0.5) * res, m.origin_y_m + (iy + 0.5) * res};
  };
  MapQuality q;

  // Precision: "within one cell" of the truth - the centre within a cell and a half of it.
  int good = 0;
  for (int iy = 0; iy < m.height; ++iy)
    for (int ix = 0; ix < m.width; ++ix) {
      if (m.at(ix, iy) < kOccupiedValue) continue;
      ++q.occupied_cells;
      good += geo.distance_m(centre(ix, iy)) <= 1.5 * res;
    }
  q.precision = q.occupied_cells ? static_cast<double>(good) / q.occupied_cells : 0.0;

  // Recall over the surface the lidar saw.
  const Pose2 X_RL = world.lidar.X_RL;
  std::set<std::pair<int, int>> seen;
  for (size_t k = 0; k < X_WR_true.size(); ++k) {
    const Pose2 X_WL = X_WR_true[k] * X_RL;
    for (int b = 0; b < beams; ++b) {
      const double a = X_WL.yaw - kPi + b * 2 * kPi / beams;
      const double r = geo.cast_ray({X_WL.x, X_WL.y}, std::cos(a), std::sin(a), world.lidar.range_max_m);
      if (!std::isfinite(r)) continue;
      // A hair past the surface, so the hit falls in the cell of the obstacle.
      const Vec2 hit{X_WL.x + (r + 1e-3) * std::cos(a), X_WL.y + (r + 1e-3) * std::sin(a)};
      int ix, iy;
      if (cell_of(hit, ix, iy)) seen.insert({ix, iy});
    }
  }
  int found = 0;
  for (const auto& [ix, iy] : seen) {
    bool any = false;
    for (int dy = -1; dy <= 1 && !any; ++dy)
      for (int dx = -1; dx <= 1 && !any; ++dx) {
        const int x = ix + dx, y = iy + dy;
        any = x >= 0 && y >= 0 && x < m.width && y < m.height && m.at(x, y) >= kOccupiedValue;
      }
    found += any;
  }
  q.seen_surface_cells = static_cast<int>(seen.size());
  q.recall = seen.empty() ? 0.0 : static_cast<double>(found) / seen.size();

  // Coverage of the room's interior.
  int room = 0, known = 0;
  for (int iy = 0; iy < m.height; ++iy)
    for (int ix = 0; ix < m.width; ++ix) {
      const Vec2 c = centre(ix, iy);
      if (c.x < 0 || c.y < 0 || c.x > world.room.width_m || c.y > world.room.height_m) continue;
      ++room;
      known += m.at(ix, iy) >= 0;
    }
  q.coverage = room ? static_cast<double>(known) / room : 0.0;
  return q;
}

}  // namespace activeslam::report
