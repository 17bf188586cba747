#include "activeslam/nav/explorer.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <queue>

#include "../common/yaml_reader.hpp"

namespace activeslam::nav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

struct GridView {
  const slam::OccupancyGrid& g;
  const ExplorerParams& p;
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < g.width && y < g.height; }
  int idx(int x, int y) const { return y * g.width + x; }
  bool unknown(int x, int y) const { return g.at(x, y) < 0; }
  bool occupied(int x, int y) const { return g.at(x, y) >= p.occupied_threshold; }
  bool free(int x, int y) const {
    const int v = g.at(x, y);
    return v >= 0 && v < p.free_threshold;
  }
  bool cell_of(const Vec2& q, int& x, int& y) const {
    x = static_cast<int>(std::floor((q.x - g.origin_x_m) / g.resolution_m));
    y = static_cast<int>(std::floor((q.y - g.origin_y_m) / g.resolution_m));
    return inside(x, y);
  }
  Vec2 centre(int x, int y) const {
    return {g.origin_x_m + (x + 0.5) * g.resolution_m, g.origin_y_m + (y + 0.5) * g.resolution_m};
  }
};

// Distance (m) from each cell to the nearest occupied one, up to `limit_m` (8-connected
// chamfer; beyond the limit: infinity).
std::vector<double> obstacle_distance(const GridView& v, double limit_m) {
  const auto& g = v.g;
  std::vector<double> d(g.cells.size(), kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      if (v.occupied(x, y)) {
        d[v.idx(x, y)] = 0.0;
        q.push({0.0, v.idx(x, y)});
      }
  while (!q.empty()) {
    const auto [dist, i] = q.top();
    q.pop();
    if (dist > d[i]) continue;
    const int x = i % g.width, y = i / g.width;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (!v.inside(nx, ny)) continue;
      const double nd = dist + (k < 4 ? 1.0 : std::sqrt(2.0)) * g.resolution_m;
      if (nd > limit_m || nd >= d[v.idx(nx, ny)]) continue;
      d[v.idx(nx, ny)] = nd;
      q.push({nd, v.idx(nx, ny)});
    }
  }
  return d;
}

// Travel (m) from the start over known-free cells that keep robot_radius_m + keep_off_m off
// obstacles; the costly_m beyond cost three times their length. A start nearer an obstacle
// (a robot that turned beside a wall) may leave through such near cells, but nothing else
// may enter them: a viewpoint there would put the robot against the obstacle.
std::vector<double> travel_field(const GridView& v, const Vec2& start_M) {
  const auto& g = v.g;
  std::vector<double> t(g.cells.size(), kInf);
  int sx, sy;
  if (!v.cell_of(start_M, sx, sy)) return t;
  const double near_m = v.p.robot_radius_m + v.p.keep_off_m;
  const auto od = obstacle_distance(v, near_m + v.p.costly_m + g.resolution_m);
  const auto lethal = [&](int i) { return od[i] < near_m; };
  std::vector<char> escaping(g.cells.size(), 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  const int s = v.idx(sx, sy);
  t[s] = 0.0;
  escaping[s] = lethal(s);
  q.push({0.0, s});
  while (!q.empty()) {
    const auto [dist, i] = q.top();
    q.pop();
    if (dist > t[i]) continue;
    const int x = i % g.width, y = i / g.width;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (!v.inside(nx, ny) || !v.free(nx, ny)) continue;
      const int j = v.idx(nx, ny);
      const bool lj = lethal(j);
      if (lj && !escaping[i]) continue;
      const double factor = od[j] < near_m + v.p.costly_m ? 3.0 : 1.0;
      const double nd = dist + factor * (k < 4 ? 1.0 : std::sqrt(2.0)) * g.resolution_m;
      if (nd >= t[j]) continue;
      t[j] = nd;
      escaping[j] = lj && escaping[i];
      q.push({nd, j});
    }
  }
  return t;
}

