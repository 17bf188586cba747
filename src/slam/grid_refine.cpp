#include "grid_refine.hpp"

#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/math/wrap2pi.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace activeslam::slam {

using mrpt::maps::COccupancyGridMap2D;
using mrpt::poses::CPose2D;

namespace {

struct NormalEquations {
  std::array<std::array<double, 3>, 3> H{};  // J^T J
  std::array<double, 3> b{};                 // J^T r
  double cost = 0.0;
  int on_grid = 0;
};

NormalEquations linearise(const COccupancyGridMap2D& g, const mrpt::maps::CPointsMap& points_R,
                          const CPose2D& X_MR, int point_step) {
  const auto& x_R = points_R.getPointsBufferRef_x();
  const auto& y_R = points_R.getPointsBufferRef_y();
  const double res = g.getResolution(), x0 = g.getXMin(), y0 = g.getYMin();
  const int nx = static_cast<int>(g.getSizeX()), ny = static_cast<int>(g.getSizeY());
  const auto& cells = g.getRawMap();
  // MRPT's cells hold the probability of being free.
  auto occupied = [&](int i, int j) {
    return 1.0 - COccupancyGridMap2D::l2p(cells[static_cast<size_t>(i) + static_cast<size_t>(j) * static_cast<size_t>(nx)]);
  };
  const double c = std::cos(X_MR.phi()), s = std::sin(X_MR.phi());
  NormalEquations e;
  for (size_t k = 0; k < x_R.size(); k += static_cast<size_t>(std::max(1, point_step))) {
    const double px = x_R[k], py = y_R[k];
    const double wx = X_MR.x() + c * px - s * py, wy = X_MR.y() + s * px + c * py;
    // Cell (i, j)'s centre is at (x0 + (i + 0.5) res, y0 + (j + 0.5) res).
    const double u = (wx - x0) / res - 0.5, v = (wy - y0) / res - 0.5;
    const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
    double m = 0.5, dm_dx = 0.0, dm_dy = 0.0;  // off the grid: unknown, and flat
    if (i >= 0 && j >= 0 && i + 1 < nx && j + 1 < ny) {
      const double fu = u - i, fv = v - j;
      const double p00 = occupied(i, j), p10 = occupied(i + 1, j), p01 = occupied(i, j + 1),
                   p11 = occupied(i + 1, j + 1);
      m = (1 - fv) * ((1 - fu) * p00 + fu * p10) + fv * ((1 - fu) * p01 + fu * p11);
      dm_dx = ((1 - fv) * (p10 - p00) + fv * (p11 - p01)) / res;
      dm_dy = ((1 - fu) * (p01 - p00) + fu * (p11 - p10)) / res;
      ++e.on_grid;
    }
    const double r = 1.0 - m;
    e.cost += r * r;
    const std::array<double, 3> J{dm_dx, dm_dy,
                                  dm_dx * (-s * px - c * py) + dm_dy * (c * px - s * py)};
    for (int a = 0; a < 3; ++a) {
      e.b[a] += J[a] * r;
      for (int b = 0; b < 3; ++b) e.H[a][b] += J[a] * J[b];
    }
  }
  return e;
}

}  // namespace

CPose2D refine_pose_on_grid(const COccupancyGridMap2D& grid, const mrpt::maps::CPointsMap& points_R,
                            const CPose2D& start, const GridRefinement& params) {
  if (params.iterations <= 0) return start;
  CPose2D X = start;
  NormalEquations e = linearise(grid, points_R, X, params.point_step);
  if (e.on_grid < 20) return start;
  double lambda = 1e-3;
  for (int it = 0; it < params.iterations; ++it) {
    mrpt::math::CMatrixDouble33 A;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) A(a, b) = e.H[a][b] + (a == b ? lambda * e.H[a][a] + 1e-9 : 0.0);
    const auto A_inv = A.inverse_LLt();
    std::array<double, 3> d{};
    for (int a = 0; a < 3; ++a) d[a] = A_inv(a, 0) * e.b[0] + A_inv(a, 1) * e.b[1] + A_inv(a, 2) * e.b[2];
    const CPose2D Y(X.x() + d[0], X.y() + d[1], X.phi() + d[2]);
    NormalEquations f = linearise(grid, points_R, Y, params.point_step);
    if (f.cost < e.cost) {
      X = Y;
      e = f;
      lambda *= 0.3;
      if (std::fabs(d[0]) + std::fabs(d[1]) < 1e-4 && std::fabs(d[2]) < 1e-4) break;
    } else {
      lambda *= 10.0;
    }
  }
  if (std::hypot(X.x() - start.x(), X.y() - start.y()) > params.max_shift_m ||
      std::fabs(mrpt::math::wrapToPi(X.phi() - start.phi())) > params.max_turn_rad)
    return start;
  return X;
}

}  // namespace activeslam::slam
