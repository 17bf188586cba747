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

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "../common/yaml_reader.hpp"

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

mrpt::bayes::CParticleFilter::TParticleFilterAlgorithm algorithm_of(const std::string& a) {
  using PF = mrpt::bayes::CParticleFilter;
  if (a == "optimal") return PF::pfOptimalProposal;
  if (a == "standard") return PF::pfStandardProposal;
  if (a == "auxiliary") return PF::pfAuxiliaryPFOptimal;
  throw std::invalid_argument("unknown particle filter algorithm '" + a + "'");
}

mrpt::bayes::CParticleFilter::TParticleResamplingAlgorithm resampling_of(const std::string& a) {
  using PF = mrpt::bayes::CParticleFilter;
  if (a == "multinomial") return PF::prMultinomial;
  if (a == "residual") return PF::prResidual;
  if (a == "stratified") return PF::prStratified;
  if (a == "systematic") return PF::prSystematic;
  throw std::invalid_argument("unknown resampling method '" + a + "'");
}

Pose2 to_pose2(const mrpt::math::TPose3D& p) { return {p.x, p.y, wrap_angle(p.yaw)}; }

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
                 "icp_skip_covariance"});
  p.particles = r.integer("particles", p.particles, 1, 10000);
  p.algorithm = r.string("algorithm", p.algorithm);
  if (p.algorithm != "optimal" && p.algorithm != "standard" && p.algorithm != "auxiliary")
    r.fail(r.field("algorithm"), "expected optimal, standard or auxiliary", r.get("algorithm"));
  p.resampling = r.string("resampling", p.resampling);
  if (p.resampling != "multinomial" && p.resampling != "residual" &&
      p.resampling != "stratified" && p.resampling != "systematic")
    r.fail(r.field("resampling"), "expected multinomial, residual, stratified or systematic",
           r.get("resampling"));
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
  if (p.resample_ess > 1.0) r.fail(r.field("resample_ess"), "must be <= 1", r.get("resample_ess"));
  if (p.min_valid_fraction > 1.0)
    r.fail(r.field("min_valid_fraction"), "must be <= 1", r.get("min_valid_fraction"));
  if (p.max_occupancy_certainty >= 1.0 || p.max_occupancy_certainty <= 0.5)
    r.fail(r.field("max_occupancy_certainty"), "must be in (0.5, 1)",
           r.get("max_occupancy_certainty"));
  return p;
}

RbpfParams load_rbpf_params(const std::string& path, const RbpfParams& base) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", "cannot open the SLAM settings file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_rbpf_params(ss.str(), path, base);
}

struct RbpfSlam::Impl {
  RbpfParams p;
  std::uint64_t seed;
  std::unique_ptr<mrpt::slam::CMetricMapBuilderRBPF> builder;
  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions motion;
  bool initialized = false;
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
};

RbpfSlam::RbpfSlam(const RbpfParams& params, std::uint64_t seed)
    : impl_(std::make_unique<Impl>()), params_(params) {
  impl_->p = params;
  impl_->seed = seed;
  // Fail early on names the filter would not know.
  (void)algorithm_of(params.algorithm);
  (void)resampling_of(params.resampling);
}

RbpfSlam::~RbpfSlam() = default;

bool RbpfSlam::initialized() const { return impl_->initialized; }

