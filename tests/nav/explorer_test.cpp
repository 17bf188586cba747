#include "activeslam/nav/explorer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "activeslam/common/config_error.hpp"
#include "activeslam/nav/planner.hpp"
#include "activeslam/report/map_quality.hpp"
#include "activeslam/sim/world_io.hpp"

namespace activeslam::nav {
namespace {

// Grids at 5 cm, built from rectangles in metres.
struct GridBuilder {
  slam::OccupancyGrid g;
  GridBuilder(double w_m, double h_m, std::int8_t fill) {
    g.resolution_m = 0.05;
    g.width = static_cast<int>(std::lround(w_m / g.resolution_m));
    g.height = static_cast<int>(std::lround(h_m / g.resolution_m));
    g.cells.assign(static_cast<size_t>(g.width * g.height), fill);
  }
  GridBuilder& rect(double x0, double y0, double x1, double y1, std::int8_t v) {
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        const double cx = (x + 0.5) * g.resolution_m, cy = (y + 0.5) * g.resolution_m;
        if (cx >= x0 && cx < x1 && cy >= y0 && cy < y1) g.cells[static_cast<size_t>(y * g.width + x)] = v;
      }
    return *this;
  }
};

TEST(Frontiers, OneEdgeBetweenTheKnownAndTheUnknownHalf) {
  // 3 x 2 m: walls all round; x < 1.5 m seen free, the rest unknown.
  const auto g = GridBuilder(3.0, 2.0, 100).rect(0.05, 0.05, 1.5, 1.95, 0).rect(1.5, 0.05, 2.95, 1.95, -1).g;
  const auto fs = find_frontiers(g, {0.5, 1.0});
  ASSERT_EQ(fs.size(), 1u);
  const Frontier& f = fs[0];
  EXPECT_EQ(f.cells, 38);  // the column x in [1.45, 1.5) between the walls
  EXPECT_NEAR(f.centroid_M.x, 1.475, 1e-9);
  EXPECT_NEAR(f.centroid_M.y, 1.0, 1e-9);
  EXPECT_TRUE(f.reachable);
  EXPECT_NEAR(f.viewpoint_M.x, 1.475, 1e-9);
  // Straight across from the start, about 0.975 m.
  EXPECT_NEAR(f.travel_m, 0.975, 0.06);
}

TEST(Frontiers, BehindAWallOrAGapTooNarrowIsUnreachableAndSpecksAreDropped) {
  // Two rooms split by a wall at x in [1.4, 1.6) with a 20 cm gap (narrower than the robot);
  // the right room's far half unknown; one unknown cell in the left room.
  auto b = GridBuilder(3.0, 2.0, 100).rect(0.05, 0.05, 2.95, 1.95, 0);
  b.rect(1.4, 0.05, 1.6, 1.95, 100).rect(1.4, 0.9, 1.6, 1.1, 0);
  b.rect(2.2, 0.05, 2.95, 1.95, -1);
  b.rect(0.5, 0.5, 0.55, 0.55, -1);
  const auto fs = find_frontiers(b.g, {0.5, 1.0});
  ASSERT_EQ(fs.size(), 1u) << "the speck is below min_frontier_cells";
  EXPECT_FALSE(fs[0].reachable);
  EXPECT_TRUE(std::isinf(fs[0].travel_m));
  // Widen the gap to 80 cm and the frontier can be reached.
  b.rect(1.4, 0.6, 1.6, 1.4, 0);
  const auto wide = find_frontiers(b.g, {0.5, 1.0});
  ASSERT_EQ(wide.size(), 1u);
  EXPECT_TRUE(wide[0].reachable);
  EXPECT_GT(wide[0].travel_m, 1.6);
}

TEST(Frontiers, ARobotStartingBesideAWallGetsOut) {
  const auto g = GridBuilder(3.0, 2.0, 100).rect(0.05, 0.05, 1.5, 1.95, 0).rect(1.5, 0.05, 2.95, 1.95, -1).g;
  const auto fs = find_frontiers(g, {0.12, 1.0});  // 7 cm from the wall, inside its radius
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_TRUE(fs[0].reachable);
}

// A corridor y in [2, 3), x in [0.5, 7) seen free; a small unknown closet (0.8 x 0.5 m) off it
// at x in [1.5, 2.3) just past the start, a big unknown room (4 x 4 m) at its far end.
slam::OccupancyGrid corridor(bool with_closet) {
  auto b = GridBuilder(12.0, 5.0, 100).rect(0.5, 2.0, 7.0, 3.0, 0).rect(7.0, 0.5, 11.0, 4.5, -1);
  if (with_closet) b.rect(1.5, 3.0, 2.3, 3.5, -1);
  return b.g;
}

TEST(ExplorerUtility, ABigRoomFarAwayBeatsASmallClosetNear) {
  const auto g = corridor(true);
  const Vec2 start{1.0, 2.5};
  ExplorerParams p;
  const auto ranked = rank_candidates(g, start, {}, {}, 0.0, p);
  ASSERT_EQ(ranked.size(), 2u);
  EXPECT_GT(ranked[0].viewpoint_M.x, 6.5) << "information: the big room";
  EXPECT_GT(ranked[0].gain_m2, 5.0);
  EXPECT_LT(ranked[1].gain_m2, 0.45);  // the closet's 0.4 m^2
  EXPECT_GT(ranked[0].travel_m, ranked[1].travel_m);

  p.strategy = ExploreStrategy::kNearest;
  const auto nearest = rank_candidates(g, start, {}, {}, 0.0, p);
  ASSERT_EQ(nearest.size(), 2u);
  EXPECT_LT(nearest[0].viewpoint_M.x, 2.4) << "nearest: the closet";
  EXPECT_NEAR(nearest[0].viewpoint_M.y, 2.975, 1e-9);
}

TEST(ExplorerUtility, HighUncertaintyPrefersClosingTheLoop) {
  const auto g = corridor(false);
  const Vec2 here{6.0, 2.5};
  // Passed along the corridor, 10 m of path ago at the far end.
  const std::vector<std::pair<Vec2, double>> visited{{{1.0, 2.5}, 0.0}, {{3.0, 2.5}, 4.0}, {{6.0, 2.5}, 10.0}};
  ExplorerParams p;
  PoseUncertainty certain;  // a tight filter
  const auto calm = rank_candidates(g, here, certain, visited, 10.0, p);
  ASSERT_FALSE(calm.empty());
  EXPECT_FALSE(calm[0].loop_closure);
  for (const auto& c : calm) EXPECT_FALSE(c.loop_closure) << "no loop closures offered below the threshold";

  PoseUncertainty lost;
  lost.position_std_m = 0.2;  // 4 x the reference
  lost.ess_fraction = 0.3;
  ASSERT_GT(lost.level(p), p.loop_threshold);
  const auto ranked = rank_candidates(g, here, lost, visited, 10.0, p);
  ASSERT_FALSE(ranked.empty());
  EXPECT_TRUE(ranked[0].loop_closure);
  // The loop closure is a place passed at least loop_min_path_m ago, in the known corridor.
  EXPECT_LT(ranked[0].viewpoint_M.x, 3.5);
  EXPECT_LT(ranked[0].novelty, 0.05);
}

TEST(ExplorerUtility, TheFormulaWeighsGainTravelAndUncertainty) {
  ExplorerParams p;
  Candidate c;
  c.gain_m2 = 3.0;
  c.travel_m = 2.0;
  c.novelty = 0.5;
  PoseUncertainty u;
  u.position_std_m = 0.05;  // level 1
  EXPECT_NEAR(utility(c, u, p), 3.0 - 0.5 * 2.0 - 4.0 * 1.0 * 0.5, 1e-12);
  c.loop_closure = true;
  u.position_std_m = 0.15;  // level 3
  EXPECT_NEAR(utility(c, u, p), 3.0 * (3.0 - 1.0) * 0.5 - 0.5 * 2.0, 1e-12);
}

TEST(Explorer, NothingLeftInAClosedRoomAndPathIsCounted) {
  const auto g = GridBuilder(3.0, 2.0, 100).rect(0.05, 0.05, 2.95, 1.95, 0).g;
  Explorer e;
  e.observe({0.5, 1.0});
  e.observe({1.5, 1.0});
  EXPECT_DOUBLE_EQ(e.path_m(), 1.0);
  EXPECT_FALSE(e.choose(g, {1.5, 1.0}, {}));
  const auto open = GridBuilder(3.0, 2.0, 100).rect(0.05, 0.05, 1.5, 1.95, 0).rect(1.5, 0.05, 2.95, 1.95, -1).g;
  const auto next = e.choose(open, {0.5, 1.0}, {});
  ASSERT_TRUE(next);
  EXPECT_NEAR(next->viewpoint_M.x, 1.475, 1e-9);
}

// Coverage is measured against the free area the robot can reach in the world file.
TEST(ExploreCoverage, TheReachableFreeAreaAndTheShareAMapKnows) {
  const auto w = sim::load_world_file(std::string(ACTIVESLAM_TEST_DATA_DIR) + "/worlds/explore_two_rooms.yaml");
  const auto area = report::reachable_free_area(w);
  // 5 x 3 m less the dividing wall (0.1 x 2.1 m) and the box (0.6 x 0.6 m), and the cells
  // whose centre lies on a surface; the door (0.9 m) lets the robot into the second room.
  EXPECT_GT(area.area_m2(), 13.8);
  EXPECT_LT(area.area_m2(), 14.6);
  slam::OccupancyGrid map;
  map.resolution_m = 0.05;
  map.origin_x_m = -1.0;  // a map frame with other cells than the area's
  map.origin_y_m = -1.0;
  map.width = 140;
  map.height = 100;
  map.cells.assign(static_cast<size_t>(map.width * map.height), -1);
  EXPECT_DOUBLE_EQ(report::coverage_of(map, area), 0.0);
  // Known left of x = 2.5 m (the first room): about half.
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < 70; ++x) map.cells[static_cast<size_t>(y * map.width + x)] = 0;
  EXPECT_NEAR(report::coverage_of(map, area), 2.45 * 3.0 / area.area_m2(), 0.03);
  std::fill(map.cells.begin(), map.cells.end(), 0);
  EXPECT_DOUBLE_EQ(report::coverage_of(map, area), 1.0);
  // A closed door leaves the second room out of reach.
  auto closed = w;
  closed.walls.push_back({{2.5, 1.7}, {2.5, 2.8}, 0.1});
  EXPECT_LT(report::reachable_free_area(closed).area_m2(), 7.4);
}

