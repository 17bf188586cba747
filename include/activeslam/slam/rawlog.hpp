#pragma once
// MRPT rawlog datasets, read into the plain structs the SLAM component takes, so that the
// same component runs on real robot data recorded by others.

#include <cstdint>
#include <string>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/sensors/lidar.hpp"
#include "activeslam/sensors/odometry.hpp"

namespace activeslam::slam {

struct RawlogStep {
  sensors::LaserScan scan;         ///< in the laser frame, beams as MRPT lays them out
  sensors::OdometryReading odom;   ///< cumulative odometry at the scan's time
};

struct Rawlog {
  std::string path;
  std::string format;              ///< "actions-observations" or "observations-only"
  Pose2 X_RL;                      ///< the laser's mount (from the first scan)
  std::vector<RawlogStep> steps;   ///< one per 2D laser scan, in order
  std::int64_t first_utime = 0;    ///< µs since the epoch of the first scan (step utimes are
                                   ///< relative to it)
};

/// Reads a rawlog (plain or gzip). Throws ConfigError naming the file when it is missing,
/// truncated, holds no 2D laser scans, or is not a rawlog.
Rawlog read_rawlog(const std::string& path);

/// Reads a ground-truth file of "timestamp_s x y yaw" lines (MRPT's *.GT.txt).
/// Throws ConfigError naming the file and line.
std::vector<std::pair<double, Pose2>> read_ground_truth_txt(const std::string& path);

}  // namespace activeslam::slam