void RbpfSlam::initialize(const Pose2& X_MR) {
  auto& I = *impl_;
  const RbpfParams& p = I.p;
  mrpt::slam::CMetricMapBuilderRBPF::TConstructionOptions o;
  o.insertionLinDistance = static_cast<float>(p.insert_lin_m);
  o.insertionAngDistance = static_cast<float>(p.insert_ang_rad);
  o.localizeLinDistance = static_cast<float>(p.localize_lin_m);
  o.localizeAngDistance = static_cast<float>(p.localize_ang_rad);
  o.PF_options.PF_algorithm = algorithm_of(p.algorithm);
  o.PF_options.resamplingMethod = resampling_of(p.resampling);
  o.PF_options.sampleSize = static_cast<unsigned>(p.particles);  // MRPT's default: 1
  o.PF_options.adaptiveSampleSize = false;
  o.PF_options.BETA = p.resample_ess;
  o.verbosity_level = mrpt::system::LVL_ERROR;

  COccupancyGridMap2D::TMapDefinition g;
  g.resolution = static_cast<float>(p.resolution_m);
  // MRPT puts cell borders on multiples of the resolution. A wall at a round coordinate
  // would then lie on a border, every hit on it would be quantised half a cell to one side,
  // and the map - and the poses matched against it - would shift by half a cell. The filter
  // works in a frame shifted by half a cell, which puts such walls on cell centres.
  I.shift = {p.resolution_m / 2, p.resolution_m / 2};
  const Pose2 X_FR{X_MR.x + I.shift.x, X_MR.y + I.shift.y, X_MR.yaw};
  g.min_x = static_cast<float>(X_FR.x - 5.0);
  g.max_x = static_cast<float>(X_FR.x + 5.0);
  g.min_y = static_cast<float>(X_FR.y - 5.0);
  g.max_y = static_cast<float>(X_FR.y + 5.0);
  g.insertionOpts.maxDistanceInsertion = 0.0f;  // the filter's own insertion: off (see above)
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
  icp.skip_cov_calculation = p.icp_skip_covariance;

  I.motion.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
  I.motion.gaussianModel.a1 = p.motion_xy_per_m;
  I.motion.gaussianModel.a3 = p.motion_phi_per_m_rad;
  I.motion.gaussianModel.a4 = p.motion_phi_per_rad;
  I.motion.gaussianModel.minStdXY = p.motion_min_xy_m;
  I.motion.gaussianModel.minStdPHI = p.motion_min_phi_rad;

  // MRPT draws from one global generator: seed it from the run's seed.
  mrpt::random::getRandomGenerator().randomize(static_cast<uint32_t>(mix_seed(I.seed, 5)));
  I.builder = std::make_unique<mrpt::slam::CMetricMapBuilderRBPF>(o);
  // MRPT's particle filter logs every fallback to odometry on the console; keep it quiet.
  I.builder->mapPDF.setVerbosityLevel(mrpt::system::LVL_ERROR);
  mrpt::poses::CPosePDFGaussian x0(CPose2D(X_FR.x, X_FR.y, X_FR.yaw));
  I.builder->initialize(mrpt::maps::CSimpleMap(), &x0);  // else it starts at the origin
  // Clearing the maps resets every grid to [-10, 10] m whatever the definition said; lay
  // them out again.
  for (size_t i = 0; i < I.builder->mapPDF.particlesCount(); ++i)
    I.grid_of(i)->setSize(g.min_x, g.max_x, g.min_y, g.max_y, g.resolution, 0.5f);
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
    I.builder->processActionObservation(acts, sf);
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const size_t path_after = pdf.m_particles[0].d->robotPath.size();
  if (path_after > path_before) {
    ++stats_.filter_updates;
    stats_.last_update_ms = ms;
    stats_.update_ms.push_back(ms);
    I.path_step.resize(path_after, I.step_acc.size() - 1);
  }
  if (I.builder->m_statsLastIteration.observationsInserted && sf.size() > 0) {
    // Our insertion, with the beams where they really are.
    const auto ins = to_mrpt(scan, I.p.X_RL, Layout::kInsertion, I.p.max_insert_distance_m);
    for (size_t i = 0; i < pdf.particlesCount(); ++i) {
      auto grid = I.grid_of(i);
      const auto& pose = pdf.m_particles[i].d->robotPath.back();
      grid->insertionOptions.maxDistanceInsertion = static_cast<float>(I.p.max_insert_distance_m);
      grid->insertObservation(*ins, CPose3D(pose));
      grid->insertionOptions.maxDistanceInsertion = 0.0f;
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
