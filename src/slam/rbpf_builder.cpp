#include "rbpf_builder.hpp"

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/math/CVectorDynamic.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/poses/CPose3DPDFGaussian.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/slam/CICP.h>

#include <cmath>
#include <mutex>
#include <stdexcept>

namespace activeslam::slam {

using mrpt::bayes::CParticleFilter;
using mrpt::maps::COccupancyGridMap2D;
using mrpt::obs::CActionRobotMovement2D;
using mrpt::poses::CPose2D;
using mrpt::poses::CPose3D;

// MRPT's CMetricMapBuilderRBPF::processActionObservation with 2D odometry, the one kind of
// action this filter is given.
void RbpfBuilder::process(mrpt::obs::CActionCollection& action,
                          mrpt::obs::CSensoryFrame& observations) {
  if (m_PF_options.PF_algorithm != CParticleFilter::pfOptimalProposal ||
      mapPDF.options.pfOptimalProposal_mapSelection != 0) {
    processActionObservation(action, observations);
    return;
  }
  std::lock_guard<std::mutex> lock(critZoneChangingMap);
  const auto act2D = action.getActionByClass<CActionRobotMovement2D>();
  if (!act2D) throw std::invalid_argument("RbpfBuilder::process: the action holds no 2D odometry");
  odoIncrementSinceLastMapUpdate += CPose3D(act2D->poseChange->getMeanVal());
  odoIncrementSinceLastLocalization.mean += CPose3D(act2D->poseChange->getMeanVal());

  const bool first = mapPDF.getNumberOfObservationsInSimplemap() == 0;
  bool do_localization =
      first || options.debugForceInsertion ||
      odoIncrementSinceLastLocalization.mean.norm() > localizeLinDistance ||
      std::abs(odoIncrementSinceLastLocalization.mean.yaw()) > localizeAngDistance;
  bool do_map_update = first || options.debugForceInsertion ||
                       odoIncrementSinceLastMapUpdate.norm() > insertionLinDistance ||
                       std::abs(odoIncrementSinceLastMapUpdate.yaw()) > insertionAngDistance;
  for (auto cl = options.alwaysInsertByClass.data.begin();
       !do_map_update && cl != options.alwaysInsertByClass.data.end(); ++cl)
    for (auto& o : observations)
      if (o->GetRuntimeClass() == *cl) {
        do_map_update = true;
        break;
      }
  if (do_map_update) do_localization = true;

  if (do_localization) {
    // One action for all the motion since the last localization.
    mrpt::obs::CActionCollection acts;
    CActionRobotMovement2D moved;
    moved.computeFromOdometry(CPose2D(odoIncrementSinceLastLocalization.mean),
                              act2D->motionModelConfiguration);
    moved.timestamp = act2D->timestamp;
    acts.insert(moved);
    odoIncrementSinceLastLocalization.mean.setFromValues(0, 0, 0, 0, 0, 0);
    odoIncrementSinceLastLocalization.cov.setZero();

    // CParticleFilter::executeOn: predict and update, normalise, resample below BETA.
    predict_and_update_optimal_grid(acts, observations);
    mapPDF.normalizeWeights();
    if (!m_PF_options.adaptiveSampleSize && mapPDF.ESS() < m_PF_options.BETA)
      mapPDF.performResampling(m_PF_options);
  }
  if (do_map_update) {
    odoIncrementSinceLastMapUpdate.setFromValues(0, 0, 0, 0, 0, 0);
    mapPDF.insertObservation(observations);
    m_statsLastIteration.observationsInserted = true;
  } else {
    m_statsLastIteration.observationsInserted = false;
  }
  for (auto& particle : mapPDF.m_particles) particle.d->mapTillNow.auxParticleFilterCleanUp();
}

// CMultiMetricMapPDF::prediction_and_update_pfOptimalProposal, grid branch (MRPT 2.5.8).
void RbpfBuilder::predict_and_update_optimal_grid(const mrpt::obs::CActionCollection& actions,
                                                  const mrpt::obs::CSensoryFrame& sf) {
  const auto& opts = mapPDF.options;
  mrpt::slam::CICP icp(opts.icp_params);
  mrpt::slam::CICP::TReturnInfo icp_info;
  const auto movement = actions.getBestMovementEstimation();
  const CPose3D mean_increment =
      movement ? CPose3D(movement->poseChange->getMeanVal()) : CPose3D();

  // The scan as points, built once for all particles.
  mrpt::maps::CSimplePointsMap local_points;
  local_points.insertionOptions.minDistBetweenLaserPoints = 0.02f;
  local_points.insertionOptions.isPlanarMap = true;
  sf.insertObservationsInto(local_points);
  mrpt::math::CVectorDouble rnd;
  // The scan's information, the same for every particle in its own frame, and the motion
  // model's covariance of the increment, in the frame of the pose it starts from.
  mrpt::math::CMatrixDouble33 scan_info_R, motion_cov_R;
  if (proposal_.from_scan) {
    if (!movement) throw std::logic_error("RbpfBuilder: the proposal from the scan needs odometry");
    scan_info_R = scan_information(local_points, proposal_.decimation, proposal_.sigma_m, proposal_.max_gap_m);
    CPose2D increment;
    movement->poseChange->getCovarianceAndMean(motion_cov_R, increment);
  }
  size_t i = 0;
  for (auto it = mapPDF.m_particles.begin(); it != mapPDF.m_particles.end(); ++it, ++i) {
    const CPose3D last_pose(it->d->robotPath.back());
    const CPose3D initial_estimate = last_pose + mean_increment;
    const auto grid = it->d->mapTillNow.mapByClass<COccupancyGridMap2D>();
    if (!grid) throw std::logic_error("RbpfBuilder: a particle holds no occupancy grid");
    mrpt::poses::CPosePDFGaussian icp_estimate;
    icp_estimate.copyFrom(
        *icp.Align(grid.get(), &local_points, CPose2D(initial_estimate), icp_info));
    icp_estimate.mean = refine_pose_on_grid(*grid, local_points, icp_estimate.mean, refinement_);
    if (proposal_.from_scan) {
      PoseGaussian motion;
      motion.mean = CPose2D(initial_estimate);
      motion.cov = turn_covariance(motion_cov_R, CPose2D(last_pose).phi());
      const PoseGaussian g = fuse_with_motion(icp_estimate.mean, scan_info_R, motion);
      icp_estimate.mean = g.mean;
      icp_estimate.cov = g.cov;
    }
    // As in MRPT, the Gaussian is taken before a poor match would fall back to odometry, so the
    // fallback never reaches the sample (gate() in rbpf_slam.cpp holds such particles).
    mrpt::poses::CPose3DPDFGaussian final_gauss(icp_estimate);
    mrpt::keep_max(final_gauss.cov(0, 0), mrpt::square(0.002));
    mrpt::keep_max(final_gauss.cov(1, 1), mrpt::square(0.002));
    mrpt::keep_max(final_gauss.cov(2, 2), mrpt::square(mrpt::DEG2RAD(0.1)));
    CPose3D final_pose = final_gauss.mean;
    mrpt::random::getRandomGenerator().drawGaussianMultivariate(rnd, final_gauss.cov);
    final_pose.setFromValues(final_pose.x() + rnd[0], final_pose.y() + rnd[1], final_pose.z(),
                             final_pose.yaw() + rnd[2], final_pose.pitch(), final_pose.roll());
    it->d->robotPath.push_back(final_pose.asTPose());
    it->log_w += m_PF_options.powFactor *
                 mapPDF.PF_SLAM_computeObservationLikelihoodForParticle(m_PF_options, i, sf,
                                                                        final_pose);
  }
}

}  // namespace activeslam::slam
