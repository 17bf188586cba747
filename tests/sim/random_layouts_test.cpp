#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "activeslam/sim/random_world.hpp"
#include "activeslam/sim/simulator.hpp"
#include "activeslam/sim/static_geometry.hpp"
#include "activeslam/sim/world_io.hpp"
#include "activeslam/sim/world_validate.hpp"

namespace activeslam::sim {
namespace {

// FNV-1a: a hash that is the same on every build, unlike std::hash.
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

// Trained and validated models were scored on seeds of the room family: its worlds must stay
// bit-identical. The hashes are of world_to_yaml text.
TEST(RandomLayouts, RoomLayoutWorldsAreUnchanged) {
  RandomWorldParams busy;
  busy.people_max = 2;
  busy.person_route_half_min_m = 0.5;
  const struct {
    const RandomWorldParams params;
    std::uint64_t seed;
    std::uint64_t hash;
  } cases[] = {
      {RandomWorldParams{}, 0, 0x06395ee0f92aae30ULL},
      {RandomWorldParams{}, 1, 0xbcd80656337ecb91ULL},
      {RandomWorldParams{}, 7, 0xb1f114bc4c0d6a84ULL},
      {RandomWorldParams{}, 123, 0xedcd901f7a50285bULL},
      {RandomWorldParams{}, 100000, 0x9168f874d5005321ULL},
      {busy, 3, 0xd4ce81c564540d49ULL},
      {busy, 42, 0x407c32ac129831b1ULL},
      {busy, 999, 0xb690e62fb403d150ULL},
  };
  for (const auto& c : cases)
    EXPECT_EQ(fnv1a(world_to_yaml(generate_random_world(c.params, c.seed))), c.hash)
        << "seed " << c.seed << ": 0x" << std::hex << fnv1a(world_to_yaml(generate_random_world(c.params, c.seed)));
}

// Independent of the generator's own check: the robot's disc on a 0.05 m raster of the true
// static geometry, flood-filled from the start. A cell is free when the disc grown by half a
// cell clears everything at its centre, so that a chain of free cells is a real path.
bool start_reaches_goal(const WorldSpec& w) {
  const StaticGeometry geo(w);
  const double h = 0.05, need = w.robot.radius_m + h / 2;
  const int cols = static_cast<int>(w.room.width_m / h), rows = static_cast<int>(w.room.height_m / h);
  auto idx = [&](int c, int r) { return static_cast<size_t>(r) * cols + c; };
  // 0 unknown, 1 free, 2 blocked. Distance is 1-Lipschitz: a cell's clearance bounds its
  // neighbours', which spares most distance queries in open space.
  std::vector<std::uint8_t> state(static_cast<size_t>(cols) * rows, 0);
  std::vector<double> bound(state.size(), 0.0);
  auto centre = [&](int c, int r) { return Vec2{(c + 0.5) * h, (r + 0.5) * h}; };
  auto visit = [&](int c, int r, double inherited) {
    if (c < 0 || r < 0 || c >= cols || r >= rows || state[idx(c, r)] != 0) return false;
    const Vec2 p = centre(c, r);
    const double wall = std::min({p.x, p.y, w.room.width_m - p.x, w.room.height_m - p.y});
    double d = inherited;
    if (d <= need) d = geo.distance_m(p);
    d = std::min(d, wall);
    state[idx(c, r)] = d > need ? 1 : 2;
    bound[idx(c, r)] = d;
    return d > need;
  };
  const int sc = static_cast<int>(w.robot.start.x / h), sr = static_cast<int>(w.robot.start.y / h);
  const int gc = static_cast<int>(w.goal.position.x / h), gr = static_cast<int>(w.goal.position.y / h);
  if (!visit(sc, sr, 0.0)) return false;
  std::deque<std::pair<int, int>> wave{{sc, sr}};
  while (!wave.empty()) {
    const auto [c, r] = wave.front();
    wave.pop_front();
    if (c == gc && r == gr) return true;
    const double inherited = bound[idx(c, r)] - h;
    for (const auto& [dc, dr] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}})
      if (visit(c + dc, r + dr, inherited)) wave.push_back({c + dc, r + dr});
  }
  return false;
}

