#include "activeslam/nav/grid_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "activeslam/nav/dwa.hpp"

namespace activeslam::nav {

namespace {

// Two-pass chamfer distance transform (3-4 weights): distance in cells to the nearest obstacle.
std::vector<float> distance_cells(const std::vector<char>& occ, int w, int h) {
  const float inf = 1e9f;
  std::vector<float> d(occ.size(), inf);
  for (size_t i = 0; i < occ.size(); ++i)
    if (occ[i]) d[i] = 0;
  auto at = [&](int x, int y) -> float& { return d[static_cast<size_t>(y) * w + x]; };
  const float a = 1.0f, b = 1.41421356f;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float& v = at(x, y);
      if (x > 0) v = std::min(v, at(x - 1, y) + a);
      if (y > 0) v = std::min(v, at(x, y - 1) + a);
      if (x > 0 && y > 0) v = std::min(v, at(x - 1, y - 1) + b);
      if (x + 1 < w && y > 0) v = std::min(v, at(x + 1, y - 1) + b);
    }
  for (int y = h - 1; y >= 0; --y)
    for (int x = w - 1; x >= 0; --x) {
      float& v = at(x, y);
      if (x + 1 < w) v = std::min(v, at(x + 1, y) + a);
      if (y + 1 < h) v = std::min(v, at(x, y + 1) + a);
      if (x + 1 < w && y + 1 < h) v = std::min(v, at(x + 1, y + 1) + b);
      if (x > 0 && y + 1 < h) v = std::min(v, at(x - 1, y + 1) + b);
    }
  return d;
}

}  // namespace

