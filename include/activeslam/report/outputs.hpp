#pragma once
// Files a run leaves behind.

#include <cstdint>
#include <string>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/sim/world_spec.hpp"
#include "activeslam/slam/occupancy_grid.hpp"

namespace activeslam::report {

/// TUM trajectory format (timestamp_s x y z qx qy qz qw), as read by evo.
/// Throws std::runtime_error naming the file when it cannot be written.
void write_tum(const std::string& path, const std::vector<std::int64_t>& utime,
               const std::vector<Pose2>& poses);

/// Writes a map in ROS map_server format: <stem>.pgm (0 occupied, 254 free, 205 unknown,
/// top row = largest y), <stem>.yaml (image, resolution, origin, occupied_thresh,
/// free_thresh, negate) and <stem>.png. Throws std::runtime_error naming the file.
void write_map(const std::string& dir, const slam::OccupancyGrid& grid,
               const std::string& stem = "map");

/// The paper's Figs. 15c-17c: the SLAM map (when there is one), the world's obstacles
/// (outlines), each person's route (dashed), the ground-truth path (red), the SLAM estimate
/// (blue), the start (green disc) and the goal (green ring of its tolerance).
/// Throws std::runtime_error naming the file.
void write_trajectory_png(const std::string& path, const sim::WorldSpec& world,
                          const slam::OccupancyGrid* map, const std::vector<Pose2>& X_WR_true,
                          const std::vector<Pose2>& X_WR_est);

/// The paper's Figs. 11-13: the chosen action (1-10, the paper's numbering) at each step,
/// coloured by the mode that chose it, with the action table as the legend: one row per
/// entry of `action_labels` (e.g. "0.0 m/s, +pi/4"), the paper's ten when it is empty.
void write_actions_png(const std::string& path, const std::vector<int>& actions,
                       const std::vector<std::string>& modes, double dt_s,
                       const std::vector<std::string>& action_labels = {});

/// Explore mode: coverage of the reachable free area (blue) and the map's precision (red)
/// against time, 0..1 on one axis, with the coverage target dashed (none when 0).
/// Throws std::runtime_error naming the file.
void write_coverage_png(const std::string& path, const std::vector<double>& t_s,
                        const std::vector<double>& coverage, const std::vector<double>& precision,
                        double target = 0.0);

/// One camera frame as camera mode saw it: the RGB, its true depth and the depth the network
/// predicted (both coloured over 0..depth_max_m), side by side, like the paper's Figs. 8 and 10.
struct CameraSnapshot {
  int step = 0;
  int width_px = 0, height_px = 0;
  std::vector<std::uint8_t> rgb;
  std::vector<float> true_depth_m, predicted_depth_m;
};
/// Rows of [RGB | true depth | predicted depth], each row labelled with its step.
/// Throws std::runtime_error naming the file.
void write_camera_png(const std::string& path, const std::vector<CameraSnapshot>& frames,
                      double depth_max_m = 6.0);

}  // namespace activeslam::report
