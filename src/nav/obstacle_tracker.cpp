#include "activeslam/nav/obstacle_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

namespace activeslam::nav {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Cluster {
  std::vector<Vec2> points_M;
  std::vector<int> beams;
  Vec2 centre_M;
  bool structure = false;
};

// Whether a point ends within one cell of a cell at least `pct` occupied.
bool on_occupied(const slam::OccupancyGrid& map, const Vec2& q_M, int pct) {
  const int ix = static_cast<int>(std::floor((q_M.x - map.origin_x_m) / map.resolution_m));
  const int iy = static_cast<int>(std::floor((q_M.y - map.origin_y_m) / map.resolution_m));
  for (int y = std::max(0, iy - 1); y <= std::min(map.height - 1, iy + 1); ++y)
    for (int x = std::max(0, ix - 1); x <= std::min(map.width - 1, ix + 1); ++x)
      if (map.at(x, y) >= pct) return true;
  return false;
}

}  // namespace

ObstacleTracker::ObstacleTracker(const ObstacleTrackerParams& p) : p_(p) {
  if (!(p.range_max_m > 0 && p.segment_gap_m > 0 && p.segment_gap_beams >= 0 && p.max_width_m > 0 && p.min_points >= 1 &&
        p.gate_m > 0 && p.window_s > 0 && p.min_span_s > 0 && p.min_span_s <= p.window_s &&
        p.lost_s > 0 && p.moving_speed_mps >= 0 && p.structure_occupied_pct > 50 &&
        p.structure_occupied_pct <= 100 && p.structure_fraction > 0 && p.structure_fraction <= 1))
    throw std::invalid_argument("ObstacleTrackerParams: distances and times must be > 0, segment_gap_beams >= 0, "
                                "min_points >= 1, min_span_s <= window_s, "
                                "structure_occupied_pct in (50, 100], structure_fraction in (0, 1]");
}

void ObstacleTracker::reset() {
  tracks_.clear();
  history_.clear();
  last_seen_s_.clear();
  now_s_ = 0;
}

