#pragma once
// FastSLAM: MRPT 2.5's Rao-Blackwellised particle filter (CMetricMapBuilderRBPF) building an
// occupancy grid online. No MRPT type crosses this header.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "activeslam/slam/pose_estimator.hpp"

namespace activeslam::slam {

/// Settings of the particle filter; the `slam:` YAML file (docs/slam.md documents each).
struct RbpfParams {
  int particles = 30;                        ///< PF_options.sampleSize (MRPT's default is 1)
  std::string algorithm = "optimal";         ///< optimal | standard | auxiliary
  std::string resampling = "systematic";     ///< multinomial | residual | stratified | systematic
  double resample_ess = 0.5;                 ///< resample when ESS/N falls below this
  double resolution_m = 0.05;                ///< grid cell size
  double localize_lin_m = 0.2;               ///< filter update after this much travel ...
  double localize_ang_rad = 0.17;            ///< ... or this much turning (MRPT stays idle below both)
  double insert_lin_m = 0.3;                 ///< map insertion after this much travel ...
  double insert_ang_rad = 0.35;              ///< ... or this much turning
  // Scan matching (ICP against each particle's grid) of the optimal proposal.
  int icp_max_iterations = 40;
  double icp_threshold_dist_m = 0.3;         ///< initial correspondence distance (MRPT: 0.75)
  double icp_threshold_ang_rad = 0.0026;     ///< its growth with range, rad
  double icp_smallest_threshold_dist_m = 0.1;
  int icp_decimation = 10;                   ///< correspondences: every n-th point (MRPT: 5)
  bool icp_skip_covariance = false;          ///< MRPT's finite-difference covariance
  // Likelihood field (Thrun) for weighting particles.
  double lf_std_hit_m = 0.05;
  double lf_max_corr_m = 0.3;
  int lf_decimation = 4;                     ///< use every n-th beam
  double lf_z_hit = 0.95;
  double lf_z_random = 0.05;
  // Occupancy updates.
  double max_occupancy_certainty = 0.65;
  double max_insert_distance_m = 12.0;
  // Motion model (MRPT Gaussian model) for the odometry between filter updates.
  double motion_xy_per_m = 0.15;             ///< std of x, y per metre travelled, m/m
  double motion_phi_per_m_rad = 0.1;         ///< std of yaw per metre travelled, rad/m
  double motion_phi_per_rad = 0.1;           ///< std of yaw per radian turned, rad/rad
  double motion_min_xy_m = 0.005;
  double motion_min_phi_rad = 0.005;
  // Inputs the filter must not swallow.
  double min_valid_fraction = 0.1;           ///< scans with fewer valid beams are not used
  double max_step_translation_m = 0.5;       ///< a larger odometry step is a jump: ignored
  double max_step_rotation_rad = 1.5;
  /// The laser's mount in base_link. Not read from the YAML file: it is the robot's
  /// (world file, robot config or rawlog), set by whoever builds the filter.
  Pose2 X_RL;
};

/// Reads a slam YAML file strictly (unknown keys are errors); keys it does not set keep
/// their value in `base`. Throws ConfigError.
RbpfParams load_rbpf_params(const std::string& path, const RbpfParams& base = {});
RbpfParams parse_rbpf_params(const std::string& yaml_text, const std::string& source,
                             const RbpfParams& base = {});

class RbpfSlam : public PoseEstimator {
 public:
  /// Seeds MRPT's random generator from `seed` at initialize().
  RbpfSlam(const RbpfParams& params, std::uint64_t seed);
  ~RbpfSlam() override;

  EstimatorKind kind() const override { return EstimatorKind::kRbpf; }
  void initialize(const Pose2& X_MR) override;
  bool initialized() const override;
  /// The weighted mean of the particles, with the odometry since the last filter update
  /// composed in. Scans that are unusable (too few valid beams, a beam count that changed)
  /// and odometry jumps are counted in stats() and do not reach the filter.
  PoseEstimate update(const sensors::LaserScan& scan, const sensors::OdometryReading& odom) override;
  std::optional<OccupancyGrid> map() const override;

  /// The most likely particle's path, one pose per update() call (between filter updates,
  /// its pose composed with the odometry since).
  std::vector<std::pair<std::int64_t, Pose2>> most_likely_trajectory() const;

  struct Stats {
    std::uint64_t steps = 0;
    std::uint64_t filter_updates = 0;
    std::uint64_t rejected_scans = 0;
    std::uint64_t odometry_jumps = 0;
    double last_update_ms = 0.0;     ///< wall time of the last processActionObservation
    std::vector<double> update_ms;   ///< of every call that ran the filter
    std::string last_warning;
  };
  const Stats& stats() const { return stats_; }
  const RbpfParams& params() const { return params_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RbpfParams params_;
  Stats stats_;
};

}  // namespace activeslam::slam
