// The tight insertion against MRPT's own: the same cells, in a grid that grows only to the scan.
#include "../../src/slam/grid_insertion.hpp"

#include <gtest/gtest.h>

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <random>

using mrpt::maps::COccupancyGridMap2D;
using mrpt::obs::CObservation2DRangeScan;
using mrpt::poses::CPose3D;

namespace {

constexpr float kMaxDistance_m = 4.0f;

CObservation2DRangeScan random_scan(std::mt19937& rng, bool right_to_left) {
  CObservation2DRangeScan o;
  const int n = 360;
  o.resizeScan(n);
  o.aperture = static_cast<float>(2 * M_PI);
  o.rightToLeft = right_to_left;
  o.maxRange = 6.0f;
  o.sensorPose = CPose3D(0.08, -0.02, 0.0, 0.3, 0.0, 0.0);
  std::uniform_real_distribution<float> range(0.2f, 6.0f);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < n; ++i) {
    const bool valid = u(rng) > 0.1f;
    o.setScanRange(static_cast<size_t>(i), valid ? range(rng) : 0.0f);
    o.setScanRangeValidity(static_cast<size_t>(i), valid);
  }
  return o;
}

COccupancyGridMap2D big_grid() {
  COccupancyGridMap2D g(-20.0f, 20.0f, -20.0f, 20.0f, 0.05f);
  g.insertionOptions.maxOccupancyUpdateCertainty = 0.8f;
  g.insertionOptions.considerInvalidRangesAsFreeSpace = false;
  return g;
}

}  // namespace

// The cells of `tight` that differ from `reference`'s at the same place.
size_t cells_unlike(const COccupancyGridMap2D& tight, const COccupancyGridMap2D& reference) {
  size_t differ = 0;
  for (unsigned y = 0; y < tight.getSizeY(); ++y)
    for (unsigned x = 0; x < tight.getSizeX(); ++x) {
      const int rx = reference.x2idx(tight.idx2x(x)), ry = reference.y2idx(tight.idx2y(y));
      differ += tight.getRawMap()[x + y * tight.getSizeX()] !=
                reference.getRawMap()[static_cast<size_t>(rx) + static_cast<size_t>(ry) * reference.getSizeX()];
    }
  return differ;
}

TEST(GridInsertion, SameCellsAsMrptsInsertion) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-3.0, 3.0), yaw(-M_PI, M_PI);
  COccupancyGridMap2D mrpt_grid = big_grid(), ours = big_grid();
  mrpt_grid.insertionOptions.maxDistanceInsertion = kMaxDistance_m;
  for (int k = 0; k < 40; ++k) {
    const auto scan = random_scan(rng, k % 2 == 0);
    const CPose3D X_FR(xy(rng), xy(rng), 0.0, yaw(rng), 0.0, 0.0);
    mrpt_grid.insertObservation(scan, X_FR);
    activeslam::slam::insert_scan_tight(ours, scan, X_FR, kMaxDistance_m, 1, 400.0);
  }
  ASSERT_EQ(ours.getSizeX(), mrpt_grid.getSizeX());  // the big grid needed no growth
  ASSERT_EQ(ours.getSizeY(), mrpt_grid.getSizeY());
  size_t changed = 0, differ = 0;
  const auto& a = mrpt_grid.getRawMap();
  const auto& b = ours.getRawMap();
  for (size_t i = 0; i < a.size(); ++i) {
    changed += a[i] != 0;
    differ += a[i] != b[i];
  }
  EXPECT_GT(changed, 10000u);
  EXPECT_EQ(differ, 0u);
}

