#pragma once
// MRPT rawlog datasets, read into the plain structs the SLAM component takes, so that the
// same component runs on real robot data recorded by others.

#include <cstddef>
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

/// The program that read_rawlog_guarded runs: `activeslam_rawlog_probe FILE HEADROOM_BYTES`,
/// which writes its verdict to descriptor kRawlogProbeVerdictFd.
inline constexpr const char* kRawlogProbeProgram = "activeslam_rawlog_probe";
inline constexpr int kRawlogProbeVerdictFd = 3;

/// read_rawlog, first tried in a process of its own, for files from outside: MRPT's
/// deserializers trust the counts and types a file gives, so a corrupt rawlog can make them
/// dereference null or allocate gigabytes. The probe program (`probe_program`; empty: the
/// kRawlogProbeProgram beside this executable) reads with its address space limited to what
/// it had plus `headroom_bytes` (0: 2 GiB or 100 times the file's size, the larger). A probe
/// killed by a signal or out of memory is a ConfigError naming the file; a probe's ConfigError
/// is thrown here as it was. Only a file the probe read is read again here. A missing probe
/// program is a ConfigError naming it.
Rawlog read_rawlog_guarded(const std::string& path, std::size_t headroom_bytes = 0,
                           std::string probe_program = "");

/// The probe's work: reads `path` with the address space limited as above, writes a refusal
/// to `out_fd` (file, field and problem, NUL-separated) and returns the probe's exit status:
/// 0 read, 2 refused (a ConfigError), 3 out of memory, 4 another failure (its message written).
int probe_rawlog(const std::string& path, std::size_t headroom_bytes, int out_fd);

/// Reads a ground-truth file of "timestamp_s x y yaw" lines (MRPT's *.GT.txt; '#' and '%'
/// lines are comments). Throws ConfigError naming the file and line for a missing file, a
/// line of other than four numbers, or a file without poses.
std::vector<std::pair<double, Pose2>> read_ground_truth_txt(const std::string& path);

/// Throws ConfigError naming `gt_path` unless the ground truth covers the log: every scan has a
/// ground-truth pose within max_gap_s of its time (the harness matches them by nearest stamp).
void check_ground_truth_covers(const Rawlog& log, const std::vector<std::pair<double, Pose2>>& gt,
                               const std::string& gt_path, double max_gap_s = 0.5);

/// What write_rawlog puts into each scan beyond its ranges.
struct RawlogWriteParams {
  std::string sensor_label = "LIDAR";  ///< CObservation::sensorLabel
  double range_std_m = 0.01;           ///< CObservation2DRangeScan::stdError: the range noise
};

/// Writes `log` as a gzip actions-observations rawlog through MRPT's own serialization: per
/// step a CActionCollection holding a CActionRobotMovement2D (the odometry increment since the
/// previous step, MRPT's default Gaussian motion model; the identity before the first scan)
/// and a CSensoryFrame holding a CObservation2DRangeScan. Timestamps are log.first_utime +
/// step utime (µs since the Unix epoch, first_utime > 0). The beams are laid out in MRPT's
/// convention (aperture/(N-1) apart, centred on the sensor's x axis): aperture = (N-1)·|Δ|,
/// and sensorPose is the mount log.X_RL turned to the middle beam, so that read_rawlog gives
/// back the same ranges along the same directions in the robot frame. Invalid beams (±inf,
/// NaN) are written as invalid at maxRange = the scan's range_max_m. Throws ConfigError naming
/// the file when it cannot be written.
void write_rawlog(const std::string& path, const Rawlog& log, const RawlogWriteParams& params);

/// Writes MRPT's ground-truth format, "timestamp_s x y yaw" per line, the stamp with all six
/// decimals of its µs (utime: µs since the Unix epoch).
void write_ground_truth_txt(const std::string& path,
                            const std::vector<std::pair<std::int64_t, Pose2>>& poses);

}  // namespace activeslam::slam
