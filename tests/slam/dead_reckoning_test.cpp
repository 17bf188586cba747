#include <gtest/gtest.h>

#include "activeslam/slam/dead_reckoning.hpp"

namespace activeslam::slam {
namespace {

TEST(DeadReckoning, ComposesTheStartPoseWithOdometryAndGrowsItsCovariance) {
  DeadReckoning dr(sensors::OdometryParams{});
  EXPECT_THROW(dr.update({}), std::logic_error);
  const Pose2 start{1.0, 2.0, kPi / 2};
  dr.initialize(start);
  sensors::OdometryReading o;
  PoseEstimate e = dr.update(o);  // odometry at its origin: the start pose, exactly
  EXPECT_EQ(e.X_MR.x, start.x);
  EXPECT_EQ(e.X_MR.yaw, start.yaw);
  EXPECT_EQ(e.covariance[0], 0.0);
  double prev_var = 0.0;
  for (int k = 1; k <= 10; ++k) {
    o.utime = k * 200000;
    o.X_OR = {0.08 * k, 0.0, 0.0};  // straight ahead in the odom frame = +y in the map
    e = dr.update(o);
    EXPECT_GT(e.covariance[4], prev_var);  // var(y) grows along the direction of travel
    prev_var = e.covariance[4];
  }
  EXPECT_NEAR(e.X_MR.x, 1.0, 1e-12);
  EXPECT_NEAR(e.X_MR.y, 2.8, 1e-12);
  EXPECT_EQ(e.utime, 2000000);
  // Symmetric, positive diagonal.
  EXPECT_NEAR(e.covariance[1], e.covariance[3], 1e-15);
  EXPECT_GT(e.covariance[0], 0.0);
  EXPECT_GT(e.covariance[8], 0.0);
}

TEST(DeadReckoning, AnchorsOdometryThatDoesNotStartAtTheOrigin) {
  DeadReckoning dr(sensors::OdometryParams{});
  dr.initialize({5.0, 5.0, 0.0});
  sensors::OdometryReading o;
  o.X_OR = {10.0, -3.0, 1.0};  // a robot whose odometry ran before
  EXPECT_NEAR(dr.update(o).X_MR.x, 5.0, 1e-12);
  o.X_OR = o.X_OR * Pose2{1.0, 0.0, 0.0};
  const PoseEstimate e = dr.update(o);
  EXPECT_NEAR(e.X_MR.x, 6.0, 1e-12);
  EXPECT_NEAR(e.X_MR.y, 5.0, 1e-12);
}

}  // namespace
}  // namespace activeslam::slam
