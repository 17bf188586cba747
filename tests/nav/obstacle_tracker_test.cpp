// The tracker on the simulator's own scans: a walking person is found and its velocity
// measured; static shapes and walls never read as moving.
#include "common/scans.hpp"
#include "activeslam/nav/obstacle_tracker.hpp"
#include "activeslam/nav/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "activeslam/sim/simulator.hpp"
#include "../sim/test_worlds.hpp"

namespace activeslam::nav {
namespace {

// The person's centre and velocity from two ground-truth samples one step apart.
struct Truth {
  Vec2 centre;
  Vec2 velocity;
};

TEST(ObstacleTracker, FindsAWalkerAndNothingElseMoves) {
  // The paper's walker (0.6 m/s, back and forth) 2.5 m from the robot, a cylinder and a
  // box nearer, the walls of a 20 m room beyond range.
  sim::WorldSpec w = sim::testing::open_room();
  w.lidar.noise_std_m = 0.01;
  w.obstacles = {sim::testing::cylinder(10.0, 11.5, 0.3), sim::testing::box(8.5, 9.0, 0.6, 0.6, 0.3),
                 sim::testing::person({{12.5, 8.0}, {12.5, 12.0}}, 0.6, sim::PathMode::kPingPong)};
  const int person = 2;
  sim::Simulator sim(w, 7);
  ObstacleTracker tracker;
  const Pose2 X_RL = w.lidar.X_RL;
  const Pose2& X_WO0 = sim.ground_truth().obstacles[static_cast<size_t>(person)].X_WO;
  Vec2 before{X_WO0.x, X_WO0.y};
  int checked = 0, found = 0, false_moving = 0;
  double worst_speed_error = 0;
  for (int k = 0; k < 80; ++k) {
    // Turning on the spot, so that the robot's own motion is in every scan.
    sim.step({0.0, kPi / 12});
    const auto& gt = sim.ground_truth();
    const Pose2& X_WO = gt.obstacles[static_cast<size_t>(person)].X_WO;
    const Truth truth{{X_WO.x, X_WO.y}, {(X_WO.x - before.x) / w.dt_s, (X_WO.y - before.y) / w.dt_s}};
    before = truth.centre;
    const auto& tracks = tracker.update(sim.scan(), X_RL, gt.X_WR);
    if (k < 10) continue;  // a track needs min_span_s of history
    // The person ping-pongs: skip the turns, where a one-second window averages two directions.
    const Vec2 end_a = w.obstacles[static_cast<size_t>(person)].path.front();
    const Vec2 end_b = w.obstacles[static_cast<size_t>(person)].path.back();
    const bool near_turn = distance(truth.centre, end_a) < 0.7 || distance(truth.centre, end_b) < 0.7;
    // Seen whole: the rays to its centre and past both its sides meet nothing nearer (a
    // person half behind the cylinder is, rightly, no object of its own).
    const Vec2 r{gt.X_WR.x, gt.X_WR.y};
    const double d = distance(truth.centre, r);
    const Vec2 side{-(truth.centre.y - r.y) / d, (truth.centre.x - r.x) / d};
    bool visible = true;
    for (double off : {-0.35, 0.0, 0.35}) {
      const Vec2 q{truth.centre.x + off * side.x, truth.centre.y + off * side.y};
      const double dq = distance(q, r);
      visible = visible && sim.cast_ray(r, (q.x - r.x) / dq, (q.y - r.y) / dq, 10.0) > d - 0.35;
    }
    for (const auto& t : tracks) {
      if (!t.moving) continue;
      // Returns lie on the person's near side, within its radius of the centre.
      if (distance(t.centre_M, truth.centre) > 0.35) ++false_moving;
    }
    if (near_turn || !visible) continue;
    ++checked;
    for (const auto& t : tracks) {
      if (!t.moving || distance(t.centre_M, truth.centre) > 0.35) continue;
      ++found;
      worst_speed_error = std::max(worst_speed_error, std::hypot(t.velocity_M_mps.x - truth.velocity.x,
                                                                 t.velocity_M_mps.y - truth.velocity.y));
      break;
    }
  }
  ASSERT_GT(checked, 40);
  EXPECT_GE(found, checked * 9 / 10) << "found " << found << " of " << checked;
  EXPECT_EQ(false_moving, 0);
  EXPECT_LT(worst_speed_error, 0.15);  // walking at 0.6 m/s

  // Where it will be: carried along the velocity.
  const auto now = tracker.predicted_points({0.0});
  const auto later = tracker.predicted_points({1.0});
  ASSERT_EQ(now.size(), later.size());
  ASSERT_FALSE(now.empty());
  EXPECT_NEAR(distance(now.front(), later.front()), 0.6, 0.15);
}

// The classical planner's tracker sees a person who turns round as walking back within
// 0.5 s (two scans past the turn): with a one-second window the turn averages out for
// longer, and a person who turns back at the end of a corridor walks into a robot that
// still reads it as walking away. Along the straight its speed stays within 0.15 m/s.
TEST(ObstacleTracker, ClassicalTrackerSeesATurnWithinHalfASecond) {
  sim::WorldSpec w = sim::testing::open_room();
  w.lidar.noise_std_m = 0.01;
  w.obstacles = {sim::testing::person({{12.5, 8.0}, {12.5, 11.0}}, 0.6, sim::PathMode::kPingPong)};
  sim::Simulator sim(w, 5);
  ObstacleTracker tracker(ClassicalParams().tracker);
  const Pose2& X_WO0 = sim.ground_truth().obstacles[0].X_WO;
  Vec2 before{X_WO0.x, X_WO0.y};
  double last_dir = 0, turned_at_s = -1, worst_lag_s = 0, worst_speed_error = 0;
  int turns = 0;
  for (int k = 0; k < 150; ++k) {
    sim.step({0.0, 0.0});
    const auto& gt = sim.ground_truth();
    const Vec2 c{gt.obstacles[0].X_WO.x, gt.obstacles[0].X_WO.y};
    const double vy = (c.y - before.y) / w.dt_s;
    before = c;
    const double t = (k + 1) * w.dt_s;
    const double dir = vy > 0.3 ? 1 : vy < -0.3 ? -1 : 0;
    if (dir != 0 && last_dir != 0 && dir != last_dir) turned_at_s = t - w.dt_s, ++turns;
    if (dir != 0) last_dir = dir;
    const auto& tracks = tracker.update(sim.scan(), w.lidar.X_RL, gt.X_WR);
    const TrackedObstacle* track = nullptr;
    for (const auto& tr : tracks)
      if (distance(tr.centre_M, c) < 0.35) track = &tr;
    if (k < 5 || !track) continue;
    const bool walking_back = track->moving && track->velocity_M_mps.y * last_dir > 0.15;
    if (turned_at_s >= 0) {
      if (walking_back) {
        worst_lag_s = std::max(worst_lag_s, t - turned_at_s);
        turned_at_s = -1;
      }
    } else if (std::min(std::abs(c.y - 8.0), std::abs(c.y - 11.0)) > 0.6) {
      worst_speed_error = std::max(worst_speed_error, std::abs(track->velocity_M_mps.y - vy));
    }
  }
  ASSERT_GE(turns, 4);
  EXPECT_LT(turned_at_s, 0) << "the last turn was never seen";
  EXPECT_LE(worst_lag_s, 0.5 + 1e-9);
  EXPECT_LT(worst_speed_error, 0.15);
}

// The classical planner tracks a person 7 m off, where one degree between beams is 0.12 m:
// its returns are joined by their spacing at that range. With the fixed gap alone they
// fall apart into single returns, too few for an object.
TEST(ObstacleTracker, ClassicalTrackerFollowsAPersonSevenMetresOff) {
  sim::WorldSpec w = sim::testing::open_room(12.0);
  w.lidar.noise_std_m = 0.01;
  w.obstacles = {sim::testing::person({{17.0, 7.0}, {17.0, 13.0}}, 0.5, sim::PathMode::kPingPong)};
  const auto followed = [&](const ObstacleTrackerParams& p) {
    sim::Simulator sim(w, 3);
    ObstacleTracker tracker(p);
    int found = 0, checked = 0;
    for (int k = 0; k < 100; ++k) {
      sim.step({0.0, 0.0});
      const auto& gt = sim.ground_truth();
      const Vec2 c{gt.obstacles[0].X_WO.x, gt.obstacles[0].X_WO.y};
      const auto& tracks = tracker.update(sim.scan(), w.lidar.X_RL, gt.X_WR);
      if (k < 5 || std::min(std::abs(c.y - 7.0), std::abs(c.y - 13.0)) < 0.6) continue;
      ++checked;
      for (const auto& t : tracks)
        if (t.moving && distance(t.centre_M, c) < 0.35 && std::abs(t.velocity_M_mps.y) > 0.3) {
          ++found;
          break;
        }
    }
    EXPECT_GT(checked, 60);
    return static_cast<double>(found) / checked;
  };
  const ObstacleTrackerParams classical = ClassicalParams().tracker;
  ASSERT_GE(classical.range_max_m, 7.5);
  EXPECT_GE(followed(classical), 0.9);
  ObstacleTrackerParams fixed_gap = classical;
  fixed_gap.segment_gap_beams = 0;
  EXPECT_LE(followed(fixed_gap), 0.1);
}

sensors::LaserScan ring_scan(double range_m, std::int64_t utime) {
  return test::ring_scan(360, static_cast<float>(range_m), utime);
}

TEST(ObstacleTracker, WallSeenBetweenTwoObstaclesIsNotAnObject) {
  // Round robot in a ring of wall 3 m away; two near posts at beams 100-109 and 120-129
  // leave ten beams of wall between them: bounded by nearer returns, so not an object.
  auto s = ring_scan(3.0, 0);
  for (int i = 100; i < 110; ++i) s.ranges_m[static_cast<size_t>(i)] = 1.0f;
  for (int i = 120; i < 130; ++i) s.ranges_m[static_cast<size_t>(i)] = 1.0f;
  ObstacleTracker tracker;
  const auto& tracks = tracker.update(s, {}, {});
  ASSERT_EQ(tracks.size(), 2u);  // the two posts
  for (const auto& t : tracks) EXPECT_NEAR(std::hypot(t.centre_M.x, t.centre_M.y), 1.0, 0.01);
}

// A post 1 m away whose returns slide round the robot by 3 beams per scan (0.26 m/s at 1 m),
// as a door's jamb slides while the robot turns past it. Scans are 0.2 s apart.
std::vector<bool> moving_after(const slam::OccupancyGrid* map, int occupied_pct) {
  ObstacleTracker tracker;
  std::vector<bool> moving;
  for (int k = 0; k < 8; ++k) {
    auto s = ring_scan(std::numeric_limits<double>::infinity(), 200'000 * k);
    for (int i = 100 + 3 * k; i < 108 + 3 * k; ++i) s.ranges_m[static_cast<size_t>(i)] = 1.0f;
    slam::OccupancyGrid m;
    if (map) {
      m = *map;
      std::replace(m.cells.begin(), m.cells.end(), std::int8_t{100}, static_cast<std::int8_t>(occupied_pct));
    }
    const auto& tracks = tracker.update(s, {}, {}, map ? &m : nullptr);
    moving.push_back(tracks.size() == 1 && tracks.front().moving);
  }
  return moving;
}

// 5 cm cells round the robot, the 1 m circle occupied from beam `first` to beam `last`.
slam::OccupancyGrid arc_map(int first, int last) {
  slam::OccupancyGrid map;
  map.width = map.height = 60;
  map.origin_x_m = map.origin_y_m = -1.5;
  map.cells.assign(3600, 0);
  for (int i = first; i <= last; ++i) {
    const double a = -kPi + i * 2 * kPi / 360;
    const int ix = static_cast<int>(std::floor((std::cos(a) + 1.5) / 0.05));
    const int iy = static_cast<int>(std::floor((std::sin(a) + 1.5) / 0.05));
    map.cells[static_cast<size_t>(iy * 60 + ix)] = 100;
  }
  return map;
}

TEST(ObstacleTracker, AClusterOnTheMapsOccupiedCellsNeverMoves) {
  const slam::OccupancyGrid map = arc_map(95, 140);
  // Without the map the sliding post reads as walking once min_span_s has passed ...
  const auto alone = moving_after(nullptr, 100);
  EXPECT_TRUE(alone.back());
  // ... with it, never; a map whose cells there are only weakly occupied (one glimpse of a
  // passer-by) leaves it walking.
  for (bool m : moving_after(&map, 100)) EXPECT_FALSE(m);
  EXPECT_TRUE(moving_after(&map, 70).back());
  // Off the occupied cells (the wall the map holds is elsewhere), it walks as before.
  const slam::OccupancyGrid elsewhere = arc_map(200, 245);
  EXPECT_EQ(moving_after(&elsewhere, 100), alone);
}

// Which of a scan's beams a map of what stays put is built from: a walker's are withheld
// from its first sight on, and after it stops; a post's only while it is younger than
// min_span_s; a wall's end never.
TEST(ObstacleTracker, WithholdsTheBeamsOfWhatMayWalk) {
  auto withheld = [](const sensors::LaserScan& in, const sensors::LaserScan& out) {
    std::vector<int> b;
    for (size_t i = 0; i < in.ranges_m.size(); ++i)
      if (std::isnan(out.ranges_m[i]) && !std::isnan(in.ranges_m[i])) b.push_back(static_cast<int>(i));
    return b;
  };
  auto beams = [](int first, int count) {
    std::vector<int> b;
    for (int i = first; i < first + count; ++i) b.push_back(i);
    return b;
  };
  const slam::OccupancyGrid wall = arc_map(290, 300);
  ObstacleTracker tracker;
  for (int k = 0; k < 12; ++k) {
    auto s = ring_scan(std::numeric_limits<double>::infinity(), 200'000 * k);
    const int walker = k < 8 ? 100 + 3 * k : 100 + 3 * 7;  // walks for 1.4 s, then stands
    for (int i = walker; i < walker + 8; ++i) s.ranges_m[static_cast<size_t>(i)] = 1.0f;
    for (int i = 200; i < 208; ++i) s.ranges_m[static_cast<size_t>(i)] = 1.0f;  // a post
    for (int i = 292; i < 298; ++i) s.ranges_m[static_cast<size_t>(i)] = 1.0f;  // on the map
    tracker.update(s, {}, {}, &wall);
    const std::vector<int> w = withheld(s, tracker.without_movers(s));
    std::vector<int> expected = beams(walker, 8);
    if (k < 3) {  // younger than min_span_s: the post may yet walk
      const auto post = beams(200, 8);
      expected.insert(expected.end(), post.begin(), post.end());
    }
    EXPECT_EQ(w, expected) << "scan " << k;
  }
}

TEST(ObstacleTracker, BadBeamsBreakClustersAndABackwardClockStartsOver) {
  auto s = ring_scan(std::numeric_limits<double>::infinity(), 1'000'000);
  for (int i = 100; i < 110; ++i) s.ranges_m[static_cast<size_t>(i)] = 1.0f;
  s.ranges_m[104] = std::numeric_limits<float>::quiet_NaN();  // splits it: 4 + 5 returns
  s.ranges_m[200] = -std::numeric_limits<float>::infinity();  // one too-close beam: noise
  ObstacleTracker tracker;
  // Beside a NaN nothing is known, so neither half counts as standing in front.
  EXPECT_TRUE(tracker.update(s, {}, {}).empty());
  s.ranges_m[104] = 1.0f;
  EXPECT_EQ(tracker.update(s, {}, {}).size(), 1u);
  const int id = tracker.tracks().front().id;
  s.utime = 0;  // a new episode
  ASSERT_EQ(tracker.update(s, {}, {}).size(), 1u);
  EXPECT_NE(tracker.tracks().front().id, id);
  ObstacleTrackerParams bad;
  bad.min_span_s = 2 * bad.window_s;
  EXPECT_THROW(ObstacleTracker{bad}, std::invalid_argument);
  ObstacleTrackerParams weak;
  weak.structure_occupied_pct = 50;  // unknown-looking cells would count as walls
  EXPECT_THROW(ObstacleTracker{weak}, std::invalid_argument);
}

}  // namespace
}  // namespace activeslam::nav