std::optional<std::vector<Vec2>> plan_grid_path(const slam::OccupancyGrid& g, const Vec2& start,
                                                const Vec2& goal, const GridPathParams& P,
                                                const std::vector<Vec2>& extra,
                                                const std::vector<MoverPrediction>& movers,
                                                const std::vector<Vec2>& current) {
  if (g.width <= 0 || g.height <= 0) return std::nullopt;
  {
    // A goal beyond what the map has seen yet (a large floor) lies in unknown space, which
    // counts as free: grow the grid, aligned to its cells, to take in start and goal.
    const double r = g.resolution_m, pad = 1.0;
    const double x0 = std::min({g.origin_x_m, start.x - pad, goal.x - pad});
    const double y0 = std::min({g.origin_y_m, start.y - pad, goal.y - pad});
    const double x1 = std::max({g.origin_x_m + g.width * r, start.x + pad, goal.x + pad});
    const double y1 = std::max({g.origin_y_m + g.height * r, start.y + pad, goal.y + pad});
    const int left = static_cast<int>(std::ceil((g.origin_x_m - x0) / r - 1e-9));
    const int below = static_cast<int>(std::ceil((g.origin_y_m - y0) / r - 1e-9));
    const int right = static_cast<int>(std::ceil((x1 - g.origin_x_m - g.width * r) / r - 1e-9));
    const int above = static_cast<int>(std::ceil((y1 - g.origin_y_m - g.height * r) / r - 1e-9));
    const bool inside = [&] {
      for (const Vec2& p : {start, goal})
        if (p.x < g.origin_x_m || p.y < g.origin_y_m || p.x >= g.origin_x_m + g.width * r ||
            p.y >= g.origin_y_m + g.height * r)
          return false;
      return true;
    }();
    if (!inside && std::isfinite(x0 + y0 + x1 + y1)) {
      slam::OccupancyGrid big;
      big.resolution_m = r;
      big.width = g.width + left + right;
      big.height = g.height + below + above;
      big.origin_x_m = g.origin_x_m - left * r;
      big.origin_y_m = g.origin_y_m - below * r;
      big.cells.assign(static_cast<size_t>(big.width) * big.height, -1);
      for (int y = 0; y < g.height; ++y)
        std::copy_n(g.cells.begin() + static_cast<std::ptrdiff_t>(y) * g.width, g.width,
                    big.cells.begin() + static_cast<std::ptrdiff_t>(y + below) * big.width + left);
      return plan_grid_path(big, start, goal, P, extra, movers, current);
    }
  }
  const int w = g.width, h = g.height;
  const double r = g.resolution_m;
  auto cell = [&](const Vec2& p, int& cx, int& cy) {
    cx = static_cast<int>(std::floor((p.x - g.origin_x_m) / r));
    cy = static_cast<int>(std::floor((p.y - g.origin_y_m) / r));
    const bool inside = cx >= -w && cy >= -h && cx < 2 * w && cy < 2 * h;
    cx = std::clamp(cx, 0, w - 1);
    cy = std::clamp(cy, 0, h - 1);
    return inside;
  };
  std::vector<char> occ(static_cast<size_t>(w) * h, 0);
  for (size_t i = 0; i < occ.size(); ++i) occ[i] = g.cells[i] >= P.occupied_threshold;
  for (const auto& p : extra) {
    int cx, cy;
    if (cell(p, cx, cy)) occ[static_cast<size_t>(cy) * w + cx] = 1;
  }
  const std::vector<float> dist = distance_cells(occ, w, h);
  auto step_cost = [&](size_t i) {
    const double d = dist[i] * r;
    if (d < P.lethal_m) return P.lethal_cost;
    if (d < P.inflation_m) return P.inflation_cost * (P.inflation_m - d) / (P.inflation_m - P.lethal_m);
    return 0.0;
  };
  // Each cell's earliest time a mover's band reaches it, and which mover's.
  std::vector<float> mover_t;
  std::vector<int> mover_of;
  std::vector<Vec2> heading;
  if (P.mover_horizon_s > 0 && !movers.empty()) {
    mover_t.assign(occ.size(), std::numeric_limits<float>::infinity());
    mover_of.assign(occ.size(), -1);
    const int band = static_cast<int>(std::ceil(P.mover_band_m / r));
    // Mover m's walk at velocity v, up to the horizon or the first obstacle.
    const auto sweep = [&](size_t m, const Vec2& v, double dt) {
      for (double t = 0; t <= P.mover_horizon_s + 1e-9; t += dt) {
        const Vec2 c{movers[m].position_M.x + v.x * t, movers[m].position_M.y + v.y * t};
        const int cx = static_cast<int>(std::floor((c.x - g.origin_x_m) / r));
        const int cy = static_cast<int>(std::floor((c.y - g.origin_y_m) / r));
        if (cx < 0 || cy < 0 || cx >= w || cy >= h || occ[static_cast<size_t>(cy) * w + cx]) return;
        for (int y = std::max(0, cy - band); y <= std::min(h - 1, cy + band); ++y)
          for (int x = std::max(0, cx - band); x <= std::min(w - 1, cx + band); ++x) {
            const double ex = g.origin_x_m + (x + 0.5) * r - c.x, ey = g.origin_y_m + (y + 0.5) * r - c.y;
            const size_t j = static_cast<size_t>(y) * w + x;
            if (ex * ex + ey * ey <= P.mover_band_m * P.mover_band_m && t < mover_t[j])
              mover_t[j] = static_cast<float>(t), mover_of[j] = static_cast<int>(m);
          }
      }
    };
    const int steps = P.mover_heading_spread_rad > 0 ? std::max(1, P.mover_heading_steps) : 0;
    for (size_t m = 0; m < movers.size(); ++m) {
      const Vec2 v = movers[m].velocity_M_mps;
      const double speed = std::hypot(v.x, v.y);
      heading.push_back(speed > 0 ? Vec2{v.x / speed, v.y / speed} : Vec2{0.0, 0.0});
      if (!(speed > 0)) continue;
      for (int k = -steps; k <= steps; ++k) {
        const double turn = steps ? P.mover_heading_spread_rad * k / steps : 0.0;
        sweep(m, {v.x * std::cos(turn) - v.y * std::sin(turn), v.x * std::sin(turn) + v.y * std::cos(turn)}, r / speed);
      }
    }
  }
  // The extra cost per metre of a step into cell j along (dx, dy), taken `so_far_m` along the path.
  const auto mover_cost = [&](size_t j, double dx, double dy, double so_far_m) {
    if (mover_t.empty() || mover_of[j] < 0) return 0.0;
    const Vec2 u = heading[static_cast<size_t>(mover_of[j])];
    const bool against = (dx * u.x + dy * u.y) < -0.5 * std::hypot(dx, dy);
    return against && so_far_m / P.mover_robot_speed_mps + P.mover_margin_s >= mover_t[j] ? P.mover_cost : 0.0;
  };
  int sx, sy, gx, gy;
  if (!cell(start, sx, sy) || !cell(goal, gx, gy)) return std::nullopt;
  const size_t s = static_cast<size_t>(sy) * w + sx, t = static_cast<size_t>(gy) * w + gx;
  std::vector<double> cost(occ.size(), std::numeric_limits<double>::infinity());
  std::vector<double> length(mover_t.empty() ? 0 : occ.size(), 0.0);  // of the path to each cell, m
  std::vector<int> parent(occ.size(), -1);
  using Item = std::pair<double, size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  auto heuristic = [&](size_t i) {
    const double dx = std::abs(static_cast<int>(i % w) - gx), dy = std::abs(static_cast<int>(i / w) - gy);
    return r * (std::max(dx, dy) + 0.41421356 * std::min(dx, dy));  // octile
  };
  cost[s] = 0;
  open.push({heuristic(s), s});
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    if (i == t) break;
    if (f > cost[i] + heuristic(i) + 1e-9) continue;  // a stale entry
    const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const size_t j = static_cast<size_t>(ny) * w + nx;
        const double len = (dx && dy ? 1.41421356 : 1.0) * r;
        const double c = cost[i] + len * (1.0 + step_cost(j) + mover_cost(j, dx, dy, length.empty() ? 0.0 : length[i]));
        if (c < cost[j]) {
          cost[j] = c;
          if (!length.empty()) length[j] = length[i] + len;
          parent[j] = static_cast<int>(i);
          open.push({c + heuristic(j), j});
        }
      }
  }
  if (parent[t] < 0 && t != s) return std::nullopt;
  // The current path, on from its point nearest the start, costed as A* costs a path: it is
  // kept unless the new one costs keep_path_cost less.
  if (!current.empty() && P.keep_path_cost > 0) {
    size_t from = 0;
    for (size_t k = 1; k < current.size(); ++k)
      if (distance(current[k], start) < distance(current[from], start)) from = k;
    double c = 0.0, so_far = 0.0;
    Vec2 prev = start;
    for (size_t k = from; k < current.size(); ++k) {
      const double len = distance(prev, current[k]);
      int cx, cy;
      if (len > 0 && cell(current[k], cx, cy)) {
        const size_t j = static_cast<size_t>(cy) * w + cx;
        c += len * (1.0 + step_cost(j) + mover_cost(j, current[k].x - prev.x, current[k].y - prev.y, so_far));
      }
      so_far += len;
      prev = current[k];
    }
    if (c < cost[t] + P.keep_path_cost) return std::vector<Vec2>(current.begin() + static_cast<std::ptrdiff_t>(from), current.end());
  }
  std::vector<Vec2> path;
  for (long i = static_cast<long>(t); i >= 0; i = parent[static_cast<size_t>(i)]) {
    path.push_back({g.origin_x_m + (i % w + 0.5) * r, g.origin_y_m + (i / w + 0.5) * r});
    if (static_cast<size_t>(i) == s) break;
  }
  std::reverse(path.begin(), path.end());
  path.push_back(goal);
  return path;
}

