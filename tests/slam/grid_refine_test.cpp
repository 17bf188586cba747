// Refining a scan's pose on an occupancy grid (src/slam/grid_refine.hpp): it finds the pose
// ICP's cell centres cannot, and never goes further than its bounds.
#include "../../src/slam/grid_refine.hpp"
#include "room.hpp"

#include <gtest/gtest.h>

#include <mrpt/math/wrap2pi.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/slam/CICP.h>

#include <cmath>
#include <random>

using activeslam::slam::GridRefinement;
using activeslam::slam::refine_pose_on_grid;
using mrpt::maps::COccupancyGridMap2D;
using mrpt::poses::CPose2D;

namespace {

// A 360-degree scan of the room (room.hpp), taken from X_MR, with 1 cm of range noise: beam i
// at yaw -pi + 2 pi i / n. MRPT lays the beams out one way for its grid insertion (aperture / n
// apart) and another for its points (aperture / (n - 1) apart), so the scan is given to each
// its own way (as rbpf_slam.cpp's Layout does).
enum class For { kGrid, kPoints };
mrpt::obs::CObservation2DRangeScan scan_of_room(const CPose2D& X_MR, std::mt19937& rng, For use) {
  std::normal_distribution<double> noise(0.0, 0.01);
  mrpt::obs::CObservation2DRangeScan o;
  const int n = 360;
  const double step = 2 * M_PI / n;
  o.resizeScan(n);
  o.maxRange = 8.f;
  o.rightToLeft = true;
  if (use == For::kGrid) {
    o.aperture = static_cast<float>(step * n);
  } else {
    o.aperture = static_cast<float>(step * (n - 1));
    o.sensorPose = mrpt::poses::CPose3D(0, 0, 0, -step / 2, 0, 0);
  }
  for (int i = 0; i < n; ++i) {
    const double a = X_MR.phi() - M_PI + step * i;
    const double r = activeslam::test::room_range(X_MR.x(), X_MR.y(), a);
    o.setScanRange(i, static_cast<float>(r + noise(rng)));
    o.setScanRangeValidity(i, true);
  }
  return o;
}

struct Fixture {
  COccupancyGridMap2D grid{-1.f, 5.f, -1.f, 4.f, 0.05f};
  mrpt::maps::CSimplePointsMap pts;
  CPose2D truth{1.43, 1.37, 0.31};

  Fixture() {
    std::mt19937 rng(5);
    // The map: scans from a few poses round the room, as a filter would have inserted them.
    for (const CPose2D& X : {CPose2D(1.0, 1.0, 0.0), CPose2D(1.8, 1.6, 0.5), CPose2D(1.2, 2.0, -0.4),
                             CPose2D(2.0, 0.8, 1.2)})
      for (int k = 0; k < 3; ++k) grid.insertObservation(scan_of_room(X, rng, For::kGrid), mrpt::poses::CPose3D(X));
    pts.insertionOptions.minDistBetweenLaserPoints = 0.02f;
    pts.insertObservation(scan_of_room(truth, rng, For::kPoints));
  }
};

double shift(const CPose2D& a, const CPose2D& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }
double turn(const CPose2D& a, const CPose2D& b) { return std::fabs(mrpt::math::wrapToPi(a.phi() - b.phi())); }

TEST(GridRefinement, FindsThePoseWithinACell) {
  const Fixture f;
  // Starts 1.5 to 2.5 cm (a third to a half of a cell) and 0.6 degrees off, all round. The
  // first step of each is ICP against the same grid, as the filter's proposal runs it (the
  // rawlog settings): it pairs points with cell centres and ends 2 to 4 cm off.
  mrpt::slam::CICP icp;
  icp.options.maxIterations = 60;
  icp.options.thresholdDist = 1.0;
  icp.options.thresholdAng = 0.087;
  icp.options.smallestThresholdDist = 0.1;
  icp.options.corresponding_points_decimation = 5;
  for (int k = 0; k < 8; ++k) {
    const double a = k * M_PI / 4, d = 0.015 + 0.01 * (k % 3) / 2;
    const CPose2D start(f.truth.x() + d * std::cos(a), f.truth.y() + d * std::sin(a),
                        f.truth.phi() + (k % 2 ? 1 : -1) * 0.01);
    const CPose2D X = refine_pose_on_grid(f.grid, f.pts, start, GridRefinement{});
    EXPECT_LT(shift(X, f.truth), 0.007) << "start " << k;
    EXPECT_LT(turn(X, f.truth), 0.009) << "start " << k;

    mrpt::slam::CICP::TReturnInfo info;
    const CPose2D I = icp.Align(&f.grid, &f.pts, start, info)->getMeanVal();
    const CPose2D R = refine_pose_on_grid(f.grid, f.pts, I, GridRefinement{});
    EXPECT_LT(shift(R, f.truth), 0.007) << "start " << k << ", after ICP";
    EXPECT_LT(shift(R, f.truth), shift(I, f.truth) / 3) << "start " << k << ", after ICP";
    EXPECT_LT(turn(R, f.truth), 0.009) << "start " << k << ", after ICP";
  }
}

TEST(GridRefinement, NoIterationsLeaveTheStart) {
  const Fixture f;
  const CPose2D start(f.truth.x() + 0.02, f.truth.y(), f.truth.phi());
  GridRefinement none;
  none.iterations = 0;
  const CPose2D X = refine_pose_on_grid(f.grid, f.pts, start, none);
  EXPECT_EQ(X.x(), start.x());
  EXPECT_EQ(X.y(), start.y());
  EXPECT_EQ(X.phi(), start.phi());
}

TEST(GridRefinement, NeverMovesBeyondItsBounds) {
  const Fixture f;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3), v(-0.2, 0.2);
  int moved = 0;
  for (int k = 0; k < 50; ++k) {
    const CPose2D start(f.truth.x() + u(rng), f.truth.y() + u(rng), f.truth.phi() + v(rng));
    const GridRefinement p;
    const CPose2D X = refine_pose_on_grid(f.grid, f.pts, start, p);
    EXPECT_LE(shift(X, start), p.max_shift_m) << "start " << k;
    EXPECT_LE(turn(X, start), p.max_turn_rad) << "start " << k;
    moved += shift(X, start) > 0.0;
  }
  EXPECT_GT(moved, 0);  // the bound held on refinements, not only on refusals
}

TEST(GridRefinement, APoseOffTheGridIsLeftAlone) {
  const Fixture f;
  const CPose2D start(40.0, 40.0, 0.0);
  const CPose2D X = refine_pose_on_grid(f.grid, f.pts, start, GridRefinement{});
  EXPECT_EQ(X.x(), start.x());
  EXPECT_EQ(X.y(), start.y());
}

}  // namespace
