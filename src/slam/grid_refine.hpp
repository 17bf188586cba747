// Sub-cell refinement of a scan's pose on an occupancy grid. Internal to the slam module (it
// speaks MRPT types).
#pragma once

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CPointsMap.h>
#include <mrpt/poses/CPose2D.h>

namespace activeslam::slam {

struct GridRefinement {
  int iterations = 10;        ///< Levenberg-Marquardt steps; 0 leaves the start as it is
  double max_shift_m = 0.05;  ///< a result further than this from the start is refused ...
  double max_turn_rad = 0.035;  ///< ... and one turned further than this
  int point_step = 1;         ///< every n-th scan point
};

// The pose X_MR near `start` at which the scan's points (`points_R`, in the robot's frame) fall
// on the most occupied cells: Levenberg-Marquardt on sum_i (1 - occupancy(X_MR * p_i))^2,
// the occupancy interpolated bilinearly between cell centres (Kohlbrecher et al. 2011, Hector
// SLAM). ICP against a grid pairs points with cell centres, which is good to about half a cell;
// the interpolated occupancy has a slope between cells and so locates a wall within one.
// A step is taken only when it lowers the cost. Returns `start` when fewer than 20 points lie
// on the grid or the result moved beyond the bounds: then the scan fits a different wall
// better than the one ICP matched, and ICP's answer stands.
mrpt::poses::CPose2D refine_pose_on_grid(const mrpt::maps::COccupancyGridMap2D& grid,
                                         const mrpt::maps::CPointsMap& points_R,
                                         const mrpt::poses::CPose2D& start,
                                         const GridRefinement& params);

}  // namespace activeslam::slam
