#include "activeslam/slam/rbpf_slam.hpp"

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CMultiMetricMap.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose3DPDFParticles.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/slam/CMetricMapBuilderRBPF.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>

#include "../common/yaml_reader.hpp"
#include "grid_insertion.hpp"
#include "grid_matching.hpp"
#include "rbpf_builder.hpp"
#include "resampling.hpp"
#include "activeslam/slam/scan_noise.hpp"

namespace activeslam::slam {

using mrpt::maps::COccupancyGridMap2D;
using mrpt::obs::CObservation2DRangeScan;
using mrpt::poses::CPose2D;
using mrpt::poses::CPose3D;

namespace {

// MRPT places scan beams two ways: COccupancyGridMap2D::insertObservation spaces them
// aperture/N from phi - aperture/2, while the points that weight particles and drive the
// scan matching (CSinCosLookUpTableFor2DScans) are spaced aperture/(N-1). No aperture makes
// both right, and the mismatch is a ~0.5 degree yaw bias per update that rotates the map.
// So the filter gets a scan laid out for scoring, and the grids get the same ranges laid out
// for insertion, inserted by us (the filter's own insertion is disabled).
enum class Layout { kScoring, kInsertion };

// A grid grows to its scans' ray ends plus this many cells (insert_scan_tight).
constexpr int kGrowCells = 1;

CObservation2DRangeScan::Ptr to_mrpt(const sensors::LaserScan& s, const Pose2& X_RL,
                                     Layout layout, double range_max_m) {
  auto o = CObservation2DRangeScan::Create();
  const auto n = static_cast<int>(s.ranges_m.size());
  const double inc = s.angle_increment_rad;
  o->resizeScan(n);
  o->rightToLeft = inc > 0;
  const double step = std::fabs(inc);
  const double first = s.angle_min_rad;
  double centre;
  if (layout == Layout::kScoring) {
    o->aperture = static_cast<float>(step * (n - 1));
    centre = first + inc * (n - 1) / 2.0;
  } else {
    o->aperture = static_cast<float>(step * n);
    centre = first + inc * n / 2.0;
  }
  o->maxRange = static_cast<float>(range_max_m);
  o->stdError = 0.01f;
  o->sensorPose = CPose3D(X_RL.x, X_RL.y, 0.0, X_RL.yaw + centre, 0.0, 0.0);
  o->sensorLabel = "LASER";
  for (int i = 0; i < n; ++i) {
    // MRPT walks the beams in its own order: right to left from -aperture/2.
    const int k = o->rightToLeft ? i : n - 1 - i;
    const float r = s.ranges_m[static_cast<size_t>(k)];
    const bool valid = std::isfinite(r) && r >= s.range_min_m && r <= s.range_max_m;
    o->setScanRange(static_cast<size_t>(i), valid ? r : 0.0f);
    o->setScanRangeValidity(static_cast<size_t>(i), valid);
  }
  return o;
}

mrpt::bayes::CParticleFilter::TParticleFilterAlgorithm algorithm_of(FilterAlgorithm a) {
  using PF = mrpt::bayes::CParticleFilter;
  switch (a) {
    case FilterAlgorithm::kOptimal: return PF::pfOptimalProposal;
    case FilterAlgorithm::kStandard: return PF::pfStandardProposal;
    case FilterAlgorithm::kAuxiliary: return PF::pfAuxiliaryPFOptimal;
  }
  throw std::invalid_argument("a particle filter algorithm without a name");
}

mrpt::bayes::CParticleFilter::TParticleResamplingAlgorithm resampling_of(Resampling a) {
  using PF = mrpt::bayes::CParticleFilter;
  switch (a) {
    case Resampling::kMultinomial: return PF::prMultinomial;
    case Resampling::kResidual: return PF::prResidual;
    case Resampling::kStratified: return PF::prStratified;
    case Resampling::kSystematic: return PF::prSystematic;
  }
  throw std::invalid_argument("a resampling method without a name");
}

Pose2 to_pose2(const mrpt::math::TPose3D& p) { return {p.x, p.y, wrap_angle(p.yaw)}; }

// The auxiliary filter resamples inside its own proposal, by PF_options.BETA; after the optimal
// and the standard proposal RbpfSlam resamples (resampling.hpp) and MRPT must not.
bool resamples_in_proposal(mrpt::bayes::CParticleFilter::TParticleFilterAlgorithm a) {
  return a == mrpt::bayes::CParticleFilter::pfAuxiliaryPFOptimal;
}

}  // namespace

RbpfParams parse_rbpf_params(const std::string& yaml_text, const std::string& source,
                             const RbpfParams& base) {
  const YAML::Node root = common::parse_yaml(yaml_text, source);
  RbpfParams p = base;
  if (!root || root.IsNull()) return p;  // an empty file: all defaults
  common::MapReader r(root, "", source);
  r.expect_keys({"particles", "algorithm", "resampling", "resample_ess", "resolution_m",
                 "localize_lin_m", "localize_ang_rad", "insert_lin_m", "insert_ang_rad",
                 "lf_std_hit_m", "lf_max_corr_m", "lf_decimation", "lf_z_hit", "lf_z_random",
                 "max_occupancy_certainty", "max_insert_distance_m", "motion_xy_per_m",
                 "motion_phi_per_m_rad", "motion_phi_per_rad", "motion_min_xy_m",
                 "motion_min_phi_rad", "min_valid_fraction", "max_step_translation_m",
                 "max_step_rotation_rad", "icp_max_iterations", "icp_threshold_dist_m",
                 "icp_threshold_ang_rad", "icp_smallest_threshold_dist_m", "icp_decimation",
                 "icp_skip_covariance", "icp_refine_iterations", "proposal", "noise_from_scans", "gate_sigmas", "gate_min_xy_m",
                 "gate_min_phi_rad", "max_map_side_m", "fit_distance_m", "divergence_fit",
                 "divergence_updates"});
  p.particles = r.integer("particles", p.particles, 1, 10000);
  // An enum read by its table of names; an unknown name is refused with the choices.
  const auto read_enum = [&r](const char* key, auto value, const auto& names) {
    const std::string name = r.string(key, common::enum_name(names, value));
    try {
      return common::parse_enum(names, name, key);
    } catch (const std::invalid_argument&) {
      r.fail(r.field(key), "expected " + common::enum_choices(names), r.get(key));
    }
    return value;
  };
  p.algorithm = read_enum("algorithm", p.algorithm, kFilterAlgorithmNames);
  p.resampling = read_enum("resampling", p.resampling, kResamplingNames);
  p.resample_ess = r.positive("resample_ess", p.resample_ess);
  p.resolution_m = r.positive("resolution_m", p.resolution_m);
  p.localize_lin_m = r.positive("localize_lin_m", p.localize_lin_m);
  p.localize_ang_rad = r.positive("localize_ang_rad", p.localize_ang_rad);
  p.insert_lin_m = r.positive("insert_lin_m", p.insert_lin_m);
  p.insert_ang_rad = r.positive("insert_ang_rad", p.insert_ang_rad);
  p.lf_std_hit_m = r.positive("lf_std_hit_m", p.lf_std_hit_m);
  p.lf_max_corr_m = r.positive("lf_max_corr_m", p.lf_max_corr_m);
  p.lf_decimation = r.integer("lf_decimation", p.lf_decimation, 1, 1000);
  p.lf_z_hit = r.positive("lf_z_hit", p.lf_z_hit);
  p.lf_z_random = r.non_negative("lf_z_random", p.lf_z_random);
  p.max_occupancy_certainty = r.positive("max_occupancy_certainty", p.max_occupancy_certainty);
  p.max_insert_distance_m = r.positive("max_insert_distance_m", p.max_insert_distance_m);
  p.motion_xy_per_m = r.non_negative("motion_xy_per_m", p.motion_xy_per_m);
  p.motion_phi_per_m_rad = r.non_negative("motion_phi_per_m_rad", p.motion_phi_per_m_rad);
  p.motion_phi_per_rad = r.non_negative("motion_phi_per_rad", p.motion_phi_per_rad);
  p.motion_min_xy_m = r.non_negative("motion_min_xy_m", p.motion_min_xy_m);
  p.motion_min_phi_rad = r.non_negative("motion_min_phi_rad", p.motion_min_phi_rad);
  p.min_valid_fraction = r.non_negative("min_valid_fraction", p.min_valid_fraction);
  p.max_step_translation_m = r.positive("max_step_translation_m", p.max_step_translation_m);
  p.max_step_rotation_rad = r.positive("max_step_rotation_rad", p.max_step_rotation_rad);
  p.icp_max_iterations = r.integer("icp_max_iterations", p.icp_max_iterations, 1, 1000);
  p.icp_threshold_dist_m = r.positive("icp_threshold_dist_m", p.icp_threshold_dist_m);
  p.icp_threshold_ang_rad = r.non_negative("icp_threshold_ang_rad", p.icp_threshold_ang_rad);
  p.icp_smallest_threshold_dist_m =
      r.positive("icp_smallest_threshold_dist_m", p.icp_smallest_threshold_dist_m);
  p.icp_decimation = r.integer("icp_decimation", p.icp_decimation, 1, 1000);
  p.icp_skip_covariance = r.boolean("icp_skip_covariance", p.icp_skip_covariance);
  p.icp_refine_iterations = r.integer("icp_refine_iterations", p.icp_refine_iterations, 0, 1000);
  p.proposal = read_enum("proposal", p.proposal, kProposalNames);
  p.noise_from_scans = r.boolean("noise_from_scans", p.noise_from_scans);
  p.gate_sigmas = r.non_negative("gate_sigmas", p.gate_sigmas);
  p.gate_min_xy_m = r.non_negative("gate_min_xy_m", p.gate_min_xy_m);
  p.gate_min_phi_rad = r.non_negative("gate_min_phi_rad", p.gate_min_phi_rad);
  p.max_map_side_m = r.positive("max_map_side_m", p.max_map_side_m);
  p.fit_distance_m = r.positive("fit_distance_m", p.fit_distance_m);
  p.divergence_fit = r.non_negative("divergence_fit", p.divergence_fit);
  p.divergence_updates = r.integer("divergence_updates", p.divergence_updates, 1, 1000000);
  if (p.divergence_fit > 1.0)
    r.fail(r.field("divergence_fit"), "must be <= 1", r.get("divergence_fit"));
  if (p.resample_ess > 1.0) r.fail(r.field("resample_ess"), "must be <= 1", r.get("resample_ess"));
  if (p.min_valid_fraction > 1.0)
    r.fail(r.field("min_valid_fraction"), "must be <= 1", r.get("min_valid_fraction"));
  if (p.max_occupancy_certainty >= 1.0 || p.max_occupancy_certainty <= 0.5)
    r.fail(r.field("max_occupancy_certainty"), "must be in (0.5, 1)",
           r.get("max_occupancy_certainty"));
  return p;
}

RbpfParams load_rbpf_params(const std::string& path, const RbpfParams& base) {
  return parse_rbpf_params(common::read_text_file(path, "SLAM settings file"), path, base);
}

struct RbpfSlam::Impl {
  RbpfParams p;                    // the settings in use (noise_from_scans may raise some)
  std::uint64_t seed;
  std::unique_ptr<RbpfBuilder> builder;
  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions motion;
  bool initialized = false;
  Pose2 X_FR0;                     // the start, in the filter's frame
  std::optional<Pose2> last_odom;  // the odometry reading of the previous step
  Pose2 acc;                       // odometry as the filter saw it (jumps removed)
  Pose2 pending;                   // motion of steps whose scans were not used, not yet filtered
  Vec2 shift;                      // the filter's frame = the map frame shifted by this
  Pose2 to_map(const Pose2& X_FR) const { return {X_FR.x - shift.x, X_FR.y - shift.y, X_FR.yaw}; }
  int beams = -1;
  std::int64_t t0_utime = 0;
  // Bookkeeping for the most likely trajectory: per step, the accumulated odometry; per
  // entry of the particles' paths, the step it belongs to.
  std::vector<std::int64_t> step_utime;
  std::vector<Pose2> step_acc;
  std::vector<size_t> path_step;   // path entry j was made at step path_step[j]

