#include "activeslam/nav/grid_path.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "activeslam/nav/dwa.hpp"

namespace activeslam::nav {
namespace {

// A grid at 5 cm of width x height cells, all free.
slam::OccupancyGrid free_grid(int width, int height) {
  slam::OccupancyGrid g;
  g.resolution_m = 0.05;
  g.width = width;
  g.height = height;
  g.cells.assign(static_cast<size_t>(g.width * g.height), 0);
  return g;
}

// A 4 x 3 m grid at 5 cm, all free, with a wall across x = 2 m from y = 0 to y = 2.2 m.
slam::OccupancyGrid walled_room() {
  slam::OccupancyGrid g = free_grid(80, 60);
  for (int y = 0; y < 44; ++y)
    for (int x = 39; x <= 40; ++x) g.cells[static_cast<size_t>(y * g.width + x)] = 100;
  return g;
}

double clearance_to_wall(const Vec2& p) {
  // The wall occupies x in [1.95, 2.05], y in [0, 2.2].
  const double dx = std::max(0.0, std::abs(p.x - 2.0) - 0.05);
  const double dy = std::max(0.0, p.y - 2.2);
  return std::hypot(dx, dy);
}

TEST(GridPath, GoesAroundAWallAndKeepsOffIt) {
  const auto g = walled_room();
  const auto path = plan_grid_path(g, {1.0, 1.0}, {3.0, 1.0});
  ASSERT_TRUE(path);
  EXPECT_NEAR(path->back().x, 3.0, 1e-9);
  double top = 0, closest = 1e9;
  for (const auto& p : *path) {
    top = std::max(top, p.y);
    closest = std::min(closest, clearance_to_wall(p));
  }
  EXPECT_GT(top, 2.2);          // over the end of the wall
  EXPECT_GT(closest, 0.22);     // never inside the lethal band
}

TEST(GridPath, UnknownIsFreeAndExtraObstaclesCount) {
  auto g = walled_room();
  for (auto& c : g.cells) if (c == 0) c = -1;  // nothing seen yet but the wall
  ASSERT_TRUE(plan_grid_path(g, {1.0, 1.0}, {3.0, 1.0}));
  // The gap over the wall closed by scan points (a person standing there): the only way
  // left is through the lethal band, which the planner takes only because it must.
  std::vector<Vec2> person;
  for (double y = 2.2; y <= 3.0; y += 0.05) person.push_back({2.0, y});
  const auto blocked = plan_grid_path(g, {1.0, 1.0}, {3.0, 1.0}, {}, person);
  ASSERT_TRUE(blocked);
  const auto open = plan_grid_path(g, {1.0, 1.0}, {3.0, 1.0});
  double len_blocked = 0, len_open = 0;
  for (size_t i = 1; i < blocked->size(); ++i) len_blocked += distance((*blocked)[i - 1], (*blocked)[i]);
  for (size_t i = 1; i < open->size(); ++i) len_open += distance((*open)[i - 1], (*open)[i]);
  EXPECT_NE(len_blocked, len_open);
}

// A goal the map has not reached yet (5 m beyond its edge, behind its wall): the path
// leaves the grid through unknown space instead of stopping at the grid's edge.
TEST(GridPath, AGoalBeyondTheGridIsPlannedToThroughUnknownSpace) {
  const auto g = walled_room();
  const auto path = plan_grid_path(g, {1.0, 1.0}, {9.0, 1.0});
  ASSERT_TRUE(path);
  EXPECT_NEAR(path->back().x, 9.0, 1e-9);
  double top = 0;
  for (const auto& p : *path) top = std::max(top, p.y);
  EXPECT_GT(top, 2.2);  // round the wall's end
  // The path's last cell before the goal is next to it, not at the grid's edge (x = 4 m).
  EXPECT_LT(std::hypot((*path)[path->size() - 2].x - 9.0, (*path)[path->size() - 2].y - 1.0), 0.1);
  EXPECT_TRUE(plan_grid_path(g, {1.0, 1.0}, {-3.0, -2.0}));
}

// A 10 m wide room at 5 cm, `height` cells high, walled round, with a solid block from
// x = 1.5 to 8.5 m over rows [block_from, block_to).
slam::OccupancyGrid block_loop(int height, int block_from, int block_to) {
  slam::OccupancyGrid g = free_grid(200, height);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const bool border = x == 0 || y == 0 || x == g.width - 1 || y == g.height - 1;
      const bool block = x >= 30 && x < 170 && y >= block_from && y < block_to;
      if (border || block) g.cells[static_cast<size_t>(y * g.width + x)] = 100;
    }
  return g;
}

// Two 1.5 m corridors (y 0-1.5 and 4.5-6) joined at both ends (x 0-1.5 and 8.5-10) round a
// solid block: from (2, 0.75) to (8, 0.75) the south corridor is 6 m, the way round 13 m.
slam::OccupancyGrid corridor_loop() { return block_loop(120, 30, 90); }

double highest_y(const std::vector<Vec2>& path) {
  double top = 0;
  for (const auto& p : path) top = std::max(top, p.y);
  return top;
}

TEST(GridPath, APersonWalkingDownTheCorridorAtTheRobotSendsItTheOtherWayRound) {
  const auto g = corridor_loop();
  const Vec2 start{2.0, 0.75}, goal{8.0, 0.75};
  const auto free_path = plan_grid_path(g, start, goal);
  ASSERT_TRUE(free_path);
  EXPECT_LT(highest_y(*free_path), 1.5);  // straight down the south corridor
  // Head-on, 4 m ahead: the robot would meet the person in the corridor.
  const auto head_on = plan_grid_path(g, start, goal, {}, {}, {{{6.0, 0.75}, {-0.4, 0.0}}});
  ASSERT_TRUE(head_on);
  EXPECT_GT(highest_y(*head_on), 4.5);  // round through the north corridor
  // Walking the same way, ahead of the robot: followed.
  const auto ahead = plan_grid_path(g, start, goal, {}, {}, {{{4.0, 0.75}, {0.4, 0.0}}});
  ASSERT_TRUE(ahead);
  EXPECT_LT(highest_y(*ahead), 1.5);
  // The same person with the band off.
  GridPathParams off;
  off.mover_horizon_s = 0;
  const auto ignored = plan_grid_path(g, start, goal, off, {}, {{{6.0, 0.75}, {-0.4, 0.0}}});
  ASSERT_TRUE(ignored);
  EXPECT_LT(highest_y(*ignored), 1.5);
}

// A person 7.5 m down the corridor walks at the robot, their heading measured 10 degrees off
// (it points into the corridor's wall): the walk swept along the headings either side of it
// still runs down the corridor toward the robot, where along the measured heading alone it
// ends at the wall before it reaches the robot's way.
TEST(GridPath, AWalkersHeadingMeasuredOffStillCostsTheCorridorTheyWalk) {
  const auto g = corridor_loop();
  const Vec2 start{2.0, 0.75}, goal{6.0, 0.75};
  const double off = 10.0 * kPi / 180;
  const std::vector<MoverPrediction> walker{{{9.5, 0.75}, {-0.4 * std::cos(off), 0.4 * std::sin(off)}}};
  const auto swept = plan_grid_path(g, start, goal, {}, {}, walker);
  ASSERT_TRUE(swept);
  EXPECT_GT(highest_y(*swept), 4.5);  // round through the north corridor
  GridPathParams measured_only;
  measured_only.mover_heading_spread_rad = 0;
  const auto straight = plan_grid_path(g, start, goal, measured_only, {}, walker);
  ASSERT_TRUE(straight);
  EXPECT_LT(highest_y(*straight), 1.5);
}

// Two ways round a block, the south one 0.4 m shorter. A replan given the path being driven
// (the north one) keeps it, on from its point nearest the robot; without the hysteresis it
// takes the shorter; a person walking down the north corridor at the robot sends it south.
TEST(GridPath, AReplanKeepsThePathBeingDrivenUnlessAnotherIsClearlyCheaper) {
  const auto g = block_loop(124, 32, 94);  // corridors y 0-1.6 and 4.7-6.2
  const Vec2 start{1.0, 3.0}, goal{9.0, 3.0};
  // The path's y halfway along the block: south below it, north above.
  const auto way_round = [](const std::vector<Vec2>& path) {
    Vec2 mid = path.front();
    for (const auto& p : path)
      if (std::abs(p.x - 5.0) < std::abs(mid.x - 5.0)) mid = p;
    return mid.y;
  };
  const auto shortest = plan_grid_path(g, start, goal);
  ASSERT_TRUE(shortest);
  ASSERT_LT(way_round(*shortest), 1.6);  // south
  // The north way, as the robot drives it (planned while a person walked the south corridor).
  const auto north = plan_grid_path(g, start, goal, {}, {}, {{{6.0, 0.8}, {-0.4, 0.0}}});
  ASSERT_TRUE(north);
  ASSERT_GT(way_round(*north), 4.7);
  const Vec2 on_north = (*north)[north->size() / 4];
  const auto kept = plan_grid_path(g, on_north, goal, {}, {}, {}, *north);
  ASSERT_TRUE(kept);
  EXPECT_GT(way_round(*kept), 4.7);
  EXPECT_LT(distance(kept->front(), on_north), 0.06);  // on from where the robot is
  EXPECT_LT(kept->size(), north->size());
  const auto kept_at_start = plan_grid_path(g, start, goal, {}, {}, {}, *north);
  ASSERT_TRUE(kept_at_start);
  EXPECT_GT(way_round(*kept_at_start), 4.7);
  GridPathParams no_hysteresis;
  no_hysteresis.keep_path_cost = 0;
  const auto fresh = plan_grid_path(g, start, goal, no_hysteresis, {}, {}, *north);
  ASSERT_TRUE(fresh);
  EXPECT_LT(way_round(*fresh), 1.6);
  const auto walked_at = plan_grid_path(g, start, goal, {}, {}, {{{6.0, 5.4}, {-0.4, 0.0}}}, *north);
  ASSERT_TRUE(walked_at);
  EXPECT_LT(way_round(*walked_at), 1.6);
}

// In an open room: a person walking at the robot is passed to the side, well clear of the
// line they walk; one crossing the robot's way, or walking it ahead of the robot, is not
// planned round (the DWA lets the crossing one pass).
TEST(GridPath, InTheOpenAPersonWalkingAtTheRobotIsPassedToTheSide) {
  const auto g = free_grid(120, 80);
  const Vec2 start{0.5, 2.0}, goal{5.5, 2.0};
  const auto off_line = [](const std::vector<Vec2>& path) {
    double most = 0;
    for (const auto& p : path) most = std::max(most, std::abs(p.y - 2.0));
    return most;
  };
  const auto head_on = plan_grid_path(g, start, goal, {}, {}, {{{4.5, 2.0}, {-0.4, 0.0}}});
  ASSERT_TRUE(head_on);
  EXPECT_GT(off_line(*head_on), 0.8);
  const auto crossing = plan_grid_path(g, start, goal, {}, {}, {{{3.0, 0.5}, {0.0, 0.4}}});
  ASSERT_TRUE(crossing);
  EXPECT_LT(off_line(*crossing), 0.1);
  const auto ahead = plan_grid_path(g, start, goal, {}, {}, {{{2.0, 2.0}, {0.4, 0.0}}});
  ASSERT_TRUE(ahead);
  EXPECT_LT(off_line(*ahead), 0.1);
}

TEST(GridPath, LookaheadWalksAlongThePath) {
  const std::vector<Vec2> path{{0, 0}, {1, 0}, {1, 1}};
  const Vec2 p = lookahead_point(path, {0.1, 0.05}, 1.5);
  EXPECT_NEAR(p.x, 1.0, 1e-9);
  EXPECT_NEAR(p.y, 0.5, 1e-9);
  EXPECT_NEAR(lookahead_point(path, {0, 0}, 10).y, 1.0, 1e-9);
}

TEST(Dwa, HeadsForTheTargetAndRefusesArcsIntoObstacles) {
  const Twist free = dwa_command({}, {2.0, 0.0});
  EXPECT_NEAR(free.omega_radps, 0.0, 0.15);
  EXPECT_GT(free.v_mps, 0.3);
  // A wall of points 0.5 m ahead across the way: no straight arc is safe.
  std::vector<Vec2> wall;
  for (double y = -1.0; y <= 1.0; y += 0.05) wall.push_back({0.5, y});
  // By default it may creep at the wall (safe over its 1.5 s horizon); rolling slow arcs out
  // 0.5 m makes it turn away instead.
  DwaParams p;
  p.min_arc_m = 0.5;
  const Twist t = dwa_command(wall, {2.0, 0.0}, p);
  EXPECT_GT(std::abs(t.omega_radps), 0.3);
  // Whatever it picks keeps the disc clear of every point over at least 0.5 m of its arc.
  double x = 0, y = 0, th = 0, clearance = 1e9;
  const int steps = static_cast<int>(std::lround(std::max(1.5, 0.5 / std::max(t.v_mps, 1e-3)) / 0.1));
  for (int k = 0; k < steps; ++k) {
    x += t.v_mps * 0.1 * std::cos(th + 0.05 * t.omega_radps);
    y += t.v_mps * 0.1 * std::sin(th + 0.05 * t.omega_radps);
    th += t.omega_radps * 0.1;
    for (const auto& o : wall) clearance = std::min(clearance, std::hypot(o.x - x, o.y - y));
  }
  EXPECT_GT(clearance, p.robot_radius_m + p.safety_m);
}

// Where the tracked people will be counts: an arc that meets a person crossing ahead is
// refused though the scan's still points leave it free, and a person who refuses every arc is
// never dodged by driving into a wall.
TEST(Dwa, ChecksArcsAgainstMoversAndNeverEscapesIntoAWall) {
  DwaParams p;
  p.allow_stop = true;
  const int n = static_cast<int>(std::lround(p.moving_horizon_s / p.sim_dt_s));
  // A person crossing from the right 1 m ahead at 0.6 m/s, across the straight line at 1.6 s.
  MovingObstacles crossing;
  for (int k = 1; k <= n; ++k) crossing.points_R.push_back({{1.0, -1.0 + 0.6 * k * p.sim_dt_s}});
  const Twist blind = dwa_command({}, {3.0, 0.0}, p);
  const Twist seeing = dwa_command({}, {3.0, 0.0}, p, crossing);
  EXPECT_GT(blind.v_mps, 0.3);
  EXPECT_NEAR(blind.omega_radps, 0.0, 0.15);
  EXPECT_TRUE(seeing.v_mps < 0.3 || std::abs(seeing.omega_radps) > 0.15)
      << seeing.v_mps << " " << seeing.omega_radps;

  // A wall 0.6 m ahead and a person coming up from behind at 1 m/s: every arc is refused;
  // the escape may head for the wall, but keeps clear of it for as long as it is driven
  // before the next decision.
  std::vector<Vec2> walls;
  for (double y = -1.0; y <= 1.0; y += 0.05) walls.push_back({0.6, y});
  MovingObstacles head_on;
  for (int k = 1; k <= n; ++k) {
    const double x = -1.0 + 1.0 * k * p.sim_dt_s;
    head_on.points_R.push_back({{x, -0.2}, {x, 0.0}, {x, 0.2}});
  }
  const Twist t = dwa_command(walls, {3.0, 0.0}, p, head_on);
  double x = 0, y = 0, th = 0, clearance = 1e9;
  for (int k = 0; k < static_cast<int>(std::lround(p.escape_commit_s / p.sim_dt_s)); ++k) {
    x += t.v_mps * p.sim_dt_s * std::cos(th + 0.5 * t.omega_radps * p.sim_dt_s);
    y += t.v_mps * p.sim_dt_s * std::sin(th + 0.5 * t.omega_radps * p.sim_dt_s);
    th += t.omega_radps * p.sim_dt_s;
    for (const auto& o : walls) clearance = std::min(clearance, std::hypot(o.x - x, o.y - y));
  }
  EXPECT_GT(clearance, p.robot_radius_m + p.safety_m) << t.v_mps << " " << t.omega_radps;
}

// How much nearer the target the end of the arc (v, w) driven for horizon_s lies.
double arc_progress_m(const DwaParams& p, const Twist& c, const Vec2& target) {
  double x = 0, y = 0, th = 0;
  const int steps = static_cast<int>(std::lround(p.horizon_s / p.sim_dt_s));
  for (int k = 0; k < steps; ++k) {
    x += c.v_mps * p.sim_dt_s * std::cos(th + 0.5 * c.omega_radps * p.sim_dt_s);
    y += c.v_mps * p.sim_dt_s * std::sin(th + 0.5 * c.omega_radps * p.sim_dt_s);
    th += c.omega_radps * p.sim_dt_s;
  }
  return std::hypot(target.x, target.y) - std::hypot(target.x - x, target.y - y);
}

// A person 1.1 m ahead, a little to the right, walks off to the left and toward the robot;
// the target is 3 m away, 29 degrees left. The plain DWA's best arc curls right, away from
// the target; waiting for movers takes an arc that gains at least a quarter of its length.
TEST(Dwa, WaitsForAPersonRatherThanWanderOff) {
  DwaParams p;
  p.allow_stop = true;
  const int n = static_cast<int>(std::lround(p.moving_horizon_s / p.sim_dt_s));
  MovingObstacles person;
  for (int k = 1; k <= n; ++k) {
    const double cx = 1.1 - 0.3 * k * p.sim_dt_s, cy = -0.4 + 0.3 * k * p.sim_dt_s;
    person.points_R.push_back({{cx, cy}, {cx + 0.07, cy + 0.18}, {cx + 0.07, cy - 0.18}});
  }
  const Vec2 target{3.0 * std::cos(0.5), 3.0 * std::sin(0.5)};
  const Twist wander = dwa_command({}, target, p, person);
  p.wait_for_movers = true;
  const Twist wait = dwa_command({}, target, p, person);
  ASSERT_GT(wander.v_mps, 0.0);
  EXPECT_LT(arc_progress_m(p, wander, target), p.wait_min_progress * wander.v_mps * p.horizon_s);
  EXPECT_TRUE(wait.v_mps == 0.0 ||
              arc_progress_m(p, wait, target) >= p.wait_min_progress * wait.v_mps * p.horizon_s)
      << "drove at " << wait.v_mps << " m/s, turning " << wait.omega_radps;
  // Nobody about: the same command as without the rule.
  p.wait_for_movers = false;
  const Twist alone = dwa_command({}, target, p);
  p.wait_for_movers = true;
  EXPECT_EQ(dwa_command({}, target, p).v_mps, alone.v_mps);
  EXPECT_EQ(dwa_command({}, target, p).omega_radps, alone.omega_radps);
}

TEST(Dwa, StepsAsideForAPersonWalkingDownTheCorridorAtIt) {
  DwaParams p;
  p.allow_stop = true;
  const int n = static_cast<int>(std::lround(p.moving_horizon_s / p.sim_dt_s));
  // A 1.5 m corridor along x, the robot on its centre line facing +x, a person on the same
  // line 2 m ahead walking at it at 0.5 m/s; its target is straight on, past the person.
  std::vector<Vec2> walls;
  for (double x = -2.0; x <= 4.0; x += 0.05) walls.push_back({x, 0.75}), walls.push_back({x, -0.75});
  MovingObstacles person;
  for (int k = 1; k <= n; ++k) {
    const double cx = 2.0 - 0.5 * k * p.sim_dt_s;
    person.points_R.push_back({{cx - 0.25, 0.0}, {cx - 0.18, 0.18}, {cx - 0.18, -0.18}});
  }
  // Driven in closed loop at 5 Hz, moving the person and the walls into the robot frame.
  double x = 0, y = 0, th = 0, nearest = 1e9;
  for (int step = 0; step < 25; ++step) {
    const double t_s = step * 0.2;
    const Pose2 X_WR{x, y, th};
    const Pose2 X_RW = X_WR.inverse();
    std::vector<Vec2> walls_R;
    for (const auto& w : walls) walls_R.push_back(X_RW.transform(w));
    MovingObstacles moving;
    for (int k = 1; k <= n; ++k) {
      moving.points_R.emplace_back();
      const double cx = 2.0 - 0.5 * (t_s + k * p.sim_dt_s);
      for (const Vec2 q : {Vec2{cx - 0.25, 0.0}, Vec2{cx - 0.18, 0.18}, Vec2{cx - 0.18, -0.18}})
        moving.points_R.back().push_back(X_RW.transform(q));
    }
    const Twist c = dwa_command(walls_R, X_RW.transform(Vec2{4.0, 0.0}), p, moving);
    for (int k = 0; k < 2; ++k) {  // 0.2 s at sim_dt_s
      x += c.v_mps * p.sim_dt_s * std::cos(th + 0.5 * c.omega_radps * p.sim_dt_s);
      y += c.v_mps * p.sim_dt_s * std::sin(th + 0.5 * c.omega_radps * p.sim_dt_s);
      th += c.omega_radps * p.sim_dt_s;
    }
    const double cx = 2.0 - 0.5 * (t_s + 0.2);
    nearest = std::min(nearest, std::hypot(cx - x, y) - 0.25);
    ASSERT_LT(std::abs(y), 0.75 - p.robot_radius_m) << "into the wall at step " << step;
  }
  // The person's disc (0.25 m) never touches the robot's (0.177 m).
  EXPECT_GT(nearest, p.robot_radius_m) << "the robot waited in the person's path";
}

// A robot at the origin facing +x in a straight corridor (walls at y = +-half_width_m from
// x_from_m to x_to_m), a person who does not react walking with centre person(t_s), the target
// at (target_x_m, 0): the DWA decides 20 times, each command driven 0.4 s. Returns how near the
// person came (robot centre to the person's disc), and checks the robot never ran into a wall.
template <class Person>
double corridor_nearest_m(const DwaParams& p, double x_from_m, double x_to_m, double half_width_m,
                          const Person& person, double target_x_m) {
  const int n = static_cast<int>(std::lround(p.moving_horizon_s / p.sim_dt_s));
  std::vector<Vec2> walls;
  for (double x = x_from_m; x <= x_to_m; x += 0.05)
    walls.push_back({x, half_width_m}), walls.push_back({x, -half_width_m});
  const double facing = person(0.0).x < 0 ? 1.0 : -1.0;  // the side of its disc toward the robot
  double x = 0, y = 0, th = 0, nearest = 1e9;
  for (int step = 0; step < 20; ++step) {
    const double t_s = step * 0.2;
    const Pose2 X_RW = Pose2{x, y, th}.inverse();
    std::vector<Vec2> walls_R;
    for (const auto& w : walls) walls_R.push_back(X_RW.transform(w));
    MovingObstacles moving;
    for (int k = 1; k <= n; ++k) {
      moving.points_R.emplace_back();
      const Vec2 c = person(t_s + k * p.sim_dt_s);
      for (double a = -1.2; a <= 1.21; a += 0.4)  // the arc of its disc that faces the robot
        moving.points_R.back().push_back(X_RW.transform(Vec2{c.x + facing * 0.25 * std::cos(a), c.y + 0.25 * std::sin(a)}));
    }
    const Twist c = dwa_command(walls_R, X_RW.transform(Vec2{target_x_m, 0.0}), p, moving);
    for (int k = 0; k < 2; ++k) {
      x += c.v_mps * p.sim_dt_s * std::cos(th + 0.5 * c.omega_radps * p.sim_dt_s);
      y += c.v_mps * p.sim_dt_s * std::sin(th + 0.5 * c.omega_radps * p.sim_dt_s);
      th += c.omega_radps * p.sim_dt_s;
      const Vec2 q = person(t_s + (k + 1) * p.sim_dt_s);
      nearest = std::min(nearest, std::hypot(q.x - x, q.y - y) - 0.25);
    }
    EXPECT_LT(std::abs(y), half_width_m - p.robot_radius_m) << "into the wall at step " << step;
  }
  return nearest;
}

// A person who does not react comes up from behind at 0.7 m/s, nearly on the robot's line in a
// 2.4 m corridor, 0.31 m behind it, disc to disc. At the cruising 0.4 m/s and 1 rad/s no arc
// gets the robot out of the way in time; at the escape's limits (the base's 0.7 m/s, 1.5 rad/s)
// the sidestep clears it.
double overtaken_nearest_m(const DwaParams& p) {
  return corridor_nearest_m(p, -3.0, 10.0, 1.2, [](double t_s) { return Vec2{-0.74 + 0.7 * t_s, -0.06}; }, 10.0);
}

TEST(Dwa, HurriesOutOfTheWayOfAFasterPersonFromBehind) {
  DwaParams p;
  p.allow_stop = true;
  p.wait_for_movers = true;
  EXPECT_LT(overtaken_nearest_m(p), p.robot_radius_m) << "the cruising limits were enough";
  p.escape_max_speed_mps = 0.7;
  p.escape_max_yaw_rate_radps = 1.5;
  EXPECT_GT(overtaken_nearest_m(p), p.robot_radius_m + 0.05);
}

// A person who does not react walks at the robot from 0.95 m ahead (centre to centre), 0.1 m
// off its line, at 0.53 m/s, in a 2.2 m corridor; the target lies beyond the person. The lane is
// left soonest by backing off to the side: a forward escape must first turn its back to the
// person, and is caught while it turns.
double faced_nearest_m(const DwaParams& p) {
  return corridor_nearest_m(p, -4.0, 6.0, 1.1, [](double t_s) { return Vec2{0.95 - 0.53 * t_s, 0.1}; }, 5.0);
}

TEST(Dwa, BacksOffToTheSideFromAPersonWalkingAtIt) {
  DwaParams p;
  p.allow_stop = true;
  p.wait_for_movers = true;
  p.escape_max_speed_mps = 0.7;
  p.escape_max_yaw_rate_radps = 1.5;
  const double forward = faced_nearest_m(p);
  p.escape_reverse_speed_mps = 0.7;
  const double backing = faced_nearest_m(p);
  EXPECT_LT(forward, p.robot_radius_m) << "a forward escape was enough";
  EXPECT_GT(backing, p.robot_radius_m + 0.05);
}

// A door's jamb at the robot's side, nearer than radius + safety: arcs that come no nearer
// are driven, where refusing them all left the robot turning in place beside the jamb.
TEST(Dwa, DrivesAwayFromAJambItIsAlreadyTooCloseTo) {
  DwaParams p;
  p.allow_stop = true;
  std::vector<Vec2> jamb;
  for (double x = -0.3; x <= 0.05; x += 0.025) jamb.push_back({x, 0.21});
  ASSERT_LT(0.21, p.robot_radius_m + p.safety_m);
  const Twist t = dwa_command(jamb, {2.0, -0.3}, p);
  EXPECT_GT(t.v_mps, 0.2) << t.omega_radps;
}

// A wall 0.3 m ahead, the target beyond it and nobody about: every moving arc is refused, and
// standing still, facing the target best, would stand for good; it turns instead.
TEST(Dwa, NeverStandsStillWhereNothingMoves) {
  DwaParams p;
  p.allow_stop = true;
  p.wait_for_movers = true;
  std::vector<Vec2> wall;
  for (double y = -1.0; y <= 1.0; y += 0.05) wall.push_back({0.3, y});
  const Twist t = dwa_command(wall, {2.0, 0.0}, p);
  EXPECT_EQ(t.v_mps, 0.0);
  EXPECT_NE(t.omega_radps, 0.0);
}

// Straight on toward a wall 0.9 m ahead, a person who reaches the foot of the wall 2.7 s from
// now: driven through the wall the arc would be past the person's spot by then; stopped at the
// wall, as it must be, it is in the person's way, and refused.
TEST(Dwa, ArcsTowardAWallAreHeldThereAgainstMovers) {
  DwaParams p;
  std::vector<Vec2> wall;
  for (double y = -1.5; y <= 1.5; y += 0.05) wall.push_back({0.9, y});
  const int n = static_cast<int>(std::lround(p.moving_horizon_s / p.sim_dt_s));
  MovingObstacles person;
  for (int k = 1; k <= n; ++k)
    person.points_R.push_back({k >= 27 ? Vec2{0.62, 0.0} : Vec2{0.62, 6.0}});
  const Twist t = dwa_command(wall, {3.0, 0.0}, p, person);
  EXPECT_FALSE(t.v_mps == p.max_speed_mps && t.omega_radps == 0.0);
}

// The lookahead past a jamb, seen across it, is brought nearer along the path so that the line
// to it clears the jamb by the robot's radius; without a jamb it stays where it was.
TEST(GridPath, VisibleLookaheadStopsShortOfCuttingACorner) {
  // Along y = 0 to x = 1, then up x = 1: a corner at (1, 0) with a jamb point just inside it.
  std::vector<Vec2> path;
  for (double x = 0.0; x <= 1.0 + 1e-9; x += 0.05) path.push_back({x, 0.0});
  for (double y = 0.05; y <= 1.0 + 1e-9; y += 0.05) path.push_back({1.0, y});
  const std::vector<Vec2> jamb{{0.85, 0.15}};
  const Vec2 far = visible_lookahead_point(path, {0.4, 0.0}, 1.0, {}, 0.17, 0.3);
  EXPECT_NEAR(far.x, 1.0, 1e-9);
  EXPECT_NEAR(far.y, 0.4, 1e-9);
  const Vec2 q = visible_lookahead_point(path, {0.4, 0.0}, 1.0, jamb, 0.17, 0.3);
  EXPECT_LT(q.y, 0.4 - 1e-9);
  // The line from the robot to it keeps 0.17 m off the jamb.
  const double dx = q.x - 0.4, dy = q.y, len = std::hypot(dx, dy);
  const double f = std::clamp(((0.85 - 0.4) * dx + 0.15 * dy) / (len * len), 0.0, 1.0);
  EXPECT_GE(std::hypot(0.4 + f * dx - 0.85, f * dy - 0.15), 0.17);
  // Never nearer than the floor, even where nothing clears.
  const Vec2 blocked = visible_lookahead_point(path, {0.4, 0.0}, 1.0, {{0.45, 0.0}}, 0.17, 0.3);
  EXPECT_NEAR(std::hypot(blocked.x - 0.4, blocked.y), 0.3, 1e-6);
}

}  // namespace
}  // namespace activeslam::nav