// An empty scan (nothing within range): the drive sees no obstacle but the map's.
sensors::LaserScan open_scan() {
  sensors::LaserScan scan;
  scan.angle_min_rad = -kPi;
  scan.angle_increment_rad = 2 * kPi / 360;
  scan.range_min_m = 0.15;
  scan.range_max_m = 12.0;
  scan.ranges_m.assign(360, std::numeric_limits<float>::infinity());
  return scan;
}

TEST(ExplorePlanner, TurnsWithoutAMapDrivesTowardTheFrontierAndFinishesWhenNoneIsLeft) {
  ExploreParams p;
  ExplorePlanner planner(p, std::make_unique<ClassicalPlanner>());
  const auto scan = open_scan();
  const Pose2 X_MR{0.5, 1.0, 0.0};
  PlanInput in{scan, {}, X_MR, {}, nullptr, nullptr};
  Decision d = planner.decide(in);
  EXPECT_EQ(d.twist.v_mps, 0.0);
  EXPECT_GT(d.twist.omega_radps, 0.0) << "no map yet: turns in place";
  EXPECT_FALSE(planner.target());

  // Known and free left of x = 1.5 m, unknown right of it: the frontier is ahead (+x).
  const auto half = GridBuilder(3.0, 2.0, 100).rect(0.05, 0.05, 1.5, 1.95, 0).rect(1.5, 0.05, 2.95, 1.95, -1).g;
  in.map = &half;
  for (int k = 0; k < 5; ++k) d = planner.decide(in);
  ASSERT_TRUE(planner.target());
  EXPECT_NEAR(planner.target()->viewpoint_M.x, 1.475, 1e-9);
  EXPECT_GT(d.twist.v_mps, 0.0) << "the drive heads for the viewpoint";
  EXPECT_EQ(d.mode, "classical");
  EXPECT_EQ(planner.choices(), 1);
  EXPECT_FALSE(planner.finished());

  // Everything known: at the next choice (within choose_steps) the frontier is gone, and
  // after empty_steps_to_finish steps without one it is done and stands still.
  const auto closed = GridBuilder(3.0, 2.0, 100).rect(0.05, 0.05, 2.95, 1.95, 0).g;
  in.map = &closed;
  int steps = 0;
  while (!planner.finished() && steps < 100) {
    planner.decide(in);
    ++steps;
  }
  EXPECT_TRUE(planner.finished());
  EXPECT_GE(steps, p.empty_steps_to_finish);
  EXPECT_LE(steps, p.choose_steps + p.empty_steps_to_finish);
  d = planner.decide(in);
  EXPECT_EQ(d.twist.v_mps, 0.0);
  EXPECT_EQ(d.twist.omega_radps, 0.0);
}

