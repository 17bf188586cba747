// The Gaussian the optimal proposal draws each particle's pose from. Internal to the slam
// module (it speaks MRPT types).
#pragma once

#include <mrpt/maps/CPointsMap.h>
#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/poses/CPose2D.h>

namespace activeslam::slam {

// What one scan says about the pose it was taken from, as the likelihood field weighs it: the
// information matrix (x, y, yaw), in the robot's frame, of every `decimation`-th point's
// distance to the surface through it, each with std sigma_m: sum of a a^T / sigma^2 with
// a = (n, p x n), p the point and n the surface's normal there, estimated from the points two
// either side (none where either is farther than max_gap_m: an edge, not a surface). Facing
// walls all round, it is large in every direction; in a corridor, whose walls' normals all
// point across it, it is near zero along it.
mrpt::math::CMatrixDouble33 scan_information(const mrpt::maps::CPointsMap& points_R, int decimation,
                                             double sigma_m, double max_gap_m);

struct PoseGaussian {
  mrpt::poses::CPose2D mean;
  mrpt::math::CMatrixDouble33 cov;  ///< x, y, yaw in the map frame
};

// A covariance of (x, y, yaw) given in a frame turned by yaw, in the frame it is turned from.
mrpt::math::CMatrixDouble33 turn_covariance(const mrpt::math::CMatrixDouble33& C, double yaw);

// The product of the scan's Gaussian round the scan-matched pose X_match (information
// info_R, in the robot's frame at X_match) and the motion model's round the odometry's
// prediction. Where the scan is sure (across a corridor) the match stands; where it sees
// nothing (along the corridor) the odometry and its noise do, so no sample moves along a
// corridor further than the odometry allows.
PoseGaussian fuse_with_motion(const mrpt::poses::CPose2D& X_match, const mrpt::math::CMatrixDouble33& info_R,
                              const PoseGaussian& motion);

}  // namespace activeslam::slam