TEST(GridInsertion, GrowsOnlyToTheScan) {
  std::mt19937 rng(11);
  COccupancyGridMap2D reference = big_grid();
  reference.insertionOptions.maxDistanceInsertion = kMaxDistance_m;
  COccupancyGridMap2D tight(-0.5f, 0.5f, -0.5f, 0.5f, 0.05f);
  tight.insertionOptions = reference.insertionOptions;
  COccupancyGridMap2D grown(-0.5f, 0.5f, -0.5f, 0.5f, 0.05f);  // MRPT's insertion, for scale
  grown.insertionOptions = reference.insertionOptions;
  float lo_x = 1e9f, hi_x = -1e9f, lo_y = 1e9f, hi_y = -1e9f;
  for (int k = 0; k < 5; ++k) {
    const auto scan = random_scan(rng, true);
    const CPose3D X_FR(0.3 * k, -0.2 * k, 0.0, 0.4 * k, 0.0, 0.0);
    reference.insertObservation(scan, X_FR);
    grown.insertObservation(scan, X_FR);
    activeslam::slam::insert_scan_tight(tight, scan, X_FR, kMaxDistance_m, 1, 400.0);
  }
  // The reference's touched cells bound what the scans reached.
  for (unsigned y = 0; y < reference.getSizeY(); ++y)
    for (unsigned x = 0; x < reference.getSizeX(); ++x)
      if (reference.getRawMap()[x + y * reference.getSizeX()] != 0) {
        lo_x = std::min(lo_x, reference.idx2x(x));
        hi_x = std::max(hi_x, reference.idx2x(x));
        lo_y = std::min(lo_y, reference.idx2y(y));
        hi_y = std::max(hi_y, reference.idx2y(y));
      }
  const float slack = 3 * 0.05f;  // the margin cell, the cell the end lies in, rounding
  EXPECT_GE(tight.getXMin(), lo_x - slack);
  EXPECT_LE(tight.getXMax(), hi_x + slack);
  EXPECT_GE(tight.getYMin(), lo_y - slack);
  EXPECT_LE(tight.getYMax(), hi_y + slack);
  EXPECT_GT(grown.getArea(), 1.5 * tight.getArea());  // what MRPT's margins cost
  // Every cell the tight grid holds equals the reference's at the same place.
  EXPECT_EQ(cells_unlike(tight, reference), 0u);
}

TEST(GridInsertion, GrowingKeepsEveryCellOnTheLattice) {
  // Forty growths from poses off the lattice: each new edge must lie a whole number of cells
  // from the old ones, so no cell moves (resizeGrid itself would keep an edge up to 5% of a
  // cell off the lattice).
  std::mt19937 rng(5);
  COccupancyGridMap2D reference = big_grid();
  reference.insertionOptions.maxDistanceInsertion = kMaxDistance_m;
  COccupancyGridMap2D tight(-0.5f, 0.5f, -0.5f, 0.5f, 0.05f);
  tight.insertionOptions = reference.insertionOptions;
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  int growths = 0;
  for (int k = 0; k < 40; ++k) {
    const auto scan = random_scan(rng, k % 2 == 0);
    const CPose3D X_FR(0.0123 * k + jitter(rng), 0.0071 * k + jitter(rng), 0.0, 0.37 * k, 0.0, 0.0);
    const float before = tight.getXMin() + tight.getYMin() + tight.getXMax() + tight.getYMax();
    reference.insertObservation(scan, X_FR);
    activeslam::slam::insert_scan_tight(tight, scan, X_FR, kMaxDistance_m, 1, 400.0);
    growths += tight.getXMin() + tight.getYMin() + tight.getXMax() + tight.getYMax() != before;
    for (const float edge : {tight.getXMin(), tight.getXMax(), tight.getYMin(), tight.getYMax()}) {
      const double cells = (edge + 0.5) / 0.05;
      ASSERT_NEAR(cells, std::round(cells), 1e-3) << "scan " << k << ": an edge at " << edge;
    }
    // MRPT copies a particle's grid by serialising it and reading it back with setSize, which
    // puts each edge at resolution * k: the copy must be the grid, to the last bit.
    mrpt::io::CMemoryStream buffer;
    auto archive = mrpt::serialization::archiveFrom(buffer);
    archive << tight;
    buffer.Seek(0);
    COccupancyGridMap2D copy;
    archive >> copy;
    ASSERT_EQ(copy.getXMin(), tight.getXMin()) << "scan " << k;
    ASSERT_EQ(copy.getXMax(), tight.getXMax()) << "scan " << k;
    ASSERT_EQ(copy.getYMin(), tight.getYMin()) << "scan " << k;
    ASSERT_EQ(copy.getYMax(), tight.getYMax()) << "scan " << k;
    ASSERT_EQ(copy.getSizeX(), tight.getSizeX()) << "scan " << k;
  }
  EXPECT_GT(growths, 10);
  EXPECT_EQ(cells_unlike(tight, reference), 0u);
}