double passage_m(const WorldSpec& w) { return 2 * w.robot.radius_m + 0.2; }

// People walk through static shapes (they are kinematic): every route must keep clear.
void expect_people_clear(const WorldSpec& w, const StaticGeometry& geo, std::uint64_t seed) {
  for (const auto& o : w.obstacles) {
    if (o.type != ObstacleType::kPerson) continue;
    ASSERT_GE(o.path.size(), 2u) << "seed " << seed;
    for (size_t i = 0; i + 1 < o.path.size(); ++i) {
      const int n = static_cast<int>(std::ceil(distance(o.path[i], o.path[i + 1]) / 0.02)) + 1;
      for (int k = 0; k <= n; ++k) {
        const double f = static_cast<double>(k) / n;
        const Vec2 q{o.path[i].x + f * (o.path[i + 1].x - o.path[i].x),
                     o.path[i].y + f * (o.path[i + 1].y - o.path[i].y)};
        ASSERT_GT(geo.distance_m(q), o.radius_m) << "seed " << seed << " person at " << q.x << ", " << q.y;
      }
    }
  }
}

// What every office and corridor world keeps: valid, buildable, the start and goal clear,
// a path between them, people within bounds and clear of static shapes.
void expect_sound(const RandomWorldParams& p, const WorldSpec& w, std::uint64_t seed) {
  ASSERT_NO_THROW(validate_world(w)) << "seed " << seed;
  EXPECT_NO_THROW(validate_world(parse_world_yaml(world_to_yaml(w), "gen.yaml"))) << "seed " << seed;
  Simulator sim(w, seed);
  EXPECT_GT(sim.clearance_m(), kContactMargin_m) << "seed " << seed;
  const StaticGeometry geo(w);
  const double r = w.robot.radius_m;
  for (const Vec2& q : {Vec2{w.robot.start.x, w.robot.start.y}, w.goal.position})
    EXPECT_GT(geo.distance_m(q), r + p.start_goal_clearance_m - 1e-6) << "seed " << seed;
  EXPECT_GE(distance({w.robot.start.x, w.robot.start.y}, w.goal.position), p.min_start_goal_distance_m);
  EXPECT_TRUE(start_reaches_goal(w)) << "seed " << seed;
  int people = 0;
  for (const auto& o : w.obstacles) {
    if (o.type != ObstacleType::kPerson) continue;
    ++people;
    EXPECT_LE(o.speed_mps, p.person_overtake_speed_max_mps + 1e-12) << "seed " << seed;
  }
  EXPECT_GE(people, p.people_min) << "seed " << seed;
  EXPECT_LE(people, p.people_max) << "seed " << seed;
  expect_people_clear(w, geo, seed);
}

RandomWorldParams busy(WorldLayout layout) {
  RandomWorldParams p;
  p.layout = layout;
  p.people_min = 1;
  p.people_max = 3;
  return p;
}

