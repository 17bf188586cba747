#include "activeslam/sim/random_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "activeslam/common/rng.hpp"
#include "activeslam/sim/world_validate.hpp"
#include "random_world_parts.hpp"
#include "shapes.hpp"

namespace activeslam::sim {

namespace detail {

double min_distance(const WorldSpec& w, const Vec2& p, double radius) {
  b2Transform id;
  id.SetIdentity();
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : detail::static_shapes(w))
    best = std::min(best, detail::disc_distance(p, radius, s.shape(), id));
  return best;
}

ObstacleSpec random_static(const RandomWorldParams& P, const Area& area, Rng& rng) {
  ObstacleSpec o;
  const double size = rng.uniform(P.obstacle_min_m, P.obstacle_max_m);
  const double margin = size * 1.5 + 0.2;
  const Vec2 c{rng.uniform(area.x0 + margin, area.x1 - margin),
               rng.uniform(area.y0 + margin, area.y1 - margin)};
  switch (rng.uniform_int(0, 2)) {
    case 0:
      o.type = ObstacleType::kCylinder;
      o.center = c;
      o.radius_m = size;
      break;
    case 1:
      o.type = ObstacleType::kBox;
      o.center = c;
      o.size_m = {2 * size, 2 * size * rng.uniform(0.5, 1.5)};
      o.yaw_rad = rng.uniform(-kPi / 2, kPi / 2);
      break;
    default: {
      o.type = ObstacleType::kPolygon;
      const int n = rng.uniform_int(3, 6);
      const double phase = rng.uniform(0, 2 * kPi);
      for (int k = 0; k < n; ++k) {
        // Jittered regular polygon: stays convex while jitter < half the vertex spacing.
        const double a = phase + 2 * kPi * (k + rng.uniform(-0.2, 0.2)) / n;
        const double r = size * rng.uniform(0.8, 1.0);
        o.points.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
      }
      break;
    }
  }
  return o;
}

bool add_static_with_gap(const RandomWorldParams& P, WorldSpec& w, const ObstacleSpec& o) {
  if (o.type == ObstacleType::kPolygon && !detail::check_polygon(o.points).empty()) return false;
  WorldSpec with = w;
  with.obstacles.push_back(o);
  // Keep a gap to everything placed before, so that random worlds stay passable.
  b2Transform id;
  id.SetIdentity();
  const auto shapes = detail::static_shapes(with);
  const auto& mine = shapes.back();
  for (size_t k = 0; k + 1 < shapes.size(); ++k)
    if (!(detail::surface_distance(mine.shape(), id, shapes[k].shape(), id) > P.gap_m)) return false;
  w = std::move(with);
  return true;
}

bool person_segment_clear(const WorldSpec& w, const Vec2& a, const Vec2& b, double radius,
                          int intervals) {
  for (int k = 0; k <= intervals; ++k) {
    const double g = static_cast<double>(k) / intervals;
    const Vec2 q{a.x + g * (b.x - a.x), a.y + g * (b.y - a.y)};
    if (!(q.x > radius && q.y > radius && q.x < w.room.width_m - radius &&
          q.y < w.room.height_m - radius && min_distance(w, q, radius) > 0.05))
      return false;
  }
  return true;
}

}  // namespace detail

