#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "activeslam/nav/goal_seeker.hpp"

namespace activeslam::nav {
namespace {

// A scan of a wall perpendicular to +x at distance d in front of the laser.
sensors::LaserScan wall_ahead(double d) {
  sensors::LaserScan s;
  s.angle_min_rad = -kPi;
  s.angle_increment_rad = 2 * kPi / 360;
  s.range_min_m = 0.15;
  s.range_max_m = 12.0;
  for (int i = 0; i < 360; ++i) {
    const double a = s.angle_min_rad + i * s.angle_increment_rad;
    s.ranges_m.push_back(std::cos(a) > 1e-6 ? static_cast<float>(d / std::cos(a))
                                            : std::numeric_limits<float>::infinity());
    if (s.ranges_m.back() > 12.0f) s.ranges_m.back() = std::numeric_limits<float>::infinity();
  }
  return s;
}

TEST(GoalSeeker, FreeDistanceToAWallIsTheGapToTheRobotsFront) {
  GoalSeekerParams p;
  const GoalSeeker g(p);
  // Straight ahead the front reaches the wall after d - half_width.
  EXPECT_NEAR(g.free_distance(wall_ahead(1.0), {}, 0.0), 1.0 - (p.robot_radius_m + p.safety_margin_m),
              0.01);
  EXPECT_DOUBLE_EQ(g.free_distance(wall_ahead(5.0), {}, 0.0), p.lookahead_m);
}

TEST(GoalSeeker, DrivesAtAFreeGoalAndTurnsAwayFromAWall) {
  GoalSeeker g;
  sensors::LaserScan empty = wall_ahead(1.0);
  for (auto& r : empty.ranges_m) r = std::numeric_limits<float>::infinity();
  const Twist t = g.command({0, 0, 0}, {3.0, 0.0}, empty);
  EXPECT_GT(t.v_mps, 0.3);
  EXPECT_NEAR(t.omega_radps, 0.0, 1e-9);
  // Goal straight behind a wall 0.4 m ahead: no forward motion, turn.
  const Twist blocked = g.command({0, 0, 0}, {3.0, 0.0}, wall_ahead(0.4));
  EXPECT_LT(blocked.v_mps, 0.05);
  EXPECT_GT(std::fabs(blocked.omega_radps), 0.3);
  // Goal to the left: turn left.
  EXPECT_GT(g.command({0, 0, 0}, {0.0, 3.0}, empty).omega_radps, 0.3);
}

TEST(GoalSeeker, StopsWhenItBelievesItHasArrived) {
  GoalSeeker g;
  const Twist t = g.command({1, 1, 0}, {1.05, 1.0}, wall_ahead(2.0));
  EXPECT_EQ(t.v_mps, 0.0);
  EXPECT_EQ(t.omega_radps, 0.0);
}

TEST(GoalSeeker, NanBeamsAreIgnored) {
  GoalSeeker g;
  sensors::LaserScan s = wall_ahead(3.0);
  for (auto& r : s.ranges_m) r = std::numeric_limits<float>::quiet_NaN();
  const Twist t = g.command({0, 0, 0}, {3.0, 0.0}, s);
  EXPECT_TRUE(std::isfinite(t.v_mps));
  EXPECT_TRUE(std::isfinite(t.omega_radps));
}

}  // namespace
}  // namespace activeslam::nav