  mrpt::maps::COccupancyGridMap2D::Ptr grid_of(size_t i) {
    return builder->mapPDF.m_particles[i].d->mapTillNow.mapByClass<COccupancyGridMap2D>();
  }
  size_t most_likely() const {
    const auto& pdf = builder->mapPDF;
    size_t best = 0;
    for (size_t i = 1; i < pdf.particlesCount(); ++i)
      if (pdf.getW(i) > pdf.getW(best)) best = i;
    return best;
  }
  void build_filter();
  // After a filter update, resampling where MRPT's filter would resample (resampling.hpp).
  void resample();
  // noise_from_scans: the running median of the scans' noise, and the settings it implies.
  std::vector<double> noise_samples;
  void apply_noise(double scan_sigma, const RbpfParams& base, Stats& stats);
  // The scan's proposal replaces MRPT's in the optimal proposal only.
  bool draws_from_scan() const { return p.proposal == Proposal::kScan && p.algorithm == FilterAlgorithm::kOptimal; }
  void set_proposal() {
    RbpfBuilder::Proposal q;
    q.from_scan = draws_from_scan();
    q.sigma_m = p.lf_std_hit_m;
    q.decimation = p.lf_decimation;
    builder->set_proposal(q);
  }
  // The motion gate: a particle whose scan match took it farther from its odometry
  // prediction than the motion model allows keeps the prediction. Returns how many did.
  std::uint64_t gate(const Pose2& motion);
  // The fitting share of the beams of `obs` seen from `X_FR` in grid `g` (NaN: too few
  // beams end in known space).
  double fit(const COccupancyGridMap2D& g, const CObservation2DRangeScan& obs,
             const CPose2D& X_FR) const;
};

void RbpfSlam::Impl::build_filter() {
  mrpt::slam::CMetricMapBuilderRBPF::TConstructionOptions o;
  o.insertionLinDistance = static_cast<float>(p.insert_lin_m);
  o.insertionAngDistance = static_cast<float>(p.insert_ang_rad);
  o.localizeLinDistance = static_cast<float>(p.localize_lin_m);
  o.localizeAngDistance = static_cast<float>(p.localize_ang_rad);
  o.PF_options.PF_algorithm = algorithm_of(p.algorithm);
  o.PF_options.resamplingMethod = resampling_of(p.resampling);
  o.PF_options.sampleSize = static_cast<unsigned>(p.particles);  // MRPT's default: 1
  o.PF_options.adaptiveSampleSize = false;
  // Outside the auxiliary filter, resample() resamples, not MRPT: MRPT copies a particle's map
  // by serialising it and reading it back into a default 40 x 40 m grid, a sixth of an update's
  // time (perf, BM_SlamUpdate/30). An ESS below 0 never happens.
  o.PF_options.BETA = resamples_in_proposal(o.PF_options.PF_algorithm) ? p.resample_ess : 0.0;
  o.verbosity_level = mrpt::system::LVL_ERROR;

  COccupancyGridMap2D::TMapDefinition g;
  g.resolution = static_cast<float>(p.resolution_m);
  // A grid starts as the square metre round the start; the scans grow it (insert_scan_tight).
  g.min_x = static_cast<float>(X_FR0.x - 0.5);
  g.max_x = static_cast<float>(X_FR0.x + 0.5);
  g.min_y = static_cast<float>(X_FR0.y - 0.5);
  g.max_y = static_cast<float>(X_FR0.y + 0.5);
  g.genericMapParams.enableObservationInsertion = false;  // we insert (see Layout)
  g.insertionOpts.maxOccupancyUpdateCertainty = static_cast<float>(p.max_occupancy_certainty);
  g.insertionOpts.considerInvalidRangesAsFreeSpace = false;
  g.likelihoodOpts.likelihoodMethod = COccupancyGridMap2D::lmLikelihoodField_Thrun;
  g.likelihoodOpts.LF_stdHit = static_cast<float>(p.lf_std_hit_m);
  g.likelihoodOpts.LF_maxCorrsDistance = static_cast<float>(p.lf_max_corr_m);
  g.likelihoodOpts.LF_decimation = static_cast<uint32_t>(p.lf_decimation);
  g.likelihoodOpts.LF_zHit = static_cast<float>(p.lf_z_hit);
  g.likelihoodOpts.LF_zRandom = static_cast<float>(p.lf_z_random);
  g.likelihoodOpts.LF_maxRange = static_cast<float>(p.max_insert_distance_m);
  // The cache is a grid-sized array that is refilled after every insertion, in every
  // particle: refilling it cost more (memset: 45% of all instructions) than it saved.
  g.likelihoodOpts.enableLikelihoodCache = false;
  o.mapsInitializers.push_back(g);
  o.predictionOptions.pfOptimalProposal_mapSelection = 0;  // scan matching against the grid
  auto& icp = o.predictionOptions.icp_params;
  icp.maxIterations = static_cast<unsigned>(p.icp_max_iterations);
  icp.thresholdDist = p.icp_threshold_dist_m;
  icp.thresholdAng = p.icp_threshold_ang_rad;
  icp.smallestThresholdDist = p.icp_smallest_threshold_dist_m;
  icp.corresponding_points_decimation = static_cast<uint32_t>(p.icp_decimation);
  // The scan's proposal does not read ICP's covariance: no need to work it out.
  icp.skip_cov_calculation = p.icp_skip_covariance || draws_from_scan();

  motion.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
  motion.gaussianModel.a1 = p.motion_xy_per_m;
  motion.gaussianModel.a3 = p.motion_phi_per_m_rad;
  motion.gaussianModel.a4 = p.motion_phi_per_rad;
  motion.gaussianModel.minStdXY = p.motion_min_xy_m;
  motion.gaussianModel.minStdPHI = p.motion_min_phi_rad;

  // MRPT draws from one global generator: seed it from the run's seed.
  mrpt::random::getRandomGenerator().randomize(static_cast<uint32_t>(mix_seed(seed, 5)));
  builder = std::make_unique<RbpfBuilder>(o);
  // Refined on the points ICP pairs (every icp_decimation-th): over 50 episodes of
  // floor_plan_20x15 the mean ATE is 7.2 cm unrefined, 5.7 cm so and 5.3 cm on every point,
  // which makes an update twice as long as this (BM_SlamUpdate/30).
  builder->set_refinement({p.icp_refine_iterations, p.resolution_m, 2.0 * kPi / 180, p.icp_decimation});
  set_proposal();
  // MRPT's particle filter logs every fallback to odometry on the console; keep it quiet.
  builder->mapPDF.setVerbosityLevel(mrpt::system::LVL_ERROR);
  mrpt::poses::CPosePDFGaussian x0(CPose2D(X_FR0.x, X_FR0.y, X_FR0.yaw));
  builder->initialize(mrpt::maps::CSimpleMap(), &x0);  // else it starts at the origin
  // Clearing the maps resets every grid to [-10, 10] m whatever the definition said; lay
  // them out again, as grids whose scan matching is the fast one (grid_matching.hpp).
  for (size_t i = 0; i < builder->mapPDF.particlesCount(); ++i) {
    auto grid = grid_of(i);
    grid->setSize(g.min_x, g.max_x, g.min_y, g.max_y, g.resolution, 0.5f);
    for (auto& map : builder->mapPDF.m_particles[i].d->mapTillNow.maps)
      if (map == grid) map = std::make_shared<MatchingGrid>(*grid);
  }
}

void RbpfSlam::Impl::apply_noise(double scan_sigma, const RbpfParams& base, Stats& stats) {
  noise_samples.push_back(scan_sigma);
  std::vector<double> v = noise_samples;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  const double sigma = *mid;
  stats.range_noise_std_m = sigma;
  p.lf_std_hit_m = std::max(base.lf_std_hit_m, sigma);
  p.lf_max_corr_m = std::max(base.lf_max_corr_m, 4 * sigma);
  p.icp_smallest_threshold_dist_m = std::max(base.icp_smallest_threshold_dist_m, 2 * sigma);
  p.icp_threshold_dist_m = std::max(base.icp_threshold_dist_m, p.icp_smallest_threshold_dist_m);
  auto& icp = builder->mapPDF.options.icp_params;
  icp.smallestThresholdDist = p.icp_smallest_threshold_dist_m;
  icp.thresholdDist = p.icp_threshold_dist_m;
  set_proposal();
  for (size_t i = 0; i < builder->mapPDF.particlesCount(); ++i) {
    auto& lo = grid_of(i)->likelihoodOptions;
    lo.LF_stdHit = static_cast<float>(p.lf_std_hit_m);
    lo.LF_maxCorrsDistance = static_cast<float>(p.lf_max_corr_m);
  }
}

void RbpfSlam::Impl::resample() {
  if (resamples_in_proposal(algorithm_of(p.algorithm))) return;
  if (builder->mapPDF.ESS() < p.resample_ess)
    resample_particles(builder->mapPDF, resampling_of(p.resampling));
}

std::uint64_t RbpfSlam::Impl::gate(const Pose2& motion) {
  if (p.gate_sigmas <= 0.0) return 0;
  const double dist = std::hypot(motion.x, motion.y);
  const double max_xy =
      p.gate_min_xy_m + p.gate_sigmas * (p.motion_min_xy_m + p.motion_xy_per_m * dist);
  const double max_phi =
      p.gate_min_phi_rad + p.gate_sigmas * (p.motion_min_phi_rad + p.motion_phi_per_m_rad * dist +
                                            p.motion_phi_per_rad * std::fabs(motion.yaw));
  std::uint64_t held = 0;
  for (auto& particle : builder->mapPDF.m_particles) {
    auto& path = particle.d->robotPath;
    if (path.size() < 2) continue;
    const Pose2 prev = to_pose2(path[path.size() - 2]);
    const Pose2 predicted = prev * motion;
    const Pose2 matched = to_pose2(path.back());
    const Pose2 d = predicted.inverse() * matched;
    if (std::hypot(d.x, d.y) <= max_xy && std::fabs(wrap_angle(d.yaw)) <= max_phi) continue;
    path.back() = mrpt::math::TPose3D(predicted.x, predicted.y, 0.0, predicted.yaw, 0.0, 0.0);
    ++held;
  }
  return held;
}

double RbpfSlam::Impl::fit(const COccupancyGridMap2D& g, const CObservation2DRangeScan& obs,
                           const CPose2D& X_FR) const {
  const double res = g.getResolution();
  const double reach = std::max({p.fit_distance_m, 2.0 * res, 2.0 * p.lf_std_hit_m});
  const int w = static_cast<int>(std::ceil(reach / res));
  const CPose2D X_FL = X_FR + CPose2D(obs.sensorPose);
  const size_t n = obs.getScanSize();
  const double step = n > 1 ? obs.aperture / (n - 1) : 0.0;
  int fits = 0, misses = 0;
  for (size_t i = 0; i < n; i += static_cast<size_t>(p.lf_decimation)) {
    if (!obs.getScanRangeValidity(i)) continue;
    const double a = -obs.aperture / 2 + step * static_cast<double>(i);
    const double r = obs.getScanRange(i);
    double x, y;
    X_FL.composePoint(r * std::cos(a), r * std::sin(a), x, y);
    const int cx = g.x2idx(x), cy = g.y2idx(y);
    bool known = false, occupied = false;
    for (int dy = -w; dy <= w && !occupied; ++dy)
      for (int dx = -w; dx <= w && !occupied; ++dx) {
        const int ix = cx + dx, iy = cy + dy;
        if (ix < 0 || iy < 0 || ix >= static_cast<int>(g.getSizeX()) ||
            iy >= static_cast<int>(g.getSizeY()))
          continue;
        const float pf = g.getCell(ix, iy);
        if (std::fabs(pf - 0.5f) < 0.05f) continue;
        known = true;
        occupied = pf < 0.4f;
      }
    if (occupied) ++fits;
    else if (known) ++misses;
  }
  if (fits + misses < 20) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(fits) / (fits + misses);
}

RbpfSlam::RbpfSlam(const RbpfParams& params, std::uint64_t seed)
    : impl_(std::make_unique<Impl>()), params_(params) {
  impl_->p = params;
  impl_->seed = seed;
  // Fail early on values the filter would not know (an enum cast from a number).
  (void)algorithm_of(params.algorithm);
  (void)resampling_of(params.resampling);
}

RbpfSlam::~RbpfSlam() = default;

bool RbpfSlam::initialized() const { return impl_->initialized; }

const RbpfParams& RbpfSlam::effective_params() const { return impl_->p; }

void RbpfSlam::initialize(const Pose2& X_MR) {
  auto& I = *impl_;
  I.p = params_;
  // MRPT puts cell borders on multiples of the resolution. A wall at a round coordinate
  // would then lie on a border, every hit on it would be quantised half a cell to one side,
  // and the map - and the poses matched against it - would shift by half a cell. The filter
  // works in a frame shifted by half a cell, which puts such walls on cell centres.
  I.shift = {I.p.resolution_m / 2, I.p.resolution_m / 2};
  I.X_FR0 = {X_MR.x + I.shift.x, X_MR.y + I.shift.y, X_MR.yaw};
  I.build_filter();
  I.noise_samples.clear();
  I.initialized = true;
  I.last_odom.reset();
  I.acc = {};
  I.pending = {};
  I.beams = -1;
  I.step_utime.clear();
  I.step_acc.clear();
  I.path_step.assign(1, 0);  // the initial pose
  stats_ = Stats{};
}

PoseEstimate RbpfSlam::update(const sensors::LaserScan& scan,
                              const sensors::OdometryReading& odom) {
  auto& I = *impl_;
  if (!I.initialized) throw std::logic_error("RbpfSlam::update before initialize()");
  ++stats_.steps;

  // Odometry increment since the last step; an implausible one is a jump, not motion.
  Pose2 delta{};
  if (I.last_odom) delta = I.last_odom->inverse() * odom.X_OR;
  I.last_odom = odom.X_OR;
  if (!std::isfinite(delta.x) || !std::isfinite(delta.y) || !std::isfinite(delta.yaw) ||
      std::hypot(delta.x, delta.y) > I.p.max_step_translation_m ||
      std::fabs(delta.yaw) > I.p.max_step_rotation_rad) {
    ++stats_.odometry_jumps;
    stats_.last_warning = "odometry jumped by (" + std::to_string(delta.x) + ", " +
                          std::to_string(delta.y) + ", " + std::to_string(delta.yaw) +
                          "): ignored";
    delta = {};
  }
  I.acc = I.acc * delta;
  I.step_utime.push_back(odom.utime);
  I.step_acc.push_back(I.acc);

  // Is the scan usable?
  const int n = static_cast<int>(scan.ranges_m.size());
  int valid = 0, valid_sampled = 0, sampled = 0;
  for (int i = 0; i < n; ++i) {
    const float r = scan.ranges_m[static_cast<size_t>(i)];
    const bool ok = std::isfinite(r) && r >= scan.range_min_m && r <= scan.range_max_m;
    valid += ok;
    // The likelihood field reads every lf_decimation-th beam only (from MRPT's first beam);
    // a scan valid elsewhere but not there leaves every particle without a likelihood, and
    // the weights fall apart.
    const int mrpt_index = scan.angle_increment_rad > 0 ? i : n - 1 - i;
    if (mrpt_index % I.p.lf_decimation == 0) {
      ++sampled;
      valid_sampled += ok;
    }
  }
  std::string bad;
  if (n < 2 || !std::isfinite(scan.angle_increment_rad) || scan.angle_increment_rad == 0.0)
    bad = "a scan needs at least 2 beams and a finite, non-zero angle increment";
  else if (I.beams >= 0 && n != I.beams)
    bad = "the scan has " + std::to_string(n) + " beams, earlier scans " + std::to_string(I.beams);
  else if (valid < I.p.min_valid_fraction * n)
    bad = "only " + std::to_string(valid) + " of " + std::to_string(n) + " beams are valid";
  else if (valid_sampled < I.p.min_valid_fraction * sampled)
    bad = "only " + std::to_string(valid_sampled) + " of the " + std::to_string(sampled) +
          " beams the likelihood uses are valid";

  // Two hundred scans pin the median down; the settings stay where they are after that.
  if (bad.empty() && I.p.noise_from_scans && I.noise_samples.size() < 200) {
    const double sigma = estimate_range_noise_std_m(scan);
    if (std::isfinite(sigma)) I.apply_noise(sigma, params_, stats_);
  }

  mrpt::obs::CSensoryFrame sf;
  if (!bad.empty()) {
    ++stats_.rejected_scans;
    stats_.last_warning = "scan at utime " + std::to_string(scan.utime) + " not used: " + bad;
    // Without a usable scan the filter is not run; the motion waits for the next scan.
    I.pending = I.pending * delta;
  } else {
    if (I.beams < 0) I.beams = n;
    sf.insert(to_mrpt(scan, I.p.X_RL, Layout::kScoring, I.p.max_insert_distance_m));
  }

  auto& pdf = I.builder->mapPDF;
  const size_t path_before = pdf.m_particles[0].d->robotPath.size();
  const auto t0 = std::chrono::steady_clock::now();
  if (sf.size() > 0) {
    const Pose2 motion = I.pending * delta;
    I.pending = {};
    mrpt::obs::CActionCollection acts;
    mrpt::obs::CActionRobotMovement2D act;
    act.computeFromOdometry(CPose2D(motion.x, motion.y, motion.yaw), I.motion);
    acts.insert(act);
    I.builder->process(acts, sf);
  }
  const size_t path_after = pdf.m_particles[0].d->robotPath.size();
  if (path_after > path_before) I.resample();
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  bool unfit = false;  // a scan that does not fit the map is not inserted into it
  if (path_after > path_before) {
    ++stats_.filter_updates;
    stats_.last_update_ms = ms;
    stats_.update_ms.push_back(ms);
    I.path_step.resize(path_after, I.step_acc.size() - 1);
    // The filter runs only once the robot has moved far enough: the particles' prediction
    // is the odometry since its previous update.
    const size_t prev = path_after - 2;
    const Pose2 acc_prev = prev == 0 ? Pose2{} : I.step_acc[I.path_step[prev]];
    stats_.gated_particles += I.gate(acc_prev.inverse() * I.acc);
    // Does the scan fit the map it was matched against (before it is inserted)?
    const size_t best = I.most_likely();
    const double f = I.fit(*I.grid_of(best), *sf.getObservationByClass<CObservation2DRangeScan>(),
                           CPose2D(CPose3D(pdf.m_particles[best].d->robotPath.back())));
    stats_.scan_fit.push_back(f);
    unfit = std::isfinite(f) && f < I.p.divergence_fit;
    if (unfit) {
      if (++stats_.bad_fit_streak >= I.p.divergence_updates && !stats_.diverged) {
        stats_.diverged = true;
        ++stats_.divergences;
        if (stats_.first_divergence_utime < 0) stats_.first_divergence_utime = odom.utime;
        stats_.last_warning = "the scans have not fitted the map for " +
                              std::to_string(stats_.bad_fit_streak) + " filter updates";
      }
    } else if (std::isfinite(f)) {  // NaN (too little in known space) changes nothing
      stats_.bad_fit_streak = 0;
      stats_.diverged = false;
    }
  }
  if (unfit && I.builder->m_statsLastIteration.observationsInserted) ++stats_.unfit_scans;
  if (I.builder->m_statsLastIteration.observationsInserted && sf.size() > 0 && !unfit) {
    // Our insertion, with the beams where they really are.
    const auto ins = to_mrpt(scan, I.p.X_RL, Layout::kInsertion, I.p.max_insert_distance_m);
    const auto max_dist = static_cast<float>(I.p.max_insert_distance_m);
    for (size_t i = 0; i < pdf.particlesCount(); ++i) {
      auto grid = I.grid_of(i);
      const CPose3D X_FR(pdf.m_particles[i].d->robotPath.back());
      // A particle gone astray must not make its grid grow without bound.
      if (!insert_scan_tight(*grid, *ins, X_FR, max_dist, kGrowCells, I.p.max_map_side_m))
        ++stats_.grid_limit_skips;
    }
  }

  // The estimate: particle mean, plus the odometry the filter has not used yet.
  const auto est_pdf = I.builder->getCurrentPoseEstimation();
  const auto [cov, mean] = est_pdf->getCovarianceAndMean();
  PoseEstimate e;
  e.utime = odom.utime;
  e.X_MR = I.to_map(Pose2{mean.x(), mean.y(), wrap_angle(mean.yaw())} * I.pending);
  // CPose3D covariance order: x, y, z, yaw, pitch, roll.
  const int idx[3] = {0, 1, 3};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) e.covariance[3 * a + b] = cov(idx[a], idx[b]);
  e.num_particles = static_cast<int>(pdf.particlesCount());
  e.effective_sample_size = pdf.ESS() * pdf.particlesCount();
  return e;
}

