// Scan insertion into an MRPT occupancy grid that grows the grid to the scan and no further.
// Internal to the slam module (it speaks MRPT types); tests/slam/grid_insertion_test.cpp holds it
// to MRPT's own insertion.
#pragma once

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose3D.h>

namespace activeslam::slam {

// Inserts `scan`, taken at robot pose `X_FR`, into `grid` cell for cell as
// COccupancyGridMap2D::insertObservation does with simple rays (no widening, decimation 1,
// invalid ranges skipped), rays cut at `max_distance_m`. MRPT's insertion first grows a grid
// whose edge comes within 15 cells of a ray's end, by 4 m or more on that side; this one grows
// it only to the rays' ends and the sensor plus `margin_cells`. A scan that would make the grid
// wider or taller than `max_side_m` is not inserted (returns false; the grid is unchanged).
bool insert_scan_tight(mrpt::maps::COccupancyGridMap2D& grid,
                       const mrpt::obs::CObservation2DRangeScan& scan,
                       const mrpt::poses::CPose3D& X_FR, float max_distance_m, int margin_cells,
                       double max_side_m);

}  // namespace activeslam::slam