TEST(RandomLayouts, OfficeWorldsAreSoundWithDoorsWideEnough) {
  const RandomWorldParams p = busy(WorldLayout::kOffice);
  int walled_apart = 0, rooms_max = 0, multi_point_routes = 0, fast = 0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const WorldSpec w = generate_random_world(p, seed);
    expect_sound(p, w, seed);
    EXPECT_GE(w.room.width_m, p.office_width_min_m);
    EXPECT_LE(w.room.width_m, p.office_width_max_m);
    EXPECT_GE(w.room.height_m, p.office_height_min_m);
    EXPECT_LE(w.room.height_m, p.office_height_max_m);
    // Doors: the gaps between wall pieces on one line.
    std::map<std::pair<bool, double>, std::vector<std::pair<double, double>>> lines;
    for (const auto& wall : w.walls) {
      EXPECT_NEAR(wall.thickness_m, 0.1, 1e-12);
      const bool vertical = std::abs(wall.from.x - wall.to.x) < 1e-9;
      ASSERT_TRUE(vertical || std::abs(wall.from.y - wall.to.y) < 1e-9) << "seed " << seed;
      const double a = vertical ? wall.from.y : wall.from.x, b = vertical ? wall.to.y : wall.to.x;
      lines[{vertical, vertical ? wall.from.x : wall.from.y}].push_back({std::min(a, b), std::max(a, b)});
    }
    const StaticGeometry geo(w);
    int doors = 0;
    for (auto& [line, pieces] : lines) {
      std::sort(pieces.begin(), pieces.end());
      for (size_t i = 0; i + 1 < pieces.size(); ++i) {
        const double door = pieces[i + 1].first - pieces[i].second;
        ++doors;
        EXPECT_GE(door, passage_m(w)) << "seed " << seed;
        EXPECT_GE(door, p.door_min_m - 1e-9) << "seed " << seed;
        EXPECT_LE(door, p.door_max_m + 1e-9) << "seed " << seed;
        // No clutter in the doorway: the jambs are the nearest things to its middle.
        const double mid = (pieces[i].second + pieces[i + 1].first) / 2;
        const Vec2 c = line.first ? Vec2{line.second, mid} : Vec2{mid, line.second};
        EXPECT_GT(geo.distance_m(c), door / 2 - 0.01) << "seed " << seed;
        // ...and its approach on both sides is open for the robot.
        for (double s : {-1.0, 1.0}) {
          const Vec2 q = line.first ? Vec2{c.x + s * 0.6, c.y} : Vec2{c.x, c.y + s * 0.6};
          EXPECT_GT(geo.distance_m(q), passage_m(w) / 2) << "seed " << seed;
        }
      }
    }
    EXPECT_EQ(doors, static_cast<int>(w.walls.size()) / 2) << "seed " << seed;
    rooms_max = std::max(rooms_max, doors + 1);
    // Start and goal in different rooms: a wall stands on the straight line between them.
    const Vec2 s{w.robot.start.x, w.robot.start.y};
    const double d = distance(s, w.goal.position);
    walled_apart += geo.cast_ray(s, (w.goal.position.x - s.x) / d, (w.goal.position.y - s.y) / d, d) < d;
    for (const auto& o : w.obstacles) {
      multi_point_routes += o.type == ObstacleType::kPerson && o.path.size() > 2;
      fast += o.type == ObstacleType::kPerson && o.speed_mps > 0.4;
    }
  }
  EXPECT_GE(walled_apart, 40);
  EXPECT_GE(rooms_max, 5);
  EXPECT_GT(multi_point_routes, 10);  // people follow the route through doors
  EXPECT_GT(fast, 5);                 // some walk faster than the robot's cruise
}

TEST(RandomLayouts, CorridorWorldsAreSoundWithCorridorsWideEnough) {
  const RandomWorldParams p = busy(WorldLayout::kCorridors);
  int multi_point_routes = 0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const WorldSpec w = generate_random_world(p, seed);
    expect_sound(p, w, seed);
    // The blocks are axis-aligned boxes: between two of them, or a box and the room's side,
    // either nothing (they touch) or a corridor.
    std::vector<std::array<double, 4>> boxes;
    for (const auto& o : w.obstacles) {
      if (o.type == ObstacleType::kPerson) {
        multi_point_routes += o.path.size() > 2;
        continue;
      }
      ASSERT_EQ(o.type, ObstacleType::kBox) << "seed " << seed;
      EXPECT_EQ(o.yaw_rad, 0.0);
      boxes.push_back({o.center.x - o.size_m.x / 2, o.center.y - o.size_m.y / 2,
                       o.center.x + o.size_m.x / 2, o.center.y + o.size_m.y / 2});
    }
    EXPECT_GE(boxes.size(), 1u) << "seed " << seed;
    auto gap_ok = [&](double g) { return g < 1e-6 || g >= std::max(passage_m(w), p.corridor_min_m) - 1e-6; };
    for (size_t i = 0; i < boxes.size(); ++i) {
      const auto& a = boxes[i];
      for (double g : {a[0], a[1], w.room.width_m - a[2], w.room.height_m - a[3]})
        EXPECT_TRUE(gap_ok(g)) << "seed " << seed << " box " << i << " to the room's side " << g;
      for (size_t j = i + 1; j < boxes.size(); ++j) {
        const auto& b = boxes[j];
        const double gx = std::max({0.0, b[0] - a[2], a[0] - b[2]});
        const double gy = std::max({0.0, b[1] - a[3], a[1] - b[3]});
        EXPECT_TRUE(gap_ok(std::hypot(gx, gy))) << "seed " << seed << " boxes " << i << ", " << j;
      }
    }
  }
  EXPECT_GT(multi_point_routes, 10);  // people walk along the corridors, round corners
}