std::vector<Pose2> RbpfSlam::particle_poses() const {
  std::vector<Pose2> out;
  if (!impl_->initialized) return out;
  for (const auto& particle : impl_->builder->mapPDF.m_particles)
    out.push_back(impl_->to_map(to_pose2(particle.d->robotPath.back())));
  return out;
}

std::optional<OccupancyGrid> RbpfSlam::map() const {
  auto& I = *impl_;
  if (!I.initialized) return std::nullopt;
  const auto* mm = I.builder->getCurrentlyBuiltMetricMap();
  const auto g = mm->mapByClass<COccupancyGridMap2D>();
  OccupancyGrid out;
  out.resolution_m = g->getResolution();
  out.width = static_cast<int>(g->getSizeX());
  out.height = static_cast<int>(g->getSizeY());
  out.origin_x_m = g->getXMin() - I.shift.x;
  out.origin_y_m = g->getYMin() - I.shift.y;
  out.cells.resize(static_cast<size_t>(out.width) * out.height);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const float pf = g->getCell(x, y);  // probability of being free
      std::int8_t v;
      if (std::fabs(pf - 0.5f) < 0.01f) v = -1;
      else v = static_cast<std::int8_t>(std::lround((1.0f - pf) * 100.0f));
      out.cells[static_cast<size_t>(y) * out.width + x] = v;
    }
  return out;
}

std::vector<std::pair<std::int64_t, Pose2>> RbpfSlam::most_likely_trajectory() const {
  auto& I = *impl_;
  std::vector<std::pair<std::int64_t, Pose2>> out;
  if (!I.initialized || I.step_acc.empty()) return out;
  const auto& path = I.builder->mapPDF.m_particles[I.most_likely()].d->robotPath;
  size_t j = 0;
  for (size_t k = 0; k < I.step_acc.size(); ++k) {
    while (j + 1 < path.size() && j + 1 < I.path_step.size() && I.path_step[j + 1] <= k) ++j;
    const Pose2 anchor = to_pose2(path[j]);
    // path entry 0 is the start, before any step; later entries were made at their step.
    const Pose2 acc_at_anchor = j == 0 ? Pose2{} : I.step_acc[I.path_step[j]];
    out.emplace_back(I.step_utime[k],
                     I.to_map(anchor * (acc_at_anchor.inverse() * I.step_acc[k])));
  }
  return out;
}

}  // namespace activeslam::slam
