#include "grid_matching.hpp"

#include <mrpt/core/round.h>
#include <mrpt/maps/CPointsMap.h>
#include <mrpt/math/TPoint3D.h>
#include <mrpt/math/TPose2D.h>
#include <mrpt/poses/CPose2D.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace activeslam::slam {

using mrpt::maps::COccupancyGridMap2D;

// The arithmetic below is MRPT's (COccupancyGridMap2D_common.cpp, 2.5.8) expression for
// expression, types included: the same floats give the same correspondences.
void MatchingGrid::determineMatching2D(const mrpt::maps::CMetricMap* other_map,
                                       const mrpt::poses::CPose2D& other_map_pose,
                                       mrpt::tfest::TMatchingPairList& correspondences,
                                       const mrpt::maps::TMatchingParams& params,
                                       mrpt::maps::TMatchingExtraResults& extra_results) const {
  if (!params.onlyKeepTheClosest) {
    COccupancyGridMap2D::determineMatching2D(other_map, other_map_pose, correspondences, params,
                                             extra_results);
    return;
  }
  extra_results = mrpt::maps::TMatchingExtraResults();
  ASSERT_GT_(params.decimation_other_map_points, 0);
  ASSERT_LT_(params.offset_other_map_points, params.decimation_other_map_points);
  ASSERT_(other_map->GetRuntimeClass()->derivedFrom(CLASS_ID(mrpt::maps::CPointsMap)));
  const auto* points = static_cast<const mrpt::maps::CPointsMap*>(other_map);
  const mrpt::math::TPose2D pose = other_map_pose.asTPose();
  const size_t n = points->size();
  std::vector<float> xs(n), ys(n);
  const float sin_phi = std::sin(pose.phi);
  const float cos_phi = std::cos(pose.phi);
  const int range = mrpt::round(params.maxDistForCorrespondence / m_resolution);
  correspondences.clear();
  if (!n) return;

  const auto& px = points->getPointsBufferRef_x();
  const auto& py = points->getPointsBufferRef_y();
  const auto& pz = points->getPointsBufferRef_z();
  const size_t step = params.decimation_other_map_points;
  float x_min = std::numeric_limits<float>::max(), x_max = -std::numeric_limits<float>::max();
  float y_min = std::numeric_limits<float>::max(), y_max = -std::numeric_limits<float>::max();
  for (size_t k = params.offset_other_map_points; k < n; k += step) {
    const float xx = xs[k] = pose.x + cos_phi * px[k] - sin_phi * py[k];
    const float yy = ys[k] = pose.y + sin_phi * px[k] + cos_phi * py[k];
    x_min = std::min(x_min, xx);
    x_max = std::max(x_max, xx);
    y_min = std::min(y_min, yy);
    y_max = std::max(y_max, yy);
  }
  if (x_min > m_xMax || x_max < m_xMin || y_min > m_yMax || y_max < m_yMin) return;

  const cellType occupied_below = p2l(0.5f);
  const int sx = static_cast<int>(m_size_x), sy = static_cast<int>(m_size_y);
  size_t with_corr = 0;
  float sum_sq = 0;
  for (size_t k = params.offset_other_map_points; k < n; k += step) {
    const float x = xs[k], y = ys[k];
    // MRPT's limit: the plain distance while no occupied cell of the window has been met, this
    // one (the same for every cell of the point) once one has.
    float max_sq = mrpt::square(params.maxDistForCorrespondence);
    const float max_sq_occupied = mrpt::square(
        params.maxAngularDistForCorrespondence *
            params.angularDistPivotPoint.distanceTo(mrpt::math::TPoint3D(x, y, 0)) +
        params.maxDistForCorrespondence);
    const int cx0 = x2idx(x), cy0 = y2idx(y);
    const int cx_min = std::max(0, cx0 - range), cx_max = std::min(sx - 1, cx0 + range);
    const int cy_min = std::max(0, cy0 - range), cy_max = std::min(sy - 1, cy0 + range);
    float min_dist = 1e6;
    int best_cx = -1, best_cy = -1;
    bool has_corr = false;
    const auto visit = [&](int cx, int cy) {
      if (m_map[cx + cy * m_size_x] >= occupied_below) return;
      const float rx = idx2x(cx) - x;
      const float ry = idx2y(cy) - y;
      max_sq = max_sq_occupied;
      const float d = mrpt::square(rx) + mrpt::square(ry);
      if (!(d < max_sq)) return;
      has_corr = true;
      // MRPT keeps the first strictly nearer cell of a scan over cx, then cy.
      if (d < min_dist || (d == min_dist && (cx < best_cx || (cx == best_cx && cy < best_cy)))) {
        min_dist = d;
        best_cx = cx;
        best_cy = cy;
      }
    };
    for (int r = 0; r <= range; ++r) {
      // A point lies in its cell (x2idx truncates; float error is far below a tenth of a cell),
      // and ring r's centres are r cells from that cell's centre along one axis: every one is
      // more than (r - 0.6) cells from the point, and none is nearer than the nearest found.
      if (best_cx >= 0 && mrpt::square((r - 0.6f) * m_resolution) > min_dist) break;
      const int x0 = std::max(cx_min, cx0 - r), x1 = std::min(cx_max, cx0 + r);
      const int y0 = std::max(cy_min, cy0 - r), y1 = std::min(cy_max, cy0 + r);
      if (x0 > x1 || y0 > y1) continue;  // a point off the grid: this ring misses the window
      if (r == 0) {
        visit(cx0, cy0);
        continue;
      }
      if (cy0 - r >= cy_min)
        for (int cx = x0; cx <= x1; ++cx) visit(cx, cy0 - r);
      if (cy0 + r <= cy_max)
        for (int cx = x0; cx <= x1; ++cx) visit(cx, cy0 + r);
      const int yi0 = std::max(y0, cy0 - r + 1), yi1 = std::min(y1, cy0 + r - 1);
      if (cx0 - r >= cx_min)
        for (int cy = yi0; cy <= yi1; ++cy) visit(cx0 - r, cy);
      if (cx0 + r <= cx_max)
        for (int cy = yi0; cy <= yi1; ++cy) visit(cx0 + r, cy);
    }
    if (best_cx >= 0 && min_dist < max_sq) {
      mrpt::tfest::TMatchingPair mp;
      mp.globalIdx = best_cx + best_cy * m_size_x;
      mp.global.x = idx2x(best_cx);
      mp.global.y = idx2y(best_cy);
      mp.global.z = pz[k];
      mp.localIdx = k;
      mp.local.x = px[k];
      mp.local.y = py[k];
      mp.local.z = pz[k];
      correspondences.push_back(mp);
    }
    if (has_corr) {
      ++with_corr;
      sum_sq += min_dist;
    }
  }
  extra_results.correspondencesRatio =
      with_corr / mrpt::d2f(n / params.decimation_other_map_points);
  extra_results.sumSqrDist = sum_sq;
}

}  // namespace activeslam::slam
