#pragma once
// FastSLAM: MRPT 2.5's Rao-Blackwellised particle filter (CMetricMapBuilderRBPF) building an
// occupancy grid online. No MRPT type crosses this header.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "activeslam/common/enum_names.hpp"
#include "activeslam/slam/pose_estimator.hpp"

namespace activeslam::slam {

/// MRPT's particle filter algorithms this filter runs.
enum class FilterAlgorithm {
  kOptimal,    ///< pfOptimalProposal: ICP against each particle's grid
  kStandard,   ///< pfStandardProposal: the motion model alone
  kAuxiliary,  ///< pfAuxiliaryPFOptimal
};
inline constexpr common::EnumNames<FilterAlgorithm, 3> kFilterAlgorithmNames{
    {{FilterAlgorithm::kOptimal, "optimal"},
     {FilterAlgorithm::kStandard, "standard"},
     {FilterAlgorithm::kAuxiliary, "auxiliary"}}};
inline const char* to_string(FilterAlgorithm a) { return common::enum_name(kFilterAlgorithmNames, a); }

/// The Gaussian the optimal proposal draws each particle from.
enum class Proposal {
  kScan,  ///< the scan's own geometry round the match, times the motion model round the odometry
  kIcp,   ///< MRPT's: ICP's pose and its finite-difference covariance
};
inline constexpr common::EnumNames<Proposal, 2> kProposalNames{
    {{Proposal::kScan, "scan"}, {Proposal::kIcp, "icp"}}};
inline const char* to_string(Proposal p) { return common::enum_name(kProposalNames, p); }

enum class Resampling { kMultinomial, kResidual, kStratified, kSystematic };
inline constexpr common::EnumNames<Resampling, 4> kResamplingNames{
    {{Resampling::kMultinomial, "multinomial"},
     {Resampling::kResidual, "residual"},
     {Resampling::kStratified, "stratified"},
     {Resampling::kSystematic, "systematic"}}};
inline const char* to_string(Resampling r) { return common::enum_name(kResamplingNames, r); }

/// Settings of the particle filter; the `slam:` YAML file (docs/slam.md documents each).
struct RbpfParams {
  int particles = 30;                        ///< PF_options.sampleSize (MRPT's default is 1)
  FilterAlgorithm algorithm = FilterAlgorithm::kOptimal;  ///< YAML: optimal | standard | auxiliary
  Resampling resampling = Resampling::kSystematic;  ///< YAML: multinomial | residual | stratified | systematic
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
  int icp_decimation = 5;                    ///< correspondences: every n-th point (MRPT: 5)
  bool icp_skip_covariance = false;          ///< MRPT's finite-difference covariance (kIcp only)
  /// Steps refining ICP's pose on the grid's interpolated occupancy, which locates a wall
  /// within a cell where ICP's cell centres do not (0: ICP's pose as it is). A refinement
  /// that moves more than one cell or 2 degrees is refused.
  int icp_refine_iterations = 10;
  /// kScan: each particle is drawn from the product of two Gaussians, the scan's round its
  /// matched pose (each lf_decimation-th point lf_std_hit_m off its surface, as the
  /// likelihood field weighs it) and the motion model's round the odometry's prediction; a
  /// corridor's walls then hold a particle across it and the odometry along it. kIcp:
  /// MRPT's finite-difference covariance of ICP, 2.5-3.5 cm and 0.4-0.8 degrees whatever the scan
  /// sees (floor_plan_20x15).
  Proposal proposal = Proposal::kScan;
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
  // Settings taken from the data.
  /// Raise lf_std_hit_m, lf_max_corr_m and icp_smallest_threshold_dist_m to sigma, 4 sigma
  /// and 2 sigma, where sigma is the median over the scans so far of each scan's measured
  /// range noise (scan_noise.hpp); a lidar as quiet as the defaults assume changes nothing.
  bool noise_from_scans = true;
  // Bounds on what the filter may do.
  /// A particle's scan-matched pose may differ from its odometry prediction by
  /// gate_min + gate_sigmas x the motion model's std; beyond that the match is a jump and
  /// the particle keeps the prediction. 0: no gate.
  double gate_sigmas = 5.0;
  double gate_min_xy_m = 0.5;
  double gate_min_phi_rad = 0.3;
  double max_map_side_m = 400.0;  ///< a grid never grows beyond this (a scan that would make
                                  ///< it is not inserted into that particle's grid)
  // Divergence: the scan does not fit the map it is matched to.
  /// A beam fits when it ends within this of an occupied cell (at least 2 cells, and 2
  /// sigma of the measured noise); beams ending in unknown space do not count.
  double fit_distance_m = 0.1;
  double divergence_fit = 0.8;    ///< fitting share of the beams below which an update is bad
                                  ///< (and its scan is not inserted into the maps)
  int divergence_updates = 10;    ///< this many bad updates in a row: diverged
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
    std::uint64_t gated_particles = 0;  ///< particle moves the motion gate held back
    std::uint64_t grid_limit_skips = 0; ///< insertions skipped to keep a grid within bounds
    std::uint64_t unfit_scans = 0;      ///< scans due for insertion that did not fit the map
    double range_noise_std_m = 0.0;     ///< what noise_from_scans measured (0: nothing)
    std::vector<double> scan_fit;       ///< per filter update: fitting share of the best
                                        ///< particle's beams (NaN: too few in known space)
    int bad_fit_streak = 0;
    bool diverged = false;              ///< the fit has stayed bad; cleared when it is good
    std::uint64_t divergences = 0;      ///< times it became diverged
    std::int64_t first_divergence_utime = -1;
    std::string last_warning;
  };
  /// The particles' current poses (map frame), for tests and diagnostics.
  std::vector<Pose2> particle_poses() const;
  /// The settings in use: params() with what noise_from_scans derived.
  const RbpfParams& effective_params() const;
  const Stats& stats() const { return stats_; }
  const RbpfParams& params() const { return params_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RbpfParams params_;
  Stats stats_;
};

}  // namespace activeslam::slam