namespace {

using detail::add_static_with_gap;
using detail::min_distance;
using detail::random_static;

std::optional<WorldSpec> try_room(const RandomWorldParams& P, Rng& rng, std::uint64_t seed) {
  WorldSpec w;
  w.name = "random_" + std::to_string(seed);
  w.description = "Random world from seed " + std::to_string(seed);
  w.source = "<random world " + std::to_string(seed) + ">";
  w.room.width_m = rng.uniform(P.room_min_m, P.room_max_m);
  w.room.height_m = rng.uniform(P.room_min_m, P.room_max_m);
  const double r = w.robot.radius_m;

  const int n_static = rng.uniform_int(P.static_min, P.static_max);
  for (int i = 0, tries = 0; i < n_static && tries < 200; ++tries) {
    if (add_static_with_gap(P, w, random_static(P, {0.0, 0.0, w.room.width_m, w.room.height_m}, rng)))
      ++i;
  }

  auto free_point = [&](double clearance) -> std::optional<Vec2> {
    for (int t = 0; t < 500; ++t) {
      const Vec2 p{rng.uniform(r + clearance, w.room.width_m - r - clearance),
                   rng.uniform(r + clearance, w.room.height_m - r - clearance)};
      if (min_distance(w, p, r) > clearance) return p;
    }
    return std::nullopt;
  };
  std::optional<Vec2> start, goal;
  for (int t = 0; t < 200 && !goal; ++t) {
    start = free_point(P.start_goal_clearance_m);
    goal = free_point(P.start_goal_clearance_m);
    if (!start || !goal) return std::nullopt;
    if (distance(*start, *goal) < P.min_start_goal_distance_m) goal.reset();
  }
  if (!goal) return std::nullopt;
  w.robot.start = {start->x, start->y,
                   wrap_angle(std::atan2(goal->y - start->y, goal->x - start->x) +
                              rng.uniform(-kPi / 2, kPi / 2))};
  w.goal.position = *goal;

  // People cross the straight line from start to goal, so that they get in the way.
  const int n_people = rng.uniform_int(P.people_min, P.people_max);
  for (int i = 0, tries = 0; i < n_people && tries < 100; ++tries) {
    const double f = rng.uniform(0.3, 0.7);
    const Vec2 mid{start->x + f * (goal->x - start->x), start->y + f * (goal->y - start->y)};
    const double ang = std::atan2(goal->y - start->y, goal->x - start->x) + kPi / 2 +
                       rng.uniform(-0.5, 0.5);
    const double half = rng.uniform(P.person_route_half_min_m, P.person_route_half_max_m);
    ObstacleSpec p;
    p.type = ObstacleType::kPerson;
    p.radius_m = P.person_radius_m;
    p.speed_mps = rng.uniform(P.person_speed_min_mps, P.person_speed_max_mps);
    p.mode = PathMode::kPingPong;
    p.path = {{mid.x - half * std::cos(ang), mid.y - half * std::sin(ang)},
              {mid.x + half * std::cos(ang), mid.y + half * std::sin(ang)}};
    p.start_offset_m = rng.uniform(0.0, 2 * half);
    // People walk through static shapes in Box2D (they are kinematic): keep paths clear.
    if (!detail::person_segment_clear(w, p.path[0], p.path[1], p.radius_m, 20)) continue;
    const Vec2 p0 = person_position_at(p, 0.0);
    if (distance(p0, *start) < p.radius_m + r + 0.5) continue;
    p.center = p.path.front();
    w.obstacles.push_back(p);
    ++i;
  }
  try {
    validate_world(w);
  } catch (const WorldError&) {
    return std::nullopt;
  }
  return w;
}

// Drawn before anything else, so that room worlds of the room layout keep their draws.
WorldLayout draw_layout(const RandomWorldParams& P, Rng& rng) {
  if (P.layout != WorldLayout::kMix) return P.layout;
  return static_cast<WorldLayout>(rng.uniform_int(0, 2));
}

}  // namespace

WorldLayout layout_of(const RandomWorldParams& P, std::uint64_t seed) {
  Rng rng(seed, RngStream::kWorldGenerator);
  return draw_layout(P, rng);
}

WorldSpec generate_random_world(const RandomWorldParams& P, std::uint64_t seed) {
  if (!(P.person_route_half_min_m > 0.0 && P.person_route_half_min_m <= P.person_route_half_max_m))
    throw std::invalid_argument("generate_random_world: person_route_half_min_m must be in (0, " +
                                std::to_string(P.person_route_half_max_m) + "], got " +
                                std::to_string(P.person_route_half_min_m));
  Rng rng(seed, RngStream::kWorldGenerator);
  const WorldLayout layout = draw_layout(P, rng);
  for (int attempt = 0; attempt < 50; ++attempt) {
    std::optional<WorldSpec> w;
    switch (layout) {
      case WorldLayout::kOffice: w = detail::try_office(P, rng, seed); break;
      case WorldLayout::kCorridors: w = detail::try_corridors(P, rng, seed); break;
      default: w = try_room(P, rng, seed); break;
    }
    if (w) return *w;
  }
  throw std::runtime_error("generate_random_world: no valid world for seed " +
                           std::to_string(seed) + " with these parameters");
}

WorldSpec jitter_world(const WorldSpec& base, const JitterParams& J, std::uint64_t seed) {
  Rng rng(seed, RngStream::kWorldGenerator);
  for (int attempt = 0; attempt < 100; ++attempt) {
    WorldSpec w = base;
    auto shift = [&](double m) { return Vec2{rng.uniform(-m, m), rng.uniform(-m, m)}; };
    const Vec2 ds = shift(J.start_goal_m), dg = shift(J.start_goal_m);
    w.robot.start = {w.robot.start.x + ds.x, w.robot.start.y + ds.y,
                     wrap_angle(w.robot.start.yaw + rng.uniform(-J.start_yaw_rad, J.start_yaw_rad))};
    w.goal.position = {w.goal.position.x + dg.x, w.goal.position.y + dg.y};
    for (auto& o : w.obstacles) {
      const Vec2 d = shift(J.obstacle_m);
      o.center = {o.center.x + d.x, o.center.y + d.y};
      for (auto& p : o.points) p = {p.x + d.x, p.y + d.y};
      for (auto& p : o.path) p = {p.x + d.x, p.y + d.y};
    }
    w.name = base.name;
    w.source = base.source + " (jittered, seed " + std::to_string(seed) + ")";
    try {
      validate_world(w);
      return w;
    } catch (const WorldError&) {
    }
  }
  throw std::runtime_error("jitter_world: no valid jittered " + base.name + " for seed " +
                           std::to_string(seed));
}

}  // namespace activeslam::sim
