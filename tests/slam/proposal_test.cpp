// The optimal proposal's Gaussian (src/slam/proposal.hpp): a scan holds the pose where it sees
// surfaces across the motion, and the odometry holds it where it sees none.
#include "../../src/slam/proposal.hpp"

#include <gtest/gtest.h>

#include <mrpt/maps/CSimplePointsMap.h>

#include <cmath>

using activeslam::slam::fuse_with_motion;
using activeslam::slam::PoseGaussian;
using activeslam::slam::scan_information;
using mrpt::math::CMatrixDouble33;
using mrpt::poses::CPose2D;

namespace {

// A 360-beam scan, in the robot's frame, of walls at y = +-0.75 m (a corridor along x, its ends
// out of range), and with end_wall_m > 0 also of a wall across it at x = end_wall_m.
mrpt::maps::CSimplePointsMap corridor_scan(double end_wall_m = 0.0) {
  mrpt::maps::CSimplePointsMap pts;
  for (int i = 0; i < 360; ++i) {
    const double a = -M_PI + 2 * M_PI * i / 360, c = std::cos(a), s = std::sin(a);
    double r = std::abs(s) > 1e-9 ? 0.75 / std::abs(s) : 1e9;
    if (end_wall_m > 0 && c > 1e-9) r = std::min(r, end_wall_m / c);
    if (r < 12.0) pts.insertPoint(static_cast<float>(r * c), static_cast<float>(r * s), 0.f);
  }
  return pts;
}

PoseGaussian motion_round(const CPose2D& X, double sd_xy_m, double sd_yaw_rad) {
  PoseGaussian m;
  m.mean = X;
  m.cov.setZero();
  m.cov(0, 0) = m.cov(1, 1) = sd_xy_m * sd_xy_m;
  m.cov(2, 2) = sd_yaw_rad * sd_yaw_rad;
  return m;
}

}  // namespace

TEST(ScanInformation, ACorridorsWallsSayNothingAlongIt) {
  const CMatrixDouble33 corridor = scan_information(corridor_scan(), 1, 0.05, 0.5);
  EXPECT_GT(corridor(1, 1), 1e5);                   // across: hundreds of points, 5 cm each
  EXPECT_LT(corridor(0, 0), 1e-3 * corridor(1, 1));  // along: nothing
  // A wall across the corridor 3 m ahead pins it along it too.
  const CMatrixDouble33 closed = scan_information(corridor_scan(3.0), 1, 0.05, 0.5);
  EXPECT_GT(closed(0, 0), 1e-2 * closed(1, 1));
  // Every 4th point at the same std carries a quarter of it.
  EXPECT_NEAR(scan_information(corridor_scan(), 4, 0.05, 0.5)(1, 1), corridor(1, 1) / 4, 0.05 * corridor(1, 1));
}

TEST(FuseWithMotion, TheScanHoldsThePoseAcrossTheCorridorAndTheOdometryAlongIt) {
  const CMatrixDouble33 info_R = scan_information(corridor_scan(), 1, 0.05, 0.5);
  // The robot heads along +y in the map (its x is the map's y); the match slid 0.3 m along the
  // corridor from where the odometry puts it, and 4 cm across.
  const CPose2D X_odo(2.0, 5.0, M_PI / 2), X_match(2.04, 5.3, M_PI / 2);
  const PoseGaussian motion = motion_round(X_odo, 0.03, 0.03);
  const PoseGaussian g = fuse_with_motion(X_match, info_R, motion);
  EXPECT_NEAR(g.mean.y(), X_odo.y(), 0.01);    // along: the odometry
  EXPECT_NEAR(g.mean.x(), X_match.x(), 0.002);  // across: the scan
  EXPECT_NEAR(std::sqrt(g.cov(1, 1)), 0.03, 0.003);  // along: the motion model's std
  EXPECT_LT(std::sqrt(g.cov(0, 0)), 0.01);           // across: far tighter
  // Facing a wall 3 m ahead as well (28 beams on it), the scan holds it along the corridor too:
  // within a tenth of the 0.3 m between the two.
  const PoseGaussian closed = fuse_with_motion(X_match, scan_information(corridor_scan(3.0), 1, 0.05, 0.5), motion);
  EXPECT_NEAR(closed.mean.y(), X_match.y(), 0.03);
  EXPECT_LT(std::sqrt(closed.cov(1, 1)), 0.01);
}

TEST(FuseWithMotion, YawIsWrappedAcrossPi) {
  const CMatrixDouble33 info_R = scan_information(corridor_scan(), 1, 0.05, 0.5);
  const PoseGaussian motion = motion_round(CPose2D(0, 0, M_PI - 0.01), 0.03, 0.03);
  const PoseGaussian g = fuse_with_motion(CPose2D(0, 0, -M_PI + 0.01), info_R, motion);
  EXPECT_GT(std::abs(g.mean.phi()), M_PI - 0.02);  // between the two, not through zero
}
