#pragma once
// Files a run leaves behind.

#include <cstdint>
#include <string>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/slam/occupancy_grid.hpp"

namespace activeslam::app {

/// TUM trajectory format (timestamp_s x y z qx qy qz qw), as read by evo.
/// Throws std::runtime_error naming the file when it cannot be written.
void write_tum(const std::string& path, const std::vector<std::int64_t>& utime,
               const std::vector<Pose2>& poses);

/// Writes a map in ROS map_server format: <stem>.pgm (0 occupied, 254 free, 205 unknown,
/// top row = largest y), <stem>.yaml (image, resolution, origin, occupied_thresh,
/// free_thresh, negate) and <stem>.png. Throws std::runtime_error naming the file.
void write_map(const std::string& dir, const slam::OccupancyGrid& grid,
               const std::string& stem = "map");

}  // namespace activeslam::app
