// MRPT's RBPF map builder with the optimal proposal's scan matching against each particle's
// own grid. Internal to the slam module (it speaks MRPT types).
#pragma once

#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/slam/CMetricMapBuilderRBPF.h>

#include "grid_refine.hpp"
#include "proposal.hpp"

namespace activeslam::slam {

// CMetricMapBuilderRBPF whose process() is MRPT 2.5.8's processActionObservation, except for
// the optimal proposal against the grid (pfOptimalProposal, pfOptimalProposal_mapSelection 0):
// there it runs CMultiMetricMapPDF::prediction_and_update_pfOptimalProposal's grid branch,
// whose only difference is that ICP aligns the scan to the particle's grid itself. MRPT aligns
// it to a copy of the particle's maps, made by serialising them and reading them back, once per
// particle and update. The same random draws in the same order: the same particles.
// Two things MRPT's version does are left out because nothing here reads them: the
// "new information" index of the best particle's match, and marking the averaged map stale
// (inserting a scan marks it).
// Two departures from MRPT, each off unless asked for: with set_refinement(iterations > 0),
// each particle's ICP pose is refined on its grid (refine_pose_on_grid) before the sample is
// drawn round it; with set_proposal(from_scan), the sample is drawn from the scan's Gaussian
// times the motion model's (fuse_with_motion) instead of ICP's covariance.
class RbpfBuilder : public mrpt::slam::CMetricMapBuilderRBPF {
 public:
  using CMetricMapBuilderRBPF::CMetricMapBuilderRBPF;
  void process(mrpt::obs::CActionCollection& action, mrpt::obs::CSensoryFrame& observations);
  void set_refinement(const GridRefinement& r) { refinement_ = r; }
  /// The proposal each particle is drawn from: MRPT's (ICP's mean and its finite-difference
  /// covariance), or with from_scan the product of the scan's Gaussian round the match
  /// (scan_information) and the motion model's round the odometry (fuse_with_motion).
  struct Proposal {
    bool from_scan = false;
    double sigma_m = 0.05;   ///< a point's std off its surface (the likelihood field's)
    int decimation = 4;      ///< every n-th point (the likelihood field's)
    double max_gap_m = 0.5;  ///< neighbours farther apart are an edge, not a surface
  };
  void set_proposal(const Proposal& p) { proposal_ = p; }

 private:
  void predict_and_update_optimal_grid(const mrpt::obs::CActionCollection& actions,
                                       const mrpt::obs::CSensoryFrame& sf);
  GridRefinement refinement_{0};
  Proposal proposal_;
};

}  // namespace activeslam::slam
