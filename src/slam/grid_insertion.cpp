#include "grid_insertion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include <mrpt/core/round.h>
#include <mrpt/poses/CPose2D.h>

namespace activeslam::slam {

using mrpt::maps::COccupancyGridMap2D;

bool insert_scan_tight(COccupancyGridMap2D& grid, const mrpt::obs::CObservation2DRangeScan& o,
                       const mrpt::poses::CPose3D& X_FR, float max_distance_m, int margin_cells,
                       double max_side_m) {
  using cell_t = COccupancyGridMap2D::cellType;
  const mrpt::poses::CPose3D X_FS3 = X_FR + o.sensorPose;
  const mrpt::poses::CPose2D X_FS(X_FS3);
  // The ray ends, in the same float arithmetic as MRPT 2.5's, so that every ray covers the
  // same cells.
  const size_t n = o.getScanSize();
  const bool bottomwards = X_FS3.getRotationMatrix()(2, 2) < 0;
  const float px = static_cast<float>(X_FS.x()), py = static_cast<float>(X_FS.y());
  float A, dA;
  if (o.rightToLeft ^ bottomwards) {
    A = static_cast<float>(X_FS.phi() - 0.5f * o.aperture);
    dA = o.aperture / static_cast<float>(n);
  } else {
    A = static_cast<float>(X_FS.phi() + 0.5f * o.aperture);
    dA = -o.aperture / static_cast<float>(n);
  }
  std::vector<float> end_x(n), end_y(n);
  float lo_x = px, hi_x = px, lo_y = py, hi_y = py;
  for (size_t i = 0; i < n; ++i, A += dA) {
    if (o.getScanRangeValidity(i)) {
      const float R = std::min(max_distance_m, o.getScanRange(i));
      end_x[i] = px + std::cos(A) * R;
      end_y[i] = py + std::sin(A) * R;
    } else {
      end_x[i] = px;
      end_y[i] = py;
    }
    lo_x = std::min(lo_x, end_x[i]);
    hi_x = std::max(hi_x, end_x[i]);
    lo_y = std::min(lo_y, end_y[i]);
    hi_y = std::max(hi_y, end_y[i]);
  }
  const double res = grid.getResolution();
  const double margin = margin_cells * res;
  // The new edges lie on the grid's own cell lattice. resizeGrid keeps an edge asked for within
  // 5% of a cell off the lattice where it was asked, and so moves every cell by up to that much
  // at each growth.
  // An edge is res * k in float arithmetic, where setSize puts it: a grid that MRPT copies (by
  // serialising it and reading it back with setSize) keeps its edges to the last bit.
  const float res_f = grid.getResolution();
  const auto cell_of = [res_f](float edge) { return mrpt::round(edge / res_f); };
  const auto below = [res, res_f, &cell_of](float edge, double want) {
    if (!(want < edge)) return edge;
    return res_f * static_cast<float>(cell_of(edge) - static_cast<int>(std::ceil((edge - want) / res)));
  };
  const auto above = [res, res_f, &cell_of](float edge, double want) {
    if (!(want > edge)) return edge;
    return res_f * static_cast<float>(cell_of(edge) + static_cast<int>(std::ceil((want - edge) / res)));
  };
  const float x_min = below(grid.getXMin(), lo_x - margin);
  const float x_max = above(grid.getXMax(), hi_x + margin);
  const float y_min = below(grid.getYMin(), lo_y - margin);
  const float y_max = above(grid.getYMax(), hi_y + margin);
  if (x_max - x_min > max_side_m || y_max - y_min > max_side_m) return false;
  grid.resizeGrid(x_min, x_max, y_min, y_max, 0.5f, /*additionalMargin=*/false);

  // MRPT's log-odds of one observation; only valid ranges are inserted (no "no echo" rays).
  const auto& opt = grid.insertionOptions;
  const float certainty = opt.maxOccupancyUpdateCertainty;
  const float free_certainty =
      opt.maxFreenessUpdateCertainty == 0.0f ? certainty : opt.maxFreenessUpdateCertainty;
  const float noecho_certainty =
      opt.maxFreenessInvalidRanges == 0.0f ? certainty : opt.maxFreenessInvalidRanges;
  const cell_t logodd_free = std::max<cell_t>(1, COccupancyGridMap2D::p2l(free_certainty));
  const cell_t logodd_noecho = std::max<cell_t>(1, COccupancyGridMap2D::p2l(noecho_certainty));
  const auto logodd_occupied =
      static_cast<cell_t>(3 * std::max<cell_t>(1, COccupancyGridMap2D::p2l(certainty)));
  const auto thres_occupied =
      static_cast<cell_t>(COccupancyGridMap2D::OCCGRID_CELLTYPE_MIN + logodd_occupied);
  const auto thres_free = static_cast<cell_t>(COccupancyGridMap2D::OCCGRID_CELLTYPE_MAX -
                                              std::max(logodd_noecho, logodd_free));
  cell_t* cells = grid.getRow(0);
  const unsigned size_x = grid.getSizeX(), size_y = grid.getSizeY();
  constexpr int kFracBits = 9;  // MRPT's fixed-point ray tracing
  const int cx0 = grid.x2idx(px), cy0 = grid.y2idx(py);
  for (size_t i = 0; i < n; ++i) {
    if (!o.getScanRangeValidity(i)) continue;
    const int trg_cx = grid.x2idx(end_x[i]), trg_cy = grid.y2idx(end_y[i]);
    const int dcx = trg_cx - cx0, dcy = trg_cy - cy0;
    const int steps = std::max(std::abs(dcx), std::abs(dcy));
    if (steps == 0) continue;
    const float inv = 1.0f / static_cast<float>(steps);
    const int fr_dx = (dcx < 0 ? -1 : 1) * mrpt::round((std::abs(dcx) << kFracBits) * inv);
    const int fr_dy = (dcy < 0 ? -1 : 1) * mrpt::round((std::abs(dcy) << kFracBits) * inv);
    int fr_x = cx0 << kFracBits, fr_y = cy0 << kFracBits;
    int cx = cx0, cy = cy0;
    for (int s = 0; s < steps; ++s) {
      // The fixed-point steps can overshoot the end by a cell, and resizeGrid rounds the edges
      // to whole cells: a ray that reaches the edge stops there (where MRPT's would write
      // outside its grid, which its 15-cell margin keeps from happening).
      if (static_cast<unsigned>(cx) >= size_x || static_cast<unsigned>(cy) >= size_y) break;
      COccupancyGridMap2D::updateCell_fast_free(static_cast<unsigned>(cx), static_cast<unsigned>(cy),
                                                logodd_free, thres_free, cells, size_x);
      fr_x += fr_dx;
      fr_y += fr_dy;
      cx = fr_x >> kFracBits;
      cy = fr_y >> kFracBits;
    }
    if (o.getScanRange(i) < max_distance_m)
      COccupancyGridMap2D::updateCell_fast_occupied(static_cast<unsigned>(trg_cx),
                                                    static_cast<unsigned>(trg_cy), logodd_occupied,
                                                    thres_occupied, cells, size_x);
  }
  return true;
}

}  // namespace activeslam::slam
