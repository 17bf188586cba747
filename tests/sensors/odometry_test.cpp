// The odometry motion model's noise statistics (Probabilistic Robotics, Table 5.6).
#include <gtest/gtest.h>

#include <cmath>

#include "activeslam/sensors/odometry.hpp"

namespace activeslam::sensors {
namespace {

struct Moments {
  double mean = 0, sd = 0;
};
template <class F>
Moments moments(int n, F f) {
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = f();
    s += x;
    s2 += x * x;
  }
  Moments m;
  m.mean = s / n;
  m.sd = std::sqrt(s2 / n - m.mean * m.mean);
  return m;
}

TEST(Odometry, DecomposeAndComposeRoundTrip) {
  for (const Pose2 d : {Pose2{0.1, 0.02, 0.3}, Pose2{-0.08, 0.01, -0.2}, Pose2{0, 0, 0.5}}) {
    const Pose2 back = compose(decompose(d));
    EXPECT_NEAR(back.x, d.x, 1e-12);
    EXPECT_NEAR(back.y, d.y, 1e-12);
    EXPECT_NEAR(back.yaw, d.yaw, 1e-12);
  }
}

TEST(Odometry, TranslationNoiseStdGrowsWithTheMotion) {
  OdometryParams p;
  p.alpha = {0.02, 0.01, 0.05, 0.01};
  Rng rng(11);
  const int n = 100000;
  const Pose2 straight{0.1, 0.0, 0.0};
  const Moments trans = moments(n, [&] {
    return decompose(sample_odometry_increment(straight, p, rng)).trans_m;
  });
  const double sd_trans = std::sqrt(p.alpha[2] * 0.01);  // no rotation: a3 * trans^2
  EXPECT_NEAR(trans.mean, 0.1, 5 * sd_trans / std::sqrt(n));
  EXPECT_NEAR(trans.sd, sd_trans, sd_trans * 0.02);
  // Heading change is rot1 + rot2, each with variance a2 * trans^2.
  const Moments yaw =
      moments(n, [&] { return sample_odometry_increment(straight, p, rng).yaw; });
  const double sd_yaw = std::sqrt(2 * p.alpha[1] * 0.01);
  EXPECT_NEAR(yaw.mean, 0.0, 5 * sd_yaw / std::sqrt(n));
  EXPECT_NEAR(yaw.sd, sd_yaw, sd_yaw * 0.02);
}

TEST(Odometry, RotationNoiseForATurnInPlace) {
  OdometryParams p;
  p.alpha = {0.05, 0.0, 0.0, 0.0};
  Rng rng(3);
  const int n = 100000;
  const Moments yaw =
      moments(n, [&] { return sample_odometry_increment({0, 0, 0.4}, p, rng).yaw; });
  const double sd = std::sqrt(p.alpha[0] * 0.16);  // all of it is rot2
  EXPECT_NEAR(yaw.mean, 0.4, 5 * sd / std::sqrt(n));
  EXPECT_NEAR(yaw.sd, sd, sd * 0.02);
}

TEST(Odometry, DriftsFromTheTruthAndIsExactWithoutNoise) {
  const Pose2 a{1, 1, 0.2};
  Pose2 b = a;
  OdometryParams exact;
  exact.alpha = {0, 0, 0, 0};
  WheelOdometry clean(exact), noisy(OdometryParams{});
  Rng r1(1), r2(1);
  for (int k = 0; k < 100; ++k) {
    const Pose2 next = b * Pose2{0.08, 0.0, 0.05};
    clean.update(b, next, 0.2, k, r1);
    noisy.update(b, next, 0.2, k, r2);
    b = next;
  }
  const Pose2 truth_in_odom = a.inverse() * b;
  EXPECT_NEAR(clean.reading().X_OR.x, truth_in_odom.x, 1e-9);
  EXPECT_NEAR(clean.reading().X_OR.y, truth_in_odom.y, 1e-9);
  EXPECT_NEAR(clean.reading().v_mps, 0.4, 1e-9);
  EXPECT_NEAR(clean.reading().omega_radps, 0.25, 1e-9);
  EXPECT_GT(std::hypot(noisy.reading().X_OR.x - truth_in_odom.x,
                       noisy.reading().X_OR.y - truth_in_odom.y),
            0.01);
}

}  // namespace
}  // namespace activeslam::sensors