TEST(ExplorePlanner, ReturnsHomeBeforeItIsFinished) {
  ExploreParams p;
  p.return_home = true;
  ExplorePlanner planner(p, std::make_unique<ClassicalPlanner>());
  const auto scan = open_scan();
  const auto closed = GridBuilder(3.0, 2.0, 100).rect(0.05, 0.05, 2.95, 1.95, 0).g;
  PlanInput home{scan, {}, {0.5, 1.0, 0.0}, {}, &closed, nullptr};
  planner.decide(home);  // home is where it starts
  PlanInput away = home;
  away.X_MR = {2.5, 1.0, kPi};  // facing home
  Decision d;
  for (int k = 0; k < p.empty_steps_to_finish + 2; ++k) d = planner.decide(away);
  EXPECT_FALSE(planner.finished()) << "away from home";
  EXPECT_GT(d.twist.v_mps, 0.0) << "driving home";
  planner.decide(home);
  EXPECT_TRUE(planner.finished());
}

TEST(MakePlanner, ExploreDrivesWithHybridOrClassicalOnly) {
  PlannerParams p;
  p.mode = PlannerMode::kExplore;
  p.explore.drive = PlannerMode::kClassical;
  EXPECT_NE(dynamic_cast<ExplorePlanner*>(make_planner(p).get()), nullptr);
  p.explore.drive = PlannerMode::kGoalSeeker;
  EXPECT_THROW(make_planner(p), std::invalid_argument);
  EXPECT_FALSE(needs_goal(PlannerMode::kExplore));
  EXPECT_TRUE(needs_goal(PlannerMode::kClassical));
}

