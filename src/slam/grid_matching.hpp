// An MRPT occupancy grid whose scan-to-grid correspondences are found by a search that stops
// early. Internal to the slam module (it speaks MRPT types); tests/slam/grid_matching_test.cpp
// holds it to MRPT's own matching.
#pragma once

#include <mrpt/maps/COccupancyGridMap2D.h>

namespace activeslam::slam {

// A COccupancyGridMap2D whose determineMatching2D returns what MRPT 2.5.8's returns, pair for
// pair and bit for bit, when only the closest correspondence is kept (as ICP asks): for each
// point, the occupied cell nearest to it in the (2w+1)^2 window MRPT searches, ties going to
// the cell MRPT's column-by-column scan meets first. MRPT scans the whole window for every
// point; this search goes out ring by ring from the point's cell and stops once no further ring
// can hold a cell as near as the nearest found. ICP's window is 1 m on MRPT's rawlog settings:
// 41 x 41 cells at 5 cm, of which a point a few centimetres from a wall needs a handful.
// Other matching parameters fall through to MRPT's search.
class MatchingGrid : public mrpt::maps::COccupancyGridMap2D {
 public:
  MatchingGrid() = default;
  explicit MatchingGrid(const mrpt::maps::COccupancyGridMap2D& g) : COccupancyGridMap2D(g) {}

  void determineMatching2D(const mrpt::maps::CMetricMap* other_map,
                           const mrpt::poses::CPose2D& other_map_pose,
                           mrpt::tfest::TMatchingPairList& correspondences,
                           const mrpt::maps::TMatchingParams& params,
                           mrpt::maps::TMatchingExtraResults& extra_results) const override;
};

}  // namespace activeslam::slam