std::vector<Frontier> frontiers_with(const GridView& v, const std::vector<double>& travel) {
  const auto& g = v.g;
  const auto is_frontier = [&](int x, int y) {
    if (!v.free(x, y)) return false;
    for (int k = 0; k < 4; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (v.inside(nx, ny) && v.unknown(nx, ny)) return true;
    }
    return false;
  };
  std::vector<char> seen(g.cells.size(), 0);
  std::vector<Frontier> out;
  std::vector<int> stack;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      if (seen[v.idx(x, y)] || !is_frontier(x, y)) continue;
      Frontier f;
      double sum_x = 0, sum_y = 0;
      double best = kInf;
      stack.assign(1, v.idx(x, y));
      seen[v.idx(x, y)] = 1;
      while (!stack.empty()) {
        const int i = stack.back();
        stack.pop_back();
        const int cx = i % g.width, cy = i / g.width;
        ++f.cells;
        const Vec2 c = v.centre(cx, cy);
        sum_x += c.x;
        sum_y += c.y;
        if (travel[i] < best) {
          best = travel[i];
          f.viewpoint_M = c;
        }
        for (int k = 0; k < 8; ++k) {
          const int nx = cx + kDx[k], ny = cy + kDy[k];
          if (!v.inside(nx, ny) || seen[v.idx(nx, ny)] || !is_frontier(nx, ny)) continue;
          seen[v.idx(nx, ny)] = 1;
          stack.push_back(v.idx(nx, ny));
        }
      }
      if (f.cells < v.p.min_frontier_cells) continue;
      f.centroid_M = {sum_x / f.cells, sum_y / f.cells};
      f.travel_m = best;
      f.reachable = std::isfinite(best);
      if (!f.reachable) f.viewpoint_M = f.centroid_M;
      out.push_back(f);
    }
  std::stable_sort(out.begin(), out.end(),
                   [](const Frontier& a, const Frontier& b) { return a.travel_m < b.travel_m; });
  return out;
}

double travel_at(const GridView& v, const std::vector<double>& travel, const Vec2& q) {
  int x, y;
  return v.cell_of(q, x, y) ? travel[v.idx(x, y)] : kInf;
}

}  // namespace

double PoseUncertainty::level(const ExplorerParams& p) const {
  return position_std_m / p.pose_std_ref_m + p.ess_weight * std::clamp(1.0 - ess_fraction, 0.0, 1.0);
}

std::vector<Frontier> find_frontiers(const slam::OccupancyGrid& grid, const Vec2& start_M,
                                     const ExplorerParams& p) {
  const GridView v{grid, p};
  return frontiers_with(v, travel_field(v, start_M));
}

ViewGain view_gain(const slam::OccupancyGrid& grid, const Vec2& from_M, const ExplorerParams& p) {
  const GridView v{grid, p};
  std::vector<char> seen(grid.cells.size(), 0);
  int unknown = 0, total = 0;
  const double step = 0.5 * grid.resolution_m;
  for (int r = 0; r < p.gain_rays; ++r) {
    const double a = 2 * kPi * r / p.gain_rays;
    const double c = std::cos(a), s = std::sin(a);
    for (double d = 0.0; d <= p.sensor_range_m; d += step) {
      int x, y;
      // The map grows as it is seen: beyond its edge there are no cells to count.
      if (!v.cell_of({from_M.x + d * c, from_M.y + d * s}, x, y)) break;
      const int i = v.idx(x, y);
      if (!seen[i]) {
        seen[i] = 1;
        ++total;
        unknown += v.unknown(x, y);
      }
      if (v.occupied(x, y)) break;
    }
  }
  ViewGain g;
  g.unknown_m2 = unknown * grid.resolution_m * grid.resolution_m;
  g.novelty = total ? static_cast<double>(unknown) / total : 0.0;
  return g;
}

double utility(const Candidate& c, const PoseUncertainty& u, const ExplorerParams& p) {
  const double level = u.level(p);
  if (c.loop_closure)
    return p.loop_gain_per_u * std::max(0.0, level - p.loop_threshold) * (1.0 - c.novelty) -
           p.travel_weight_per_m * c.travel_m;
  return p.gain_weight_per_m2 * c.gain_m2 - p.travel_weight_per_m * c.travel_m -
         p.uncertainty_weight * level * c.novelty;
}

std::vector<Candidate> rank_candidates(const slam::OccupancyGrid& grid, const Vec2& start_M,
                                       const PoseUncertainty& u,
                                       const std::vector<std::pair<Vec2, double>>& visited_M,
                                       double path_so_far_m, const ExplorerParams& p) {
  const GridView v{grid, p};
  const auto travel = travel_field(v, start_M);
  std::vector<Candidate> out;
  for (const auto& f : frontiers_with(v, travel)) {
    if (!f.reachable) continue;
    Candidate c;
    c.viewpoint_M = f.viewpoint_M;
    c.travel_m = f.travel_m;
    if (p.strategy == ExploreStrategy::kNearest) {
      c.utility = -c.travel_m;
    } else {
      const ViewGain g = view_gain(grid, c.viewpoint_M, p);
      c.gain_m2 = g.unknown_m2;
      c.novelty = g.novelty;
      c.utility = utility(c, u, p);
    }
    out.push_back(c);
  }
  // A loop closure is only worth offering while there is somewhere left to explore after it.
  if (p.strategy == ExploreStrategy::kInformation && !out.empty() && u.level(p) > p.loop_threshold)
    for (const auto& [q, at_m] : visited_M) {
      if (path_so_far_m - at_m < p.loop_min_path_m) continue;
      Candidate c;
      c.viewpoint_M = q;
      c.travel_m = travel_at(v, travel, q);
      if (!std::isfinite(c.travel_m)) continue;
      c.loop_closure = true;
      c.novelty = view_gain(grid, q, p).novelty;
      c.utility = utility(c, u, p);
      out.push_back(c);
    }
  std::stable_sort(out.begin(), out.end(),
                   [](const Candidate& a, const Candidate& b) { return a.utility > b.utility; });
  return out;
}

