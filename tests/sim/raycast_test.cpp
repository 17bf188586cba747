// Lidar raycasts through Box2D against analytic answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "activeslam/sim/simulator.hpp"
#include "test_worlds.hpp"

namespace activeslam::sim {
namespace {

using testing::box;
using testing::cylinder;
using testing::open_room;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTol = 2e-4;  // Box2D works in float

// Distance along a ray from o with direction angle a to a circle, or +inf.
double ray_circle(Vec2 o, double a, Vec2 c, double r) {
  const double dx = std::cos(a), dy = std::sin(a);
  const double fx = o.x - c.x, fy = o.y - c.y;
  const double b = fx * dx + fy * dy, cc = fx * fx + fy * fy - r * r;
  const double disc = b * b - cc;
  if (disc < 0) return kInf;
  const double t = -b - std::sqrt(disc);
  return t >= 0 ? t : kInf;
}

// Distance along a ray to a convex polygon given by its corners, or +inf.
double ray_polygon(Vec2 o, double a, const std::vector<Vec2>& poly) {
  const double dx = std::cos(a), dy = std::sin(a);
  double best = kInf;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2 p = poly[i], q = poly[(i + 1) % poly.size()];
    const double ex = q.x - p.x, ey = q.y - p.y;
    const double den = dx * ey - dy * ex;
    if (std::fabs(den) < 1e-12) continue;
    const double t = ((p.x - o.x) * ey - (p.y - o.y) * ex) / den;
    const double u = ((p.x - o.x) * dy - (p.y - o.y) * dx) / den;
    if (t >= 0 && u >= 0 && u <= 1) best = std::min(best, t);
  }
  return best;
}

std::vector<Vec2> box_corners(Vec2 c, double sx, double sy, double yaw) {
  std::vector<Vec2> out;
  const double cs = std::cos(yaw), sn = std::sin(yaw);
  for (auto [u, v] : {std::pair{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}) {
    const double x = u * sx / 2, y = v * sy / 2;
    out.push_back({c.x + cs * x - sn * y, c.y + sn * x + cs * y});
  }
  return out;
}

void expect_scan_matches(const Simulator& sim, const std::function<double(double)>& truth) {
  const auto& scan = sim.scan();
  const auto& X_WR = sim.ground_truth().X_WR;
  int hits = 0, misses = 0;
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = X_WR.yaw + scan.angle_min_rad + i * scan.angle_increment_rad;
    const double expected = truth(a);
    const double got = scan.ranges_m[i];
    if (expected > scan.range_max_m) {
      EXPECT_EQ(got, kInf) << "beam " << i << " should miss";
      ++misses;
    } else {
      EXPECT_NEAR(got, expected, kTol) << "beam " << i;
      ++hits;
    }
  }
  EXPECT_GT(hits, 0);
  EXPECT_GT(misses, 0);
}

TEST(Raycast, CylinderMatchesAnalyticIntersectionAndMissesAreInf) {
  WorldSpec w = open_room();
  w.obstacles.push_back(cylinder(12.5, 10.4, 0.5));
  Simulator sim(w, 1);
  EXPECT_EQ(sim.scan().ranges_m.size(), 360u);
  expect_scan_matches(sim, [](double a) { return ray_circle({10, 10}, a, {12.5, 10.4}, 0.5); });
}

TEST(Raycast, RotatedBoxMatchesAnalyticIntersection) {
  WorldSpec w = open_room();
  w.robot.start = {10, 10, 0.7};
  w.obstacles.push_back(box(10.3, 13.0, 2.0, 1.0, 0.4));
  Simulator sim(w, 1);
  const auto corners = box_corners({10.3, 13.0}, 2.0, 1.0, 0.4);
  expect_scan_matches(sim, [&](double a) { return ray_polygon({10, 10}, a, corners); });
}

TEST(Raycast, RoomWallAtKnownDistance) {
  WorldSpec w = open_room(12.0);
  w.room = {6.0, 6.0, 0.1};
  w.robot.start = {1.0, 3.0, 0.0};
  w.goal.position = {5.0, 3.0};
  Simulator sim(w, 1);
  const auto& r = sim.scan().ranges_m;
  // Beam 0 points along -x (angle -pi), beam 180 along +x, beam 90 along -y.
  EXPECT_NEAR(r[0], 1.0, kTol);
  EXPECT_NEAR(r[180], 5.0, kTol);
  EXPECT_NEAR(r[90], 3.0, kTol);
  EXPECT_NEAR(r[270], 3.0, kTol);
  // Beam 135 points 45 degrees below +x: it meets the bottom wall after 3 / sin(45 deg).
  EXPECT_NEAR(r[135], 3.0 / std::sin(kPi / 4), kTol * 2);
}

TEST(Raycast, ExtraWallSegmentHasItsThickness) {
  WorldSpec w = open_room();
  w.walls.push_back({{13.0, 5.0}, {13.0, 15.0}, 0.2});
  Simulator sim(w, 1);
  EXPECT_NEAR(sim.scan().ranges_m[180], 3.0 - 0.1, kTol);
}

TEST(Raycast, OwnBodyIsNeverHit) {
  WorldSpec w = open_room();
  w.lidar.range_min_m = 0.0;
  Simulator sim(w, 1);
  for (float r : sim.scan().ranges_m) EXPECT_EQ(r, kInf);
  EXPECT_EQ(sim.cast_ray({10, 10}, 1, 0, 5.0), kInf);
}

TEST(Raycast, ReturnsCloserThanRangeMinAreMinusInf) {
  WorldSpec w = open_room();
  w.lidar.range_min_m = 0.6;
  w.obstacles.push_back(cylinder(10.6, 10.0, 0.2));  // surface 0.4 m ahead
  Simulator sim(w, 1);
  EXPECT_EQ(sim.scan().ranges_m[180], -kInf);
  EXPECT_NEAR(sim.cast_ray({10, 10}, 1, 0, 5.0), 0.4, kTol);
}

TEST(Raycast, MountOffsetMovesTheOrigin) {
  WorldSpec w = open_room();
  w.lidar.X_RL = {0.1, 0.0, kPi / 2};  // forward 10 cm, looking left
  w.obstacles.push_back(cylinder(12.0, 10.0, 0.5));
  Simulator sim(w, 1);
  // The beam at laser angle -pi/2 points along the robot's +x.
  EXPECT_NEAR(sim.scan().ranges_m[90], 2.0 - 0.5 - 0.1, kTol);
}

TEST(Raycast, ClosestOfSeveralShapesWins) {
  WorldSpec w = open_room();
  w.obstacles.push_back(cylinder(14.0, 10.0, 0.5));
  w.obstacles.push_back(cylinder(12.0, 10.0, 0.3));
  Simulator sim(w, 1);
  EXPECT_NEAR(sim.scan().ranges_m[180], 1.7, kTol);
}

// The camera's query: every surface along the ray, nearest first, with its class, and a wall
// ends it (nothing behind a wall is visible).
TEST(Raycast, CastAllListsEverySurfaceNearestFirstUpToAWall) {
  WorldSpec w = open_room();
  w.obstacles.push_back(cylinder(14.0, 10.0, 0.5));
  w.obstacles.push_back(box(12.0, 10.0, 0.4, 0.4, 0.0));
  w.obstacles.push_back(testing::person({{16.0, 9.0}, {16.0, 11.0}}, 0.5, PathMode::kPingPong, 1.0));
  w.walls.push_back({{17.0, 8.0}, {17.0, 12.0}, 0.2});
  w.obstacles.push_back(cylinder(18.5, 10.0, 0.3));  // behind the wall
  Simulator sim(w, 1);
  std::vector<sensors::SurfaceHit> hits;
  sim.cast_all({10.0, 10.0}, 1.0, 0.0, 9.0, hits);
  // Each shape is met where the ray enters it; the cylinder behind the wall is not listed.
  ASSERT_EQ(hits.size(), 4u);
  EXPECT_EQ(hits[0].kind, sensors::SurfaceKind::kBox);
  EXPECT_NEAR(hits[0].distance_m, 1.8, kTol);
  EXPECT_NEAR(hits[0].normal_W.x, -1.0, 1e-5);
  EXPECT_EQ(hits[1].kind, sensors::SurfaceKind::kCylinder);
  EXPECT_NEAR(hits[1].distance_m, 3.5, kTol);
  EXPECT_NEAR(hits[1].point_W.x, 13.5, kTol);
  EXPECT_EQ(hits[2].kind, sensors::SurfaceKind::kPerson);  // 1 m along its path: at (16, 10)
  EXPECT_NEAR(hits[2].distance_m, 5.75, kTol);
  EXPECT_EQ(hits[3].kind, sensors::SurfaceKind::kWall);
  EXPECT_NEAR(hits[3].distance_m, 6.9, kTol);  // the extra wall's near face
  EXPECT_NEAR(hits[0].distance_m, sim.cast_ray({10.0, 10.0}, 1.0, 0.0, 9.0), kTol);
  // Surfaces keep their ids from ray to ray: the camera's colours stay on their objects.
  std::vector<sensors::SurfaceHit> again;
  sim.cast_all({10.0, 10.05}, 1.0, 0.0, 9.0, again);
  ASSERT_EQ(again.size(), 4u);
  EXPECT_EQ(again[1].surface_id, hits[1].surface_id);
  EXPECT_NE(hits[0].surface_id, hits[1].surface_id);
}

}  // namespace
}  // namespace activeslam::sim
