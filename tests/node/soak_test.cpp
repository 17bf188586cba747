// node::Soak: the extents it measures grids and worlds by, the worlds it takes in turn, and a
// short soak that runs exactly the steps asked for and samples memory at start, middle and end.
#include <gtest/gtest.h>

#include <cmath>

#include "activeslam/node/soak.hpp"
#include "activeslam/sim/world_io.hpp"

namespace activeslam::node {
namespace {

TEST(Soak, WorldExtentTakesInTheWallsAndInteriorWalls) {
  sim::WorldSpec w;
  w.room = {6.0, 4.0, 0.1};
  Extent e = world_extent(w);
  EXPECT_DOUBLE_EQ(e.min_x_m, -0.1);
  EXPECT_DOUBLE_EQ(e.max_x_m, 6.1);
  EXPECT_DOUBLE_EQ(e.max_y_m, 4.1);
  EXPECT_DOUBLE_EQ(e.max_side_m(), 6.2);
  w.walls.push_back({{3.0, -1.0}, {3.0, 4.0}, 0.2});  // one that runs out of the room
  e = world_extent(w);
  EXPECT_DOUBLE_EQ(e.min_y_m, -1.0);  // widened across the wall, not past its ends
  EXPECT_DOUBLE_EQ(e.max_x_m, 6.1);
}

TEST(Soak, WorldExtentOfAThickWallIsItsBox) {
  sim::WorldSpec w;
  w.room = {14.0, 10.0, 0.1};
  // A 3 m thick block against the right-hand wall, as corridor_network builds them.
  w.walls.push_back({{11.5, 3.0}, {14.0, 3.0}, 3.0});
  Extent e = world_extent(w);
  EXPECT_DOUBLE_EQ(e.max_x_m, 14.1);
  EXPECT_DOUBLE_EQ(e.min_y_m, -0.1);
  // A diagonal wall reaches out by its corners: half the thickness times cos 45 degrees.
  w.walls.assign(1, {{13.0, 9.0}, {15.0, 11.0}, 0.2});
  e = world_extent(w);
  EXPECT_NEAR(e.max_x_m, 15.0 + 0.1 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(e.max_y_m, 11.0 + 0.1 / std::sqrt(2.0), 1e-12);
}

TEST(Soak, MappedExtentIsTheKnownCellsOnly) {
  slam::OccupancyGrid g;
  g.resolution_m = 0.5;
  g.width = 10;
  g.height = 8;
  g.origin_x_m = -1.0;
  g.origin_y_m = 2.0;
  g.cells.assign(80, -1);
  EXPECT_DOUBLE_EQ(mapped_extent(g).max_side_m(), 0.0);
  g.cells[2 * 10 + 3] = 0;    // cell (3, 2)
  g.cells[5 * 10 + 6] = 100;  // cell (6, 5)
  const Extent m = mapped_extent(g);
  EXPECT_DOUBLE_EQ(m.min_x_m, 0.5);
  EXPECT_DOUBLE_EQ(m.max_x_m, 2.5);
  EXPECT_DOUBLE_EQ(m.min_y_m, 3.0);
  EXPECT_DOUBLE_EQ(m.max_y_m, 5.0);
  EXPECT_DOUBLE_EQ(grid_extent(g).max_side_m(), 5.0);
}

TEST(Soak, TakesRandomAndFileWorldsInTurnAndRepeats) {
  SoakParams p;
  p.random_every = 2;
  std::vector<sim::WorldSpec> files = {sim::load_world_file(sim::resolve_world_path("two_static")),
                                       sim::load_world_file(sim::resolve_world_path("four_static"))};
  const Soak soak(p, files);
  std::uint64_t s0 = 0, s1 = 0, s2 = 0;
  EXPECT_EQ(soak.world_of(0, &s0).name, "two_static");
  EXPECT_EQ(soak.world_of(1, &s1).name.rfind("random_mix_", 0), 0u);
  EXPECT_EQ(soak.world_of(2, &s2).name, "four_static");
  EXPECT_EQ(soak.world_of(4, nullptr).name, "two_static");
  EXPECT_NE(s0, s1);
  EXPECT_NE(s1, s2);
  std::uint64_t again = 0;
  EXPECT_EQ(sim::world_to_yaml(soak.world_of(3, &again)), sim::world_to_yaml(soak.world_of(3, nullptr)));
  EXPECT_NE(soak.world_of(1, nullptr).name, soak.world_of(3, nullptr).name);
  EXPECT_THROW(Soak(p, {}), std::invalid_argument);
}

TEST(Soak, RunsExactlyTheStepsAndSamplesStartMiddleEnd) {
  SoakParams p;
  p.steps = 90;
  p.sample_every_steps = 20;
  p.random_every = 0;
  sim::WorldSpec w = sim::load_world_file(sim::resolve_world_path("four_static"));
  w.max_steps = 40;  // three episodes, the last cut short to what is left
  const SoakResult r = Soak(p, {w}).run();
  EXPECT_EQ(r.steps, 90u);
  ASSERT_EQ(r.episodes.size(), 3u);
  EXPECT_EQ(r.episodes[2].steps, 10);
  ASSERT_GE(r.rss.size(), 3u);
  EXPECT_EQ(r.rss.front().at, "start");
  EXPECT_EQ(r.rss.back().at, "end");
  EXPECT_EQ(r.rss.back().step, 90u);
  int middles = 0;
  for (const auto& s : r.rss) {
    EXPECT_GT(s.rss_bytes, 0u);
    middles += s.at == "middle";
  }
  EXPECT_EQ(middles, 1);
  for (const auto& e : r.episodes) {
    ASSERT_TRUE(e.has_grid);
    EXPECT_GT(e.grid_width_cells, 0);
    // Forty steps map part of a 6 m room: inside it, and no wider than it.
    EXPECT_LE(e.mapped_extent.max_side_m(), e.world_extent.max_side_m() + p.mapped_tolerance_m);
  }
  EXPECT_TRUE(r.mapped_within_world);
  const nlohmann::json j = to_json(r, p, {{"commit", "c"}});
  EXPECT_EQ(j["commit"], "c");
  EXPECT_EQ(j["steps"], 90);
  EXPECT_EQ(j["per_episode"].size(), 3u);
  EXPECT_TRUE(j["bars"].contains("rss_flat"));
}

}  // namespace
}  // namespace activeslam::node
