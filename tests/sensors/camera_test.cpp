#include "activeslam/sensors/camera.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace activeslam::sensors {
namespace {

// A fixture scene of exact geometry: a wall across +x at wall_x_m and optionally one disc.
struct Scene : SurfaceCaster {
  double wall_x_m = 3.1;
  bool disc = false;
  Vec2 disc_center{1.6, 0.0};
  double disc_radius_m = 0.2;
  SurfaceKind disc_kind = SurfaceKind::kCylinder;
  void cast_all(const Vec2& o, double dx, double dy, double max_range_m,
                std::vector<SurfaceHit>& hits) const override {
    hits.clear();
    if (dx > 1e-9) {
      const double t = (wall_x_m - o.x) / dx;
      if (t > 0 && t <= max_range_m)
        hits.push_back({t, SurfaceKind::kWall, 0, {wall_x_m, o.y + t * dy}, {-1.0, 0.0}});
    }
    if (disc) {
      const double px = o.x - disc_center.x, py = o.y - disc_center.y;
      const double b = px * dx + py * dy, c = px * px + py * py - disc_radius_m * disc_radius_m;
      const double disc_b = b * b - c;
      if (disc_b >= 0) {
        const double t = -b - std::sqrt(disc_b);
        const Vec2 p{o.x + t * dx, o.y + t * dy};
        if (t > 0 && t <= max_range_m)
          hits.push_back({t, disc_kind, 1, p,
                          {(p.x - disc_center.x) / disc_radius_m, (p.y - disc_center.y) / disc_radius_m}});
      }
    }
    std::sort(hits.begin(), hits.end(), [](auto& a, auto& b) { return a.distance_m < b.distance_m; });
  }
};

float depth_at(const CameraFrame& f, int u, int v) { return f.depth_m[static_cast<size_t>(v) * f.width_px + u]; }

TEST(Camera, FrontoParallelWallHasOneDepthAndTheFloorItsPlane) {
  const Camera cam{CameraParams{}};
  Scene scene;  // camera 0.1 m ahead of the robot: the wall is 3.0 m from it
  Rng rng(1);
  CameraFrame f;
  cam.render({}, scene, rng, 7, f);
  ASSERT_EQ(f.width_px, 160);
  ASSERT_EQ(f.height_px, 128);
  ASSERT_EQ(f.depth_m.size(), 160u * 128u);
  ASSERT_EQ(f.rgb.size(), 160u * 128u * 3u);
  EXPECT_EQ(f.utime, 7);
  const double hc = cam.params().mount_height_m;
  int wall = 0, floor = 0;
  for (int v = 0; v < f.height_px; ++v)
    for (int u = 0; u < f.width_px; ++u) {
      const double yd = (v + 0.5 - cam.cy_px()) / cam.fx_px();
      const double floor_z = yd > 0 ? hc / yd : 1e9;
      const double z = depth_at(f, u, v);
      if (floor_z < 3.0) {
        EXPECT_NEAR(z, floor_z, 1e-4) << u << "," << v;
        ++floor;
      } else {
        EXPECT_NEAR(z, 3.0, 1e-4) << u << "," << v;  // z-depth, not range: the same across
        ++wall;
      }
    }
  EXPECT_EQ(wall, 81 * 160);  // rows whose floor lies beyond the wall
  EXPECT_GT(floor, 10 * 160);
}

TEST(Camera, ShortObstacleHidesTheWallOnlyUpToItsHeight) {
  const Camera cam{CameraParams{}};
  Scene scene;
  scene.disc = true;  // a 0.8 m cylinder 1.3 m ahead of the camera, r 0.2 m
  Rng rng(1);
  CameraFrame f;
  cam.render({}, scene, rng, 0, f);
  const int u = 80;  // straight ahead (column centre at -0.5 px: still inside the disc)
  const double hc = cam.params().mount_height_m;
  int disc = 0, above = 0;
  for (int v = 0; v < f.height_px; ++v) {
    const double yd = (v + 0.5 - cam.cy_px()) / cam.fx_px();
    const double z = depth_at(f, u, v);
    const double zd = 1.3;  // front of the disc, nearly: its surface is at 1.5 - 0.2
    const double height_at_disc = hc - yd * zd;
    if (height_at_disc < 0.78 && height_at_disc > 0.02) {
      EXPECT_NEAR(z, zd, 0.01) << v;
      ++disc;
    } else if (height_at_disc > 0.82 && yd < 0) {
      EXPECT_NEAR(z, 3.0, 1e-3) << v;  // over the top of the cylinder: the wall
      ++above;
    }
  }
  EXPECT_GT(disc, 20);
  EXPECT_GT(above, 8);
  // A person (1.7 m) in the same place hides the wall higher up.
  scene.disc_kind = SurfaceKind::kPerson;
  CameraFrame g;
  cam.render({}, scene, rng, 0, g);
  EXPECT_NEAR(depth_at(g, u, 5), 1.3, 0.01);
  EXPECT_NEAR(depth_at(f, u, 5), 3.0, 1e-3);
}

TEST(Camera, SeededNoiseOnColourOnlyAndDeterministic) {
  CameraParams p;
  const Camera cam{p};
  Scene scene;
  scene.disc = true;
  CameraFrame a, b, c;
  Rng r1(5), r2(5), r3(6);
  cam.render({0.2, -0.1, 0.3}, scene, r1, 0, a);
  cam.render({0.2, -0.1, 0.3}, scene, r2, 0, b);
  cam.render({0.2, -0.1, 0.3}, scene, r3, 0, c);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(a.depth_m, c.depth_m);
  CameraFrame depth_only;
  cam.render_depth({0.2, -0.1, 0.3}, scene, 0, depth_only);
  EXPECT_EQ(depth_only.depth_m, a.depth_m);
  EXPECT_TRUE(depth_only.rgb.empty());
  EXPECT_NE(a.rgb, c.rgb);
  // The noise has about the std asked for: differences of two frames, std * sqrt(2).
  double sum2 = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    const double d = (a.rgb[i] - c.rgb[i]) / 255.0;
    sum2 += d * d;
  }
  const double std_diff = std::sqrt(sum2 / a.rgb.size());
  EXPECT_NEAR(std_diff, p.noise_std * std::sqrt(2.0), 0.3 * p.noise_std);
  // The scene's colour depends on the world's appearance seed, the depth does not.
  p.appearance_seed = 99;
  CameraFrame d;
  Rng r4(5);
  Camera(p).render({0.2, -0.1, 0.3}, scene, r4, 0, d);
  EXPECT_NE(a.rgb, d.rgb);
  EXPECT_EQ(a.depth_m, d.depth_m);
}

