#pragma once

#include <cstdint>
#include <vector>

namespace activeslam::slam {

/// An occupancy grid with ROS nav_msgs/OccupancyGrid semantics: row-major from the cell at
/// the origin (x along a row), -1 unknown, 0 free ... 100 occupied.
struct OccupancyGrid {
  double resolution_m = 0.05;
  int width = 0;
  int height = 0;
  double origin_x_m = 0.0;  ///< corner of cell (0, 0) in the map frame
  double origin_y_m = 0.0;
  std::vector<std::int8_t> cells;

  std::int8_t at(int ix, int iy) const { return cells[static_cast<size_t>(iy) * width + ix]; }
};

}  // namespace activeslam::slam
