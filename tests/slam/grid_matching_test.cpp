// The slam module's fast scan-to-grid matching and its RBPF builder against MRPT's own: the
// same correspondences, and the same particles after every filter update.
#include "../../src/slam/grid_matching.hpp"
#include "../../src/slam/rbpf_builder.hpp"
#include "room.hpp"

#include <gtest/gtest.h>

#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/random/RandomGenerators.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>

using activeslam::slam::MatchingGrid;
using mrpt::maps::COccupancyGridMap2D;
using mrpt::poses::CPose2D;

namespace {

// Bit-for-bit equality of two floats (NaNs alike).
bool same(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A room with walls, clutter and noise, in an off-lattice grid.
MatchingGrid make_grid(std::mt19937& rng) {
  MatchingGrid g;
  g.setSize(-2.013f, 3.02f, -1.507f, 2.51f, 0.05f, 0.5f);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (unsigned y = 0; y < g.getSizeY(); ++y)
    for (unsigned x = 0; x < g.getSizeX(); ++x) {
      const bool wall = x == 3 || y == 4 || x + 5 == g.getSizeX() || y + 2 == g.getSizeY() ||
                        (x > 30 && x < 34 && y > 20 && y < 60) || u(rng) < 0.03f;
      g.setCell(static_cast<int>(x), static_cast<int>(y), wall ? 0.1f + 0.3f * u(rng) : 0.5f + 0.5f * u(rng));
    }
  return g;
}

mrpt::maps::CSimplePointsMap make_points(std::mt19937& rng, size_t n) {
  mrpt::maps::CSimplePointsMap pts;
  std::uniform_real_distribution<float> u(-3.5f, 3.5f);
  for (size_t i = 0; i < n; ++i) pts.insertPoint(u(rng), u(rng), 0.f);
  // Points on cell centres and on cell edges, where distances tie.
  for (int i = 0; i < 20; ++i) pts.insertPoint(-2.013f + 0.05f * i, -1.507f + 0.025f * i, 0.f);
  return pts;
}

void expect_same_matching(const MatchingGrid& g, const mrpt::maps::CSimplePointsMap& pts,
                          const CPose2D& pose, const mrpt::maps::TMatchingParams& params,
                          const std::string& what) {
  mrpt::tfest::TMatchingPairList fast, slow;
  mrpt::maps::TMatchingExtraResults fast_x, slow_x;
  g.determineMatching2D(&pts, pose, fast, params, fast_x);
  g.COccupancyGridMap2D::determineMatching2D(&pts, pose, slow, params, slow_x);
  ASSERT_EQ(fast.size(), slow.size()) << what;
  for (size_t i = 0; i < fast.size(); ++i) {
    EXPECT_EQ(fast[i].globalIdx, slow[i].globalIdx) << what << ", pair " << i;
    EXPECT_EQ(fast[i].localIdx, slow[i].localIdx) << what << ", pair " << i;
    EXPECT_TRUE(same(fast[i].global.x, slow[i].global.x) && same(fast[i].global.y, slow[i].global.y) &&
                same(fast[i].global.z, slow[i].global.z) && same(fast[i].local.x, slow[i].local.x) &&
                same(fast[i].local.y, slow[i].local.y) && same(fast[i].local.z, slow[i].local.z))
        << what << ", pair " << i;
  }
  EXPECT_TRUE(same(fast_x.sumSqrDist, slow_x.sumSqrDist)) << what;
  EXPECT_TRUE(same(fast_x.correspondencesRatio, slow_x.correspondencesRatio)) << what;
}

TEST(GridMatching, FindsTheSameCorrespondencesAsMrpt) {
  std::mt19937 rng(11);
  const MatchingGrid g = make_grid(rng);
  const auto pts = make_points(rng, 400);
  size_t pairs = 0;
  // 0.075 m is 1.5 cells: MRPT's window rounds half to even.
  for (const float dist : {0.05f, 0.075f, 0.1f, 0.3f, 0.6f, 1.0f})
    for (const float ang : {0.f, 0.05f})
      for (const unsigned dec : {1u, 3u, 10u})
        for (const auto& pose : {CPose2D(0, 0, 0), CPose2D(0.31, -0.27, 0.7), CPose2D(-1.9, 2.2, -2.5)}) {
          mrpt::maps::TMatchingParams p;
          p.maxDistForCorrespondence = dist;
          p.maxAngularDistForCorrespondence = ang;
          p.angularDistPivotPoint = mrpt::math::TPoint3D(pose.x(), pose.y(), 0);
          p.onlyKeepTheClosest = true;
          p.decimation_other_map_points = dec;
          p.offset_other_map_points = dec - 1;
          expect_same_matching(g, pts, pose, p,
                               "distance " + std::to_string(dist) + ", angular " + std::to_string(ang) +
                                   ", decimation " + std::to_string(dec) + ", pose " + pose.asString());
          mrpt::tfest::TMatchingPairList c;
          mrpt::maps::TMatchingExtraResults x;
          g.determineMatching2D(&pts, pose, c, p, x);
          pairs += c.size();
        }
  EXPECT_GT(pairs, 5000u);  // the comparison is not of empty lists
}

TEST(GridMatching, BreaksTiesAsMrptDoes) {
  // Cells of a sixteenth of a metre and points on cell centres and edges: the distances are
  // exact in float, so a point often lies as near to two cells or more.
  MatchingGrid g;
  g.setSize(-2.f, 2.f, -2.f, 2.f, 0.0625f, 0.5f);
  for (unsigned y = 0; y < g.getSizeY(); ++y)
    for (unsigned x = 0; x < g.getSizeX(); ++x)
      g.setCell(static_cast<int>(x), static_cast<int>(y), (x * 7 + y * 3) % 11 < 2 ? 0.2f : 0.8f);
  mrpt::maps::CSimplePointsMap pts;
  for (int i = -60; i <= 60; ++i)
    for (int j = -60; j <= 60; j += 7) pts.insertPoint(0.03125f * i, 0.03125f * j, 0.f);
  for (const float dist : {0.0625f, 0.2f, 0.5f}) {
    mrpt::maps::TMatchingParams p;
    p.maxDistForCorrespondence = dist;
    p.onlyKeepTheClosest = true;
    expect_same_matching(g, pts, CPose2D(0, 0, 0), p, "distance " + std::to_string(dist));
    expect_same_matching(g, pts, CPose2D(0.0625, -0.125, 0), p, "shifted, distance " + std::to_string(dist));
  }
}

TEST(GridMatching, LeavesAllCorrespondencesToMrpt) {
  std::mt19937 rng(3);
  const MatchingGrid g = make_grid(rng);
  const auto pts = make_points(rng, 100);
  mrpt::maps::TMatchingParams p;
  p.maxDistForCorrespondence = 0.2f;
  p.onlyKeepTheClosest = false;
  expect_same_matching(g, pts, CPose2D(0.1, 0.2, 0.3), p, "all correspondences");
}

// A scan of the room (room.hpp), from pose (x, y, yaw), by ray casting.
mrpt::obs::CObservation2DRangeScan::Ptr room_scan(double x, double y, double yaw) {
  auto o = mrpt::obs::CObservation2DRangeScan::Create();
  const int n = 180;
  o->resizeScan(n);
  o->aperture = static_cast<float>(2 * M_PI * (n - 1) / n);
  o->maxRange = 8.f;
  for (int i = 0; i < n; ++i) {
    const double a = yaw - o->aperture / 2 + o->aperture * i / (n - 1);
    const double r = activeslam::test::room_range(x, y, a);
    o->setScanRange(i, static_cast<float>(r + 0.01 * std::sin(7.0 * i)));
    o->setScanRangeValidity(i, true);
  }
  return o;
}

std::unique_ptr<mrpt::slam::CMetricMapBuilderRBPF> make_builder(bool ours, bool fast_grids) {
  mrpt::random::getRandomGenerator().randomize(1);  // the same start for both
  mrpt::slam::CMetricMapBuilderRBPF::TConstructionOptions o;
  o.insertionLinDistance = 0.3f;
  o.localizeLinDistance = 0.1f;
  o.PF_options.PF_algorithm = mrpt::bayes::CParticleFilter::pfOptimalProposal;
  o.PF_options.sampleSize = 8;
  o.PF_options.BETA = 0.5;  // MRPT resamples inside: both filters do
  COccupancyGridMap2D::TMapDefinition g;
  g.resolution = 0.05f;
  g.min_x = -1, g.max_x = 5, g.min_y = -1, g.max_y = 4;
  o.mapsInitializers.push_back(g);
  o.predictionOptions.pfOptimalProposal_mapSelection = 0;
  o.verbosity_level = mrpt::system::LVL_ERROR;
  std::unique_ptr<mrpt::slam::CMetricMapBuilderRBPF> b;
  if (ours) b = std::make_unique<activeslam::slam::RbpfBuilder>(o);
  else b = std::make_unique<mrpt::slam::CMetricMapBuilderRBPF>(o);
  b->mapPDF.setVerbosityLevel(mrpt::system::LVL_ERROR);
  mrpt::poses::CPosePDFGaussian x0(CPose2D(1.0, 1.5, 0.0));
  b->initialize(mrpt::maps::CSimpleMap(), &x0);
  if (fast_grids)
    for (auto& particle : b->mapPDF.m_particles)
      for (auto& map : particle.d->mapTillNow.maps)
        if (auto grid = std::dynamic_pointer_cast<COccupancyGridMap2D>(map))
          map = std::make_shared<MatchingGrid>(*grid);
  return b;
}

class RbpfBuilder : public ::testing::TestWithParam<bool> {};

TEST_P(RbpfBuilder, GivesTheParticlesMrptsBuilderGives) {
  auto mrpt_builder = make_builder(false, false);
  auto ours = make_builder(true, GetParam());
  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions motion;
  motion.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
  size_t compared = 0;
  for (int k = 0; k < 40; ++k) {
    // Both filters draw from MRPT's one generator: run each step from the same state.
    const uint32_t seed = 100 + k;
    const double t = 0.05 * k;
    const double x = 1.0 + 1.8 * std::sin(t), y = 1.5 + 0.8 * std::sin(2 * t), yaw = 0.9 * t;
    mrpt::obs::CActionCollection acts;
    mrpt::obs::CActionRobotMovement2D act;
    act.computeFromOdometry(CPose2D(0.09, 0.01 * std::cos(t), 0.045), motion);
    acts.insert(act);
    for (auto* b : {mrpt_builder.get(), ours.get()}) {
      mrpt::obs::CSensoryFrame sf;
      sf.insert(room_scan(x, y, yaw));
      mrpt::random::getRandomGenerator().randomize(seed);
      if (b == ours.get()) static_cast<activeslam::slam::RbpfBuilder*>(b)->process(acts, sf);
      else b->processActionObservation(acts, sf);
    }
    const auto& a = mrpt_builder->mapPDF.m_particles;
    const auto& b = ours->mapPDF.m_particles;
    ASSERT_EQ(a.size(), b.size()) << "step " << k;
    for (size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].d->robotPath.size(), b[i].d->robotPath.size()) << "step " << k;
      const auto& pa = a[i].d->robotPath.back();
      const auto& pb = b[i].d->robotPath.back();
      EXPECT_EQ(pa.x, pb.x) << "step " << k << ", particle " << i;
      EXPECT_EQ(pa.y, pb.y) << "step " << k << ", particle " << i;
      EXPECT_EQ(pa.yaw, pb.yaw) << "step " << k << ", particle " << i;
      EXPECT_EQ(a[i].log_w, b[i].log_w) << "step " << k << ", particle " << i;
      ++compared;
    }
    EXPECT_EQ(mrpt_builder->m_statsLastIteration.observationsInserted,
              ours->m_statsLastIteration.observationsInserted) << "step " << k;
  }
  // The filters moved: the comparison covers many updates, not only the first.
  EXPECT_GT(mrpt_builder->mapPDF.m_particles[0].d->robotPath.size(), 20u);
  EXPECT_EQ(compared, 40u * 8u);
}

INSTANTIATE_TEST_SUITE_P(Grids, RbpfBuilder, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "FastMatching" : "MrptMatching"; });

}  // namespace
