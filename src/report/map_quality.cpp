#include "activeslam/report/map_quality.hpp"

#include <cmath>
#include <deque>
#include <limits>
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

ReachableArea reachable_free_area(const sim::WorldSpec& world, double res) {
  const sim::StaticGeometry geo(world);
  ReachableArea a;
  a.resolution_m = res;
  a.width = static_cast<int>(std::ceil(world.room.width_m / res));
  a.height = static_cast<int>(std::ceil(world.room.height_m / res));
  const size_t n = static_cast<size_t>(a.width) * a.height;
  std::vector<double> clear(n);
  for (int iy = 0; iy < a.height; ++iy)
    for (int ix = 0; ix < a.width; ++ix)
      clear[static_cast<size_t>(iy) * a.width + ix] = geo.distance_m({(ix + 0.5) * res, (iy + 0.5) * res});
  // Where the robot's centre can go, 8-connected from the start...
  std::vector<int> reach(n, -1);  // cells of sweep from the nearest centre cell
  std::deque<int> q;
  const int sx = static_cast<int>(world.robot.start.x / res), sy = static_cast<int>(world.robot.start.y / res);
  if (sx < 0 || sy < 0 || sx >= a.width || sy >= a.height) return a;
  const double r = world.robot.radius_m;
  // Breadth-first over the 8-neighbours of what is queued: an unreached cell whose clearance
  // `enters` takes gets its neighbour's reach + `step`; a cell at `limit` grows no further.
  const auto flood = [&](auto enters, int step, int limit, std::vector<int>* order) {
    while (!q.empty()) {
      const int i = q.front();
      q.pop_front();
      if (order) order->push_back(i);
      if (reach[i] >= limit) continue;
      const int x = i % a.width, y = i / a.width;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= a.width || ny >= a.height) continue;
          const int j = ny * a.width + nx;
          if (reach[j] >= 0 || !enters(clear[j])) continue;
          reach[j] = reach[i] + step;
          q.push_back(j);
        }
    }
  };
  reach[static_cast<size_t>(sy) * a.width + sx] = 0;
  q.push_back(sy * a.width + sx);
  std::vector<int> centres;
  flood([r](double c) { return c >= r; }, 0, std::numeric_limits<int>::max(), &centres);
  // ...and the free cells its disc sweeps from there.
  for (const int i : centres) q.push_back(i);
  flood([](double c) { return c > 0.0; }, 1, static_cast<int>(std::ceil(r / res)), nullptr);
  a.cells.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    a.cells[i] = reach[i] >= 0;
    a.count += a.cells[i];
  }
  return a;
}

double coverage_of(const slam::OccupancyGrid& m, const ReachableArea& a) {
  if (a.count == 0) return 0.0;
  int known = 0;
  for (int iy = 0; iy < a.height; ++iy)
    for (int ix = 0; ix < a.width; ++ix) {
      if (!a.cells[static_cast<size_t>(iy) * a.width + ix]) continue;
      const int mx = static_cast<int>(std::floor(((ix + 0.5) * a.resolution_m - m.origin_x_m) / m.resolution_m));
      const int my = static_cast<int>(std::floor(((iy + 0.5) * a.resolution_m - m.origin_y_m) / m.resolution_m));
      known += mx >= 0 && my >= 0 && mx < m.width && my < m.height && m.at(mx, my) >= 0;
    }
  return static_cast<double>(known) / a.count;
}

}  // namespace activeslam::report