// An 8 x 3 m room, its middle [2, 6) m seen free, both ends unknown and alike: from x = 3.8 m
// the left frontier is 0.4 m nearer than the right one, their gains the same.
slam::OccupancyGrid two_ends() {
  return GridBuilder(8.0, 3.0, 100).rect(0.05, 0.05, 7.95, 2.95, -1).rect(2.0, 0.05, 6.0, 2.95, 0).g;
}

TEST(ExplorerKeep, TheViewpointBeingDrivenToIsKeptWhileNoneBeatsItByTheMargin) {
  const auto g = two_ends();
  const Vec2 here{3.8, 1.5};
  const Vec2 right{5.975, 1.5};
  ExplorerParams p;
  p.travel_weight_per_m = 1.0;
  p.keep_margin = 0.0;
  const auto ranked = rank_candidates(g, here, {}, {}, 0.0, p);
  ASSERT_EQ(ranked.size(), 2u);
  EXPECT_LT(ranked[0].viewpoint_M.x, 2.1) << "the nearer end is the better by travel alone";
  EXPECT_NEAR(ranked[0].gain_m2, ranked[1].gain_m2, 0.05);
  const double lead = ranked[0].utility - ranked[1].utility;
  EXPECT_NEAR(lead, 0.4, 0.1);

  EXPECT_LT(Explorer(p).choose(g, here, {}, {}, 0.5, right)->viewpoint_M.x, 2.1) << "keep_margin 0: the best";
  p.keep_margin = 2 * lead;
  EXPECT_GT(Explorer(p).choose(g, here, {}, {}, 0.5, right)->viewpoint_M.x, 5.9) << "kept: within the margin";
  // Driving to the left end already, or to nowhere: the best.
  EXPECT_LT(Explorer(p).choose(g, here, {}, {}, 0.5, Vec2{2.025, 1.5})->viewpoint_M.x, 2.1);
  EXPECT_LT(Explorer(p).choose(g, here, {}, {}, 0.5)->viewpoint_M.x, 2.1);
  p.keep_margin = 0.5 * lead;
  EXPECT_LT(Explorer(p).choose(g, here, {}, {}, 0.5, right)->viewpoint_M.x, 2.1) << "beaten by more than the margin";
  // The right end given up on is not kept.
  p.keep_margin = 2 * lead;
  EXPECT_LT(Explorer(p).choose(g, here, {}, {right}, 0.5, right)->viewpoint_M.x, 2.1);
  // nearest has no margin: explore_lite's choice every time.
  p.strategy = ExploreStrategy::kNearest;
  EXPECT_LT(Explorer(p).choose(g, here, {}, {}, 0.5, right)->viewpoint_M.x, 2.1);
}