const std::vector<TrackedObstacle>& ObstacleTracker::update(const sensors::LaserScan& scan,
                                                            const Pose2& X_RL, const Pose2& X_MR,
                                                            const slam::OccupancyGrid* map) {
  const double t = scan.utime * 1e-6;
  // A clock that runs backwards is a new episode (or a replayed log): start over.
  if (t < now_s_) reset();
  now_s_ = t;

  // Each beam's range from the robot (+inf: nothing within range_max_m; NaN: unknown) and
  // its return in the robot frame.
  const size_t n = scan.ranges_m.size();
  std::vector<double> range(n);
  std::vector<Vec2> pt(n);
  for (size_t i = 0; i < n; ++i) {
    double r = scan.ranges_m[i];
    if (std::isnan(r)) {
      range[i] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    if (r < scan.range_min_m) r = scan.range_min_m;  // -inf: too close to measure
    const double a = scan.angle_min_rad + i * scan.angle_increment_rad;
    pt[i] = X_RL.transform({r * std::cos(a), r * std::sin(a)});
    range[i] = std::hypot(pt[i].x, pt[i].y);
    if (!std::isfinite(r) || range[i] > p_.range_max_m) range[i] = kInf;
  }
  const bool full_circle = n > 2 && n * std::abs(scan.angle_increment_rad) > 2 * kPi - 1e-6;
  auto usable = [&](size_t i) { return std::isfinite(range[i]); };
  auto joined = [&](size_t i, size_t j) {
    if (!usable(i) || !usable(j)) return false;
    const double spacing_m = std::min(range[i], range[j]) * std::abs(scan.angle_increment_rad);
    return distance(pt[i], pt[j]) < std::max(p_.segment_gap_m, p_.segment_gap_beams * spacing_m);
  };

  // Runs of neighbouring returns; on a full circle a run may wrap past the last beam.
  std::vector<std::pair<size_t, size_t>> runs;  // [first, last] beam, last may be < first
  for (size_t i = 0; i < n;) {
    if (!usable(i)) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < n && joined(j, j + 1)) ++j;
    runs.push_back({i, j});
    i = j + 1;
  }
  if (full_circle && runs.size() > 1 && runs.front().first == 0 && runs.back().second == n - 1 &&
      joined(n - 1, 0)) {
    runs.back().second = runs.front().second;
    runs.erase(runs.begin());
  } else if (full_circle && runs.size() == 1 && runs.front().first == 0 && runs.front().second == n - 1) {
    runs.clear();  // one ring of returns all round: a room, nothing in it
  }

  // A run is an object in its own right only if what lies beside it is farther away: a
  // stretch of wall seen between two obstacles is bounded by nearer returns, and it slides
  // along the wall as the robot moves, which would read as walking.
  auto far_beside = [&](size_t edge, long neighbour) {
    if (neighbour < 0 || neighbour >= static_cast<long>(n)) {
      if (!full_circle) return false;
      neighbour = (neighbour + static_cast<long>(n)) % static_cast<long>(n);
    }
    const double r = range[static_cast<size_t>(neighbour)];
    if (std::isnan(r)) return false;
    return r > range[edge] + p_.foreground_m;  // +inf included
  };
  std::vector<Cluster> clusters;
  for (const auto& [first, last] : runs) {
    const size_t count = last >= first ? last - first + 1 : n - first + last + 1;
    if (static_cast<int>(count) < p_.min_points) continue;
    if (distance(pt[first], pt[last]) > p_.max_width_m) continue;
    if (!far_beside(first, static_cast<long>(first) - 1) || !far_beside(last, static_cast<long>(last) + 1))
      continue;
    Cluster c;
    for (size_t k = 0; k < count; ++k) {
      c.points_M.push_back(X_MR.transform(pt[(first + k) % n]));
      c.beams.push_back(static_cast<int>((first + k) % n));
    }
    size_t on_map = 0;
    for (const auto& q : c.points_M) {
      c.centre_M.x += q.x / count;
      c.centre_M.y += q.y / count;
      if (map && on_occupied(*map, q, p_.structure_occupied_pct)) ++on_map;
    }
    c.structure = map && on_map >= p_.structure_fraction * count;
    clusters.push_back(std::move(c));
  }

  // Nearest pairs first, each cluster and track used once.
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t c = 0; c < clusters.size(); ++c)
    for (size_t k = 0; k < tracks_.size(); ++k) {
      const double dt = t - last_seen_s_[k];
      const Vec2 predicted{tracks_[k].centre_M.x + tracks_[k].velocity_M_mps.x * dt,
                           tracks_[k].centre_M.y + tracks_[k].velocity_M_mps.y * dt};
      const double d = distance(clusters[c].centre_M, predicted);
      if (d < p_.gate_m) pairs.emplace_back(d, c, k);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<long> track_of(clusters.size(), -1);
  std::vector<char> track_taken(tracks_.size(), 0);
  for (const auto& [d, c, k] : pairs) {
    if (track_of[c] >= 0 || track_taken[k]) continue;
    track_of[c] = static_cast<long>(k);
    track_taken[k] = 1;
  }
  for (size_t c = 0; c < clusters.size(); ++c) {
    if (track_of[c] < 0) {
      track_of[c] = static_cast<long>(tracks_.size());
      TrackedObstacle fresh;
      fresh.id = next_id_++;
      tracks_.push_back(fresh);
      history_.emplace_back();
      last_seen_s_.push_back(t);
      track_taken.push_back(1);
    }
    const size_t k = static_cast<size_t>(track_of[c]);
    TrackedObstacle& tr = tracks_[k];
    auto& h = history_[k];
    h.push_back({t, clusters[c].centre_M});
    while (t - h.front().first > p_.window_s + 1e-9) h.pop_front();
    const double span = t - h.front().first;
    tr.velocity_M_mps = {};
    if (span >= p_.min_span_s - 1e-9)
      tr.velocity_M_mps = {(clusters[c].centre_M.x - h.front().second.x) / span,
                           (clusters[c].centre_M.y - h.front().second.y) / span};
    tr.centre_M = clusters[c].centre_M;
    tr.points_M = std::move(clusters[c].points_M);
    tr.beams = std::move(clusters[c].beams);
    tr.structure = clusters[c].structure;
    tr.has_velocity = span >= p_.min_span_s - 1e-9;
    tr.moving = !tr.structure && std::hypot(tr.velocity_M_mps.x, tr.velocity_M_mps.y) >= p_.moving_speed_mps;
    tr.has_moved = tr.has_moved || tr.moving;
    last_seen_s_[k] = t;
  }
  for (size_t k = 0; k < tracks_.size(); ++k)
    if (last_seen_s_[k] != t) tracks_[k].beams.clear();
  for (size_t k = tracks_.size(); k-- > 0;)
    if (t - last_seen_s_[k] > p_.lost_s) {
      tracks_.erase(tracks_.begin() + static_cast<long>(k));
      history_.erase(history_.begin() + static_cast<long>(k));
      last_seen_s_.erase(last_seen_s_.begin() + static_cast<long>(k));
    }
  return tracks_;
}

sensors::LaserScan ObstacleTracker::without_movers(const sensors::LaserScan& scan) const {
  sensors::LaserScan out = scan;
  for (const auto& tr : tracks_)
    if (!tr.structure && (tr.has_moved || !tr.has_velocity))
      for (int b : tr.beams)
        if (b >= 0 && static_cast<size_t>(b) < out.ranges_m.size())
          out.ranges_m[static_cast<size_t>(b)] = std::numeric_limits<float>::quiet_NaN();
  return out;
}

std::vector<Vec2> ObstacleTracker::predicted_points(const std::vector<double>& times_s) const {
  std::vector<Vec2> out;
  for (size_t k = 0; k < tracks_.size(); ++k) {
    const TrackedObstacle& tr = tracks_[k];
    if (!tr.moving) continue;
    const double unseen_s = now_s_ - last_seen_s_[k];  // a track missed by the latest scan
    for (double dt : times_s)
      for (const auto& q : tr.points_M)
        out.push_back({q.x + tr.velocity_M_mps.x * (unseen_s + dt),
                       q.y + tr.velocity_M_mps.y * (unseen_s + dt)});
  }
  return out;
}

}  // namespace activeslam::nav
