#include "proposal.hpp"

#include <mrpt/math/wrap2pi.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace activeslam::slam {

using mrpt::math::CMatrixDouble33;
using mrpt::poses::CPose2D;

CMatrixDouble33 scan_information(const mrpt::maps::CPointsMap& points_R, int decimation, double sigma_m,
                                 double max_gap_m) {
  const auto& x = points_R.getPointsBufferRef_x();
  const auto& y = points_R.getPointsBufferRef_y();
  CMatrixDouble33 info;
  info.setZero();
  const double w = 1.0 / (sigma_m * sigma_m), gap2 = max_gap_m * max_gap_m;
  const size_t n = x.size(), step = static_cast<size_t>(std::max(1, decimation));
  for (size_t k = 2; k + 2 < n; k += step) {
    const double ax = x[k] - x[k - 2], ay = y[k] - y[k - 2];
    const double bx = x[k + 2] - x[k], by = y[k + 2] - y[k];
    if (ax * ax + ay * ay > gap2 || bx * bx + by * by > gap2) continue;
    const double tx = x[k + 2] - x[k - 2], ty = y[k + 2] - y[k - 2];
    const double t = std::hypot(tx, ty);
    if (t <= 0.0) continue;
    const double nx = -ty / t, ny = tx / t;
    const double a[3] = {nx, ny, x[k] * ny - y[k] * nx};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) info(i, j) += w * a[i] * a[j];
  }
  return info;
}

CMatrixDouble33 turn_covariance(const CMatrixDouble33& C, double yaw) {
  CMatrixDouble33 T;
  T.setZero();
  T(0, 0) = std::cos(yaw), T(0, 1) = -std::sin(yaw), T(1, 0) = std::sin(yaw), T(1, 1) = std::cos(yaw), T(2, 2) = 1.0;
  CMatrixDouble33 out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double v = 0.0;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) v += T(i, a) * C(a, b) * T(j, b);
      out(i, j) = v;
    }
  return out;
}

PoseGaussian fuse_with_motion(const CPose2D& X_match, const CMatrixDouble33& info_R, const PoseGaussian& motion) {
  // The scan's information in the map frame: the normals turn with the robot, p x n does not.
  const CMatrixDouble33 info_M = turn_covariance(info_R, X_match.phi());
  const CMatrixDouble33 motion_info = motion.cov.inverse_LLt();
  CMatrixDouble33 sum = info_M + motion_info;
  for (int i = 0; i < 3; ++i) sum(i, i) += 1e-12;
  PoseGaussian g;
  g.cov = sum.inverse_LLt();
  // mean = X_match + cov * motion_info * (X_odo - X_match), the yaw difference wrapped.
  const double d[3] = {motion.mean.x() - X_match.x(), motion.mean.y() - X_match.y(),
                       mrpt::math::wrapToPi(motion.mean.phi() - X_match.phi())};
  double md[3];
  for (int i = 0; i < 3; ++i) md[i] = motion_info(i, 0) * d[0] + motion_info(i, 1) * d[1] + motion_info(i, 2) * d[2];
  double shift[3];
  for (int i = 0; i < 3; ++i) shift[i] = g.cov(i, 0) * md[0] + g.cov(i, 1) * md[1] + g.cov(i, 2) * md[2];
  g.mean = CPose2D(X_match.x() + shift[0], X_match.y() + shift[1], mrpt::math::wrapToPi(X_match.phi() + shift[2]));
  return g;
}

}  // namespace activeslam::slam