TEST(RandomLayouts, SameSeedSameWorldOtherSeedOtherWorld) {
  for (const WorldLayout l : {WorldLayout::kOffice, WorldLayout::kCorridors, WorldLayout::kMix}) {
    const RandomWorldParams p = busy(l);
    EXPECT_EQ(world_to_yaml(generate_random_world(p, 17)), world_to_yaml(generate_random_world(p, 17)));
    EXPECT_NE(world_to_yaml(generate_random_world(p, 17)), world_to_yaml(generate_random_world(p, 18)));
  }
}

TEST(RandomLayouts, MixDrawsEveryLayout) {
  RandomWorldParams p;
  p.layout = WorldLayout::kMix;
  std::map<std::string, int> kinds;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const WorldSpec w = generate_random_world(p, seed);
    ASSERT_NO_THROW(validate_world(w));
    const std::string kind = w.name.rfind("random_office_", 0) == 0      ? "office"
                             : w.name.rfind("random_corridors_", 0) == 0 ? "corridors"
                                                                         : "room";
    kinds[kind]++;
    EXPECT_EQ(to_string(layout_of(p, seed)), kind) << "seed " << seed;  // activeslam_eval --random's groups
  }
  EXPECT_EQ(kinds.size(), 3u);
  for (const auto& [k, n] : kinds) EXPECT_GE(n, 3) << k;
}

// Office and corridor worlds mix people who give way (social) with people who do not; the
// room family keeps its blind people; and social people walk a generated world without
// ever entering its walls.
TEST(RandomLayouts, PeopleAreBlindOrSocialInOfficesAndCorridors) {
  for (const auto layout : {WorldLayout::kOffice, WorldLayout::kCorridors}) {
    SCOPED_TRACE(to_string(layout));
    RandomWorldParams p;
    p.layout = layout;
    p.people_min = 1;
    p.people_max = 3;
    int social = 0, blind = 0;
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      const WorldSpec w = generate_random_world(p, seed);
      for (const auto& o : w.obstacles)
        if (o.type == ObstacleType::kPerson) (o.behavior == PersonBehavior::kSocial ? social : blind)++;
      if (seed < 3 && social > 0) {
        Simulator sim(w, seed);
        const StaticGeometry geometry(w);
        for (int k = 0; k < 300 && !sim.last_result().done(); ++k) {
          sim.step({0.0, 0.0});
          for (const auto& o : sim.ground_truth().obstacles) {
            if (o.type != ObstacleType::kPerson) continue;
            ASSERT_GT(geometry.distance_m({o.X_WO.x, o.X_WO.y}),
                      w.obstacles[static_cast<size_t>(o.index)].radius_m - 1e-3);
          }
        }
      }
    }
    EXPECT_GE(social, 5);
    EXPECT_GE(blind, 5);
    p.person_social_prob = 0.0;
    for (std::uint64_t seed = 0; seed < 5; ++seed)
      for (const auto& o : generate_random_world(p, seed).obstacles)
        EXPECT_EQ(o.behavior, PersonBehavior::kBlind);
  }
  RandomWorldParams room;
  room.people_max = 3;
  for (std::uint64_t seed = 0; seed < 10; ++seed)
    for (const auto& o : generate_random_world(room, seed).obstacles) EXPECT_EQ(o.behavior, PersonBehavior::kBlind);
}

TEST(RandomLayouts, LayoutNamesReadBothWays) {
  for (const auto& [l, name] : kWorldLayoutNames) {
    EXPECT_STREQ(to_string(l), name);
    EXPECT_EQ(parse_world_layout(name), l);
  }
  EXPECT_EQ(RandomWorldParams{}.layout, WorldLayout::kRoom);
  EXPECT_THROW(parse_world_layout("maze"), std::invalid_argument);
}

}  // namespace
}  // namespace activeslam::sim
