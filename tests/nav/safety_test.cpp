#include "activeslam/nav/safety.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace activeslam::nav {
namespace {

// A wall across the way, `gap_m` ahead of the footprint's front.
std::vector<Vec2> wall_ahead(double gap_m, double radius_m = 0.177) {
  std::vector<Vec2> pts;
  for (double y = -1.0; y <= 1.0; y += 0.02) pts.push_back({radius_m + gap_m, y});
  return pts;
}

TEST(Safety, AScanBetweenCommandsStopsMotionTowardAnObstacleAtOnce) {
  SafetyFilter f;
  EXPECT_FALSE(f.stop_now(wall_ahead(0.10)));  // standing: nothing to stop
  f.reset({0.3, 0.4});
  EXPECT_FALSE(f.stop_now(wall_ahead(0.30)));  // outside the stop distance
  const auto stop = f.stop_now(wall_ahead(0.10));
  ASSERT_TRUE(stop);
  EXPECT_TRUE(stop->stopped);
  EXPECT_EQ(stop->twist.v_mps, 0.0);
  EXPECT_EQ(stop->twist.omega_radps, 0.4);  // the turn is kept
  EXPECT_EQ(f.last().v_mps, 0.0);           // the next command ramps from standing
  f.reset({-0.2, 0.0});
  EXPECT_FALSE(f.stop_now(wall_ahead(0.10)));  // backing away from it
}

TEST(Safety, StopsForwardMotionInsideTheStopDistanceButLetsItTurnAndBackAway) {
  SafetyParams p;
  SafetyFilter f(p);
  f.reset({0.4, 0.0});
  const SafetyResult r = f.filter({0.4, 0.5}, wall_ahead(0.10), 0.2);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.twist.v_mps, 0.0);  // at once, not after the deceleration limit
  EXPECT_NEAR(r.twist.omega_radps, 0.5, 1e-12);
  EXPECT_NE(r.reason.find("ahead"), std::string::npos) << r.reason;
  // Backwards, away from it: allowed (up to the acceleration limit from standing).
  const SafetyResult back = f.filter({-0.1, 0.0}, wall_ahead(0.10), 0.2);
  EXPECT_FALSE(back.stopped);
  EXPECT_NEAR(back.twist.v_mps, -0.1, 1e-12);
}

TEST(Safety, SlowsSoAsNotToPassTheStopDistanceWithinOnePeriod) {
  SafetyFilter f;
  f.reset({0.4, 0.0});
  // 0.2 m beyond the stop distance: 0.4 m/s for 0.2 s would use 0.08 m of it; 0.05 m less.
  const double beyond = 0.05;
  const SafetyResult r = f.filter({0.4, 0.0}, wall_ahead(SafetyParams{}.stop_distance_m + beyond), 0.2);
  EXPECT_FALSE(r.stopped);
  EXPECT_NEAR(r.twist.v_mps, beyond / 0.2, 1e-6);
}

TEST(Safety, IgnoresWhatIsBesideOrBehindTheWay) {
  SafetyFilter f;
  f.reset({0.4, 0.0});
  std::vector<Vec2> pts = {{0.2, 0.35}, {0.2, -0.35}, {-0.2, 0.0}};  // beside, behind
  const SafetyResult r = f.filter({0.4, 0.0}, pts, 0.2);
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(r.twist.v_mps, 0.4);
  EXPECT_TRUE(r.reason.empty()) << r.reason;
  EXPECT_TRUE(std::isinf(f.free_run_m(pts, +1)));
  EXPECT_EQ(f.free_run_m(pts, -1), 0.0);  // the point behind is inside the stop distance
}

TEST(Safety, EnforcesVelocityAndAccelerationLimits) {
  SafetyParams p;
  p.max_v_mps = 0.3;
  p.max_omega_radps = 0.5;
  p.max_accel_mps2 = 0.5;
  p.max_alpha_radps2 = 1.0;
  SafetyFilter f(p);
  SafetyResult r = f.filter({1.0, -2.0}, {}, 0.2);  // from standing
  EXPECT_NEAR(r.twist.v_mps, 0.1, 1e-12);       // 0.5 m/s^2 for 0.2 s
  EXPECT_NEAR(r.twist.omega_radps, -0.2, 1e-12);  // 1 rad/s^2 for 0.2 s
  for (int i = 0; i < 10; ++i) r = f.filter({1.0, -2.0}, {}, 0.2);
  EXPECT_NEAR(r.twist.v_mps, 0.3, 1e-12);
  EXPECT_NEAR(r.twist.omega_radps, -0.5, 1e-12);
  EXPECT_EQ(r.reason, "velocity limit");
}

TEST(Safety, RefusesNonFiniteCommandsAndBadParams) {
  SafetyFilter f;
  f.reset({0.2, 0.0});
  const SafetyResult r = f.filter({std::numeric_limits<double>::quiet_NaN(), 0.0}, {}, 0.2);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.twist.v_mps, 0.0);
  EXPECT_NE(r.reason.find("non-finite"), std::string::npos);
  SafetyParams bad;
  bad.max_accel_mps2 = 0;
  EXPECT_THROW(SafetyFilter{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace activeslam::nav