void Explorer::observe(const Vec2& q) {
  if (last_) path_m_ += distance(*last_, q);
  last_ = q;
  if (visited_.empty() || distance(visited_.back().first, q) >= p_.history_spacing_m)
    visited_.push_back({q, path_m_});
}

std::optional<Candidate> Explorer::choose(const slam::OccupancyGrid& grid, const Vec2& q,
                                          const PoseUncertainty& u, const std::vector<Vec2>& avoid,
                                          double avoid_radius_m,
                                          const std::optional<Vec2>& current) const {
  std::optional<Candidate> best, same;
  const bool keep = current && p_.strategy == ExploreStrategy::kInformation && p_.keep_margin > 0.0;
  for (const auto& c : rank_candidates(grid, q, u, visited_, path_m_, p_)) {
    const bool given_up = std::any_of(avoid.begin(), avoid.end(), [&](const Vec2& a) {
      return distance(a, c.viewpoint_M) < avoid_radius_m;
    });
    if (given_up) continue;
    if (!best) best = c;
    if (!keep) break;
    if (!c.loop_closure && distance(c.viewpoint_M, *current) < p_.keep_radius_m) {
      same = c;
      break;
    }
  }
  // Switching between two frontiers of about the same worth, back and forth every few
  // seconds, costs the path between them each time.
  if (same && best->utility <= same->utility + p_.keep_margin) return same;
  return best;
}

ExplorerParams parse_explorer_params(const std::string& yaml_text, const std::string& source,
                                     const ExplorerParams& base) {
  const YAML::Node root = common::parse_yaml(yaml_text, source);
  ExplorerParams p = base;
  if (!root || root.IsNull()) return p;  // an empty file: all defaults
  common::MapReader r(root, "", source);
  r.expect_keys({"occupied_threshold", "free_threshold", "min_frontier_cells", "keep_off_m",
                 "costly_m", "gain_rays", "gain_weight_per_m2", "travel_weight_per_m",
                 "uncertainty_weight", "pose_std_ref_m", "ess_weight", "loop_threshold",
                 "loop_min_path_m", "loop_gain_per_u", "history_spacing_m", "keep_margin",
                 "keep_radius_m"});
  p.occupied_threshold = r.integer("occupied_threshold", p.occupied_threshold, 1, 100);
  p.free_threshold = r.integer("free_threshold", p.free_threshold, 1, 100);
  if (p.free_threshold > p.occupied_threshold)
    r.fail(r.field("free_threshold"), "must be <= occupied_threshold (" +
           std::to_string(p.occupied_threshold) + ")", r.get("free_threshold"));
  p.min_frontier_cells = r.integer("min_frontier_cells", p.min_frontier_cells, 1, 100000);
  p.keep_off_m = r.non_negative("keep_off_m", p.keep_off_m);
  p.costly_m = r.non_negative("costly_m", p.costly_m);
  p.gain_rays = r.integer("gain_rays", p.gain_rays, 8, 100000);
  p.gain_weight_per_m2 = r.non_negative("gain_weight_per_m2", p.gain_weight_per_m2);
  p.travel_weight_per_m = r.non_negative("travel_weight_per_m", p.travel_weight_per_m);
  p.uncertainty_weight = r.non_negative("uncertainty_weight", p.uncertainty_weight);
  p.pose_std_ref_m = r.positive("pose_std_ref_m", p.pose_std_ref_m);
  p.ess_weight = r.non_negative("ess_weight", p.ess_weight);
  p.loop_threshold = r.non_negative("loop_threshold", p.loop_threshold);
  p.loop_min_path_m = r.non_negative("loop_min_path_m", p.loop_min_path_m);
  p.loop_gain_per_u = r.non_negative("loop_gain_per_u", p.loop_gain_per_u);
  p.history_spacing_m = r.positive("history_spacing_m", p.history_spacing_m);
  p.keep_margin = r.non_negative("keep_margin", p.keep_margin);
  p.keep_radius_m = r.positive("keep_radius_m", p.keep_radius_m);
  return p;
}

ExplorerParams load_explorer_params(const std::string& path, const ExplorerParams& base) {
  // robot.yaml names this file, so its parser reads it: anything but a regular file there is
  // refused (read_text_file bounds the size).
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw ConfigError(path, "", "not a regular file, so not an explorer settings file");
  return parse_explorer_params(common::read_text_file(path, "explorer settings file"), path, base);
}

}  // namespace activeslam::nav