TEST(Camera, RejectsSettingsThatMakeNoCamera) {
  CameraParams p;
  p.width_px = 1;
  EXPECT_THROW(Camera{p}, std::invalid_argument);
  p = {};
  p.hfov_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Camera{p}, std::invalid_argument);
  p = {};
  p.box_height_m = 3.0;  // above the ceiling
  EXPECT_THROW(Camera{p}, std::invalid_argument);
}

TEST(PseudoScan, WallInRangeReadsItsRangePerBeamAndFartherReadsFree) {
  const Camera cam{CameraParams{}};
  Scene scene;
  scene.wall_x_m = 2.1;  // 2.0 m from the camera
  Rng rng(1);
  CameraFrame f;
  cam.render({}, scene, rng, 0, f);
  const LaserScan s = pseudo_scan(cam, f.depth_m, {}, 42);
  ASSERT_EQ(s.ranges_m.size(), 64u);
  EXPECT_EQ(s.utime, 42);
  EXPECT_NEAR(s.angle_min_rad, -0.5 * cam.params().hfov_rad, 0.01);
  for (size_t b = 0; b < s.ranges_m.size(); ++b) {
    const double a = s.angle_min_rad + b * s.angle_increment_rad;
    // Each beam takes its nearest column, within half a pixel's angle (3.4 mrad) of its own:
    // at the edge of the view that moves 2 / cos(a) by up to 4 mm.
    EXPECT_NEAR(s.ranges_m[b], 2.0 / std::cos(a), 0.006) << b;
  }
  scene.wall_x_m = 4.1;  // beyond the 3.5 m range: nothing
  cam.render({}, scene, rng, 0, f);
  for (float r : pseudo_scan(cam, f.depth_m).ranges_m) EXPECT_TRUE(std::isinf(r) && r > 0);
}

TEST(PseudoScan, ABoxAheadShowsInTheMiddleBeamsOnly) {
  CameraParams p;
  const Camera cam{p};
  Scene scene;
  scene.wall_x_m = 6.1;
  scene.disc = true;
  scene.disc_kind = SurfaceKind::kBox;  // the lowest obstacle class, 0.5 m: still seen
  scene.disc_center = {1.6, 0.0};       // 1.3 m from the camera at its nearest
  Rng rng(1);
  CameraFrame f;
  cam.render({}, scene, rng, 0, f);
  const LaserScan s = pseudo_scan(cam, f.depth_m);
  const size_t mid = s.ranges_m.size() / 2;
  EXPECT_NEAR(s.ranges_m[mid], 1.3, 0.02);
  EXPECT_TRUE(std::isinf(s.ranges_m.front()));
  EXPECT_TRUE(std::isinf(s.ranges_m.back()));
}

TEST(PseudoScan, NanPixelsAreSkippedAndAWrongSizeIsRefused) {
  const Camera cam{CameraParams{}};
  Scene scene;
  scene.wall_x_m = 2.1;
  Rng rng(1);
  CameraFrame f;
  cam.render({}, scene, rng, 0, f);
  auto depth = f.depth_m;
  for (size_t i = 0; i < depth.size(); i += 3) depth[i] = std::numeric_limits<float>::quiet_NaN();
  const LaserScan s = pseudo_scan(cam, depth);
  for (size_t b = 0; b < s.ranges_m.size(); ++b)
    EXPECT_NEAR(s.ranges_m[b], 2.0 / std::cos(s.angle_min_rad + b * s.angle_increment_rad), 0.006);
  std::fill(depth.begin(), depth.end(), std::numeric_limits<float>::quiet_NaN());
  for (float r : pseudo_scan(cam, depth).ranges_m) EXPECT_TRUE(std::isinf(r));
  depth.pop_back();
  EXPECT_THROW(pseudo_scan(cam, depth), std::invalid_argument);
}

}  // namespace
}  // namespace activeslam::sensors