TEST(ExplorerSettings, TheDocumentedFileIsTheDefaults) {
  const ExplorerParams d;
  const ExplorerParams f = load_explorer_params(ACTIVESLAM_WORLDS_DIR "/../docs/explore.yaml");
  EXPECT_EQ(f.occupied_threshold, d.occupied_threshold);
  EXPECT_EQ(f.free_threshold, d.free_threshold);
  EXPECT_EQ(f.min_frontier_cells, d.min_frontier_cells);
  EXPECT_DOUBLE_EQ(f.keep_off_m, d.keep_off_m);
  EXPECT_DOUBLE_EQ(f.costly_m, d.costly_m);
  EXPECT_EQ(f.gain_rays, d.gain_rays);
  EXPECT_DOUBLE_EQ(f.gain_weight_per_m2, d.gain_weight_per_m2);
  EXPECT_DOUBLE_EQ(f.travel_weight_per_m, d.travel_weight_per_m);
  EXPECT_DOUBLE_EQ(f.uncertainty_weight, d.uncertainty_weight);
  EXPECT_DOUBLE_EQ(f.pose_std_ref_m, d.pose_std_ref_m);
  EXPECT_DOUBLE_EQ(f.ess_weight, d.ess_weight);
  EXPECT_DOUBLE_EQ(f.loop_threshold, d.loop_threshold);
  EXPECT_DOUBLE_EQ(f.loop_min_path_m, d.loop_min_path_m);
  EXPECT_DOUBLE_EQ(f.loop_gain_per_u, d.loop_gain_per_u);
  EXPECT_DOUBLE_EQ(f.history_spacing_m, d.history_spacing_m);
  EXPECT_DOUBLE_EQ(f.keep_margin, d.keep_margin);
  EXPECT_DOUBLE_EQ(f.keep_radius_m, d.keep_radius_m);
}

TEST(ExplorerSettings, AreStrictAndLayeredOverTheBase) {
  ExplorerParams base;
  base.strategy = ExploreStrategy::kNearest;
  base.sensor_range_m = 6.0;
  const ExplorerParams p = parse_explorer_params("travel_weight_per_m: 2.5\nkeep_margin: 3\n", "e.yaml", base);
  EXPECT_DOUBLE_EQ(p.travel_weight_per_m, 2.5);
  EXPECT_DOUBLE_EQ(p.keep_margin, 3.0);
  EXPECT_EQ(p.strategy, ExploreStrategy::kNearest) << "the strategy is the command line's";
  EXPECT_DOUBLE_EQ(p.sensor_range_m, 6.0) << "the range is the world's";
  EXPECT_DOUBLE_EQ(parse_explorer_params("", "empty.yaml").gain_weight_per_m2, 1.0);
  auto expect_error = [](const std::string& text, const std::string& needle) {
    try {
      parse_explorer_params(text, "explore.yaml");
      FAIL() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("explore.yaml"), std::string::npos) << e.what();
    }
  };
  expect_error("gain_weight: 2\n", "unknown key 'gain_weight'");
  expect_error("sensor_range_m: 5\n", "unknown key 'sensor_range_m'");
  expect_error("keep_margin: -1\n", "keep_margin");
  expect_error("pose_std_ref_m: 0\n", "pose_std_ref_m");
  expect_error("gain_rays: 2\n", "gain_rays");
  expect_error("free_threshold: 80\n", "free_threshold");
  expect_error("travel_weight_per_m: fast\n", "travel_weight_per_m");
  EXPECT_THROW(load_explorer_params("/nonexistent/explore.yaml"), ConfigError);
  try {
    load_explorer_params("/dev/zero");
    FAIL() << "read /dev/zero";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

TEST(ExploreStrategy, NamesRoundTrip) {
  EXPECT_STREQ(to_string(ExploreStrategy::kNearest), "nearest");
  EXPECT_EQ(common::parse_enum(kExploreStrategyNames, "information", "strategy"), ExploreStrategy::kInformation);
  EXPECT_THROW(common::parse_enum(kExploreStrategyNames, "largest", "strategy"), std::invalid_argument);
}

}  // namespace
}  // namespace activeslam::nav
