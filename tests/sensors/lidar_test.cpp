// The lidar's noise model on a caster with known geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "activeslam/sensors/lidar.hpp"

namespace activeslam::sensors {
namespace {

// Everything is a circle of radius 2 m around the origin.
class Ring : public RayCaster {
 public:
  double cast_ray(const Vec2& o, double dx, double dy, double max_range) const override {
    const double b = o.x * dx + o.y * dy, c = o.x * o.x + o.y * o.y - 4.0;
    const double t = -b + std::sqrt(b * b - c);
    return t <= max_range ? t : std::numeric_limits<double>::infinity();
  }
};

TEST(Lidar, BeamLayoutIsAFullRevolutionFromMinusPi) {
  LidarParams p;
  p.beams = 8;
  Lidar l(p);
  EXPECT_DOUBLE_EQ(l.beam_angle_rad(0), -kPi);
  EXPECT_DOUBLE_EQ(l.beam_angle_rad(4), 0.0);
  Rng rng(1);
  const LaserScan s = l.scan({}, Ring{}, rng, 42);
  EXPECT_EQ(s.utime, 42);
  EXPECT_DOUBLE_EQ(s.angle_increment_rad, 2 * kPi / 8);
  EXPECT_EQ(s.ranges_m.size(), 8u);
}

TEST(Lidar, RangeNoiseHasTheConfiguredMeanAndStd) {
  LidarParams p;
  p.noise_std_m = 0.05;
  Lidar l(p);
  Rng rng(99);
  double s = 0, s2 = 0;
  int n = 0;
  for (int k = 0; k < 100; ++k) {
    const LaserScan scan = l.scan({0.5, 0.0, 0.3}, Ring{}, rng, 0);
    Ring ring;
    for (int i = 0; i < p.beams; ++i) {
      const double a = 0.3 + l.beam_angle_rad(i);
      const double err = scan.ranges_m[i] - ring.cast_ray({0.5, 0}, std::cos(a), std::sin(a), 12);
      s += err;
      s2 += err * err;
      ++n;
    }
  }
  const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 5 * 0.05 / std::sqrt(n) + 1e-6);  // + float rounding of ranges
  EXPECT_NEAR(sd, 0.05, 0.05 * 0.02);
}

TEST(Lidar, DropoutGivesNoReturnAtTheConfiguredRate) {
  LidarParams p;
  p.dropout_prob = 0.3;
  p.noise_std_m = 0.0;
  Lidar l(p);
  Rng rng(5);
  int inf = 0, n = 0;
  for (int k = 0; k < 100; ++k)
    for (float r : l.scan({}, Ring{}, rng, 0).ranges_m) {
      inf += r == std::numeric_limits<float>::infinity();
      ++n;
    }
  EXPECT_NEAR(static_cast<double>(inf) / n, 0.3, 5 * std::sqrt(0.3 * 0.7 / n));
}

TEST(Lidar, BeyondRangeMaxIsPlusInf) {
  LidarParams p;
  p.range_max_m = 1.5;
  p.noise_std_m = 0.0;
  Rng rng(1);
  for (float r : Lidar(p).scan({}, Ring{}, rng, 0).ranges_m)
    EXPECT_EQ(r, std::numeric_limits<float>::infinity());
}

// Reports the direction it was cast along: range = 10 m + the ray's world angle.
class AngleCaster : public RayCaster {
 public:
  double cast_ray(const Vec2&, double dx, double dy, double) const override {
    return 10.0 + std::atan2(dy, dx);
  }
};

TEST(Lidar, AngleNoiseTurnsTheTrueRayAndKeepsTheReportedAngles) {
  LidarParams p;
  p.noise_std_m = 0.0;
  p.range_max_m = 20.0;
  p.angle_noise_std_rad = 0.01;
  Lidar l(p);
  Rng rng(7);
  double s = 0, s2 = 0;
  int n = 0;
  for (int k = 0; k < 50; ++k) {
    const LaserScan scan = l.scan({}, AngleCaster{}, rng, 0);
    EXPECT_DOUBLE_EQ(scan.angle_min_rad, -kPi);
    EXPECT_DOUBLE_EQ(scan.angle_increment_rad, 2 * kPi / p.beams);
    for (int i = 10; i < p.beams - 10; ++i) {  // away from atan2's cut at +-pi
      const double err = scan.ranges_m[i] - 10.0 - l.beam_angle_rad(i);
      s += err;
      s2 += err * err;
      ++n;
    }
  }
  const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 5 * 0.01 / std::sqrt(n) + 1e-5);  // + float rounding of ranges
  EXPECT_NEAR(sd, 0.01, 0.01 * 0.03);
}

TEST(Lidar, WithoutAngleNoiseEachBeamDrawsTwoNumbersAndCastsAtItsNominalAngle) {
  LidarParams p;
  p.noise_std_m = 0.0;
  p.range_max_m = 20.0;
  Lidar l(p);
  Rng rng(7), expected(7);
  const LaserScan scan = l.scan({}, AngleCaster{}, rng, 0);
  for (int i = 1; i < p.beams; ++i)
    EXPECT_NEAR(scan.ranges_m[i], 10.0 + l.beam_angle_rad(i), 1e-5) << "beam " << i;
  for (int i = 0; i < p.beams; ++i) {
    expected.gaussian();
    expected.uniform();
  }
  EXPECT_EQ(rng.uniform(), expected.uniform());  // the same place in the stream
}

TEST(Lidar, RejectsSettingsThatMakeNoSensor) {
  LidarParams p;
  p.beams = 0;
  EXPECT_THROW(Lidar{p}, std::invalid_argument);
  p = {};
  p.range_min_m = 12.0;
  EXPECT_THROW(Lidar{p}, std::invalid_argument);
  p = {};
  p.dropout_prob = 1.5;
  EXPECT_THROW(Lidar{p}, std::invalid_argument);
  p = {};
  p.angle_noise_std_rad = -0.01;
  EXPECT_THROW(Lidar{p}, std::invalid_argument);
}

}  // namespace
}  // namespace activeslam::sensors

namespace activeslam::sensors {
namespace {

TEST(ScanPoints, RobotFrameEndpointsWithTooCloseKeptAndNoReturnsDropped) {
  LaserScan s;
  s.angle_min_rad = 0.0;
  s.angle_increment_rad = kPi / 2;
  s.range_min_m = 0.15;
  s.range_max_m = 12.0;
  const float inf = std::numeric_limits<float>::infinity();
  s.ranges_m = {1.0f, inf, -inf, std::nanf("")};  // ahead, left: none, behind: touching, right: NaN
  const Pose2 X_RL{0.1, 0.0, 0.0};
  const auto pts = scan_points(s, X_RL);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_NEAR(pts[0].x, 1.1, 1e-9);
  EXPECT_NEAR(pts[0].y, 0.0, 1e-9);
  EXPECT_NEAR(pts[1].x, 0.1 - 0.15, 1e-9);  // -inf as an obstacle at range_min_m
  EXPECT_EQ(scan_points(s, X_RL, 0.5).size(), 1u);  // the 1 m return is beyond 0.5 m
}

}  // namespace
}  // namespace activeslam::sensors