Vec2 lookahead_point(const std::vector<Vec2>& path, const Vec2& p, double lookahead_m) {
  if (path.empty()) return p;
  size_t best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < path.size(); ++i) {
    const double d = distance(path[i], p);
    if (d < bd) bd = d, best = i;
  }
  double left = lookahead_m;
  for (size_t i = best; i + 1 < path.size(); ++i) {
    const double seg = distance(path[i], path[i + 1]);
    if (seg >= left) {
      const double f = left / seg;
      return {path[i].x + f * (path[i + 1].x - path[i].x), path[i].y + f * (path[i + 1].y - path[i].y)};
    }
    left -= seg;
  }
  return path.back();
}

Vec2 visible_lookahead_point(const std::vector<Vec2>& path, const Vec2& p, double lookahead_m,
                             const std::vector<Vec2>& obstacles, double clearance_m, double min_lookahead_m) {
  const auto clear = [&](const Vec2& q) {
    const double len = distance(p, q);
    const int n = std::max(1, static_cast<int>(std::ceil(len / 0.05)));
    for (int i = 1; i <= n; ++i) {
      const double f = static_cast<double>(i) / n;
      const Vec2 s{p.x + f * (q.x - p.x), p.y + f * (q.y - p.y)};
      if (nearest_distance_m(obstacles, s.x, s.y) < clearance_m) return false;
    }
    return true;
  };
  Vec2 q = lookahead_point(path, p, lookahead_m);
  for (int i = 1; !clear(q) && lookahead_m - 0.1 * i >= min_lookahead_m - 1e-9; ++i)
    q = lookahead_point(path, p, lookahead_m - 0.1 * i);
  return q;
}

}  // namespace activeslam::nav
