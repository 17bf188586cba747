// The slam module's resampling against MRPT's own: the same survivors, weights, paths and
// cells, with every copy owning its grid.
#include "../../src/slam/resampling.hpp"

#include <gtest/gtest.h>

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/random/RandomGenerators.h>

#include <cmath>
#include <set>

using mrpt::bayes::CParticleFilter;
using mrpt::maps::CMultiMetricMapPDF;
using mrpt::maps::COccupancyGridMap2D;

namespace {

constexpr size_t kParticles = 12;

// Particles with grids of different extents and contents, and weights far apart, so that
// resampling drops some and copies others.
CMultiMetricMapPDF make_particles() {
  CParticleFilter::TParticleFilterOptions pf;
  pf.sampleSize = kParticles;
  mrpt::maps::TSetOfMetricMapInitializers maps;
  COccupancyGridMap2D::TMapDefinition g;
  g.resolution = 0.05f;
  maps.push_back(g);
  CMultiMetricMapPDF pdf(pf, maps, CMultiMetricMapPDF::TPredictionParams());
  for (size_t i = 0; i < pdf.m_particles.size(); ++i) {
    auto& particle = pdf.m_particles[i];
    particle.log_w = -0.4 * static_cast<double>((i * 7) % kParticles);
    particle.d->robotPath.assign(1 + i % 3, mrpt::math::TPose3D(0.1 * i, -0.2 * i, 0, 0.05 * i, 0, 0));
    auto grid = particle.d->mapTillNow.mapByClass<COccupancyGridMap2D>();
    const auto side = static_cast<float>(1.0 + 0.1 * i);
    grid->setSize(-side, side, -0.5f * side, side, 0.05f, 0.5f);
    for (unsigned k = 0; k < 30; ++k)
      grid->setCell(static_cast<int>((k * 3 + i) % grid->getSizeX()),
                    static_cast<int>((k * 5 + 2 * i) % grid->getSizeY()),
                    (k + i) % 2 ? 0.1f : 0.9f);
  }
  return pdf;
}

std::vector<float> cells(const COccupancyGridMap2D& g) {
  std::vector<float> out;
  for (unsigned y = 0; y < g.getSizeY(); ++y)
    for (unsigned x = 0; x < g.getSizeX(); ++x) out.push_back(g.getCell(x, y));
  return out;
}

class Resampling : public ::testing::TestWithParam<CParticleFilter::TParticleResamplingAlgorithm> {};

TEST_P(Resampling, DrawsTheSameSurvivorsAsMrptAndGivesEachCopyItsOwnGrid) {
  CMultiMetricMapPDF mrpt_pdf = make_particles();
  CMultiMetricMapPDF ours = make_particles();

  CParticleFilter::TParticleFilterOptions options;
  options.resamplingMethod = GetParam();
  mrpt::random::getRandomGenerator().randomize(7);
  mrpt_pdf.performResampling(options);
  mrpt::random::getRandomGenerator().randomize(7);
  activeslam::slam::resample_particles(ours, GetParam());

  ASSERT_EQ(ours.m_particles.size(), mrpt_pdf.m_particles.size());
  std::set<double> distinct_starts;
  for (size_t i = 0; i < ours.m_particles.size(); ++i) {
    const auto& a = *ours.m_particles[i].d;
    const auto& b = *mrpt_pdf.m_particles[i].d;
    EXPECT_EQ(ours.m_particles[i].log_w, mrpt_pdf.m_particles[i].log_w) << "particle " << i;
    ASSERT_EQ(a.robotPath.size(), b.robotPath.size()) << "particle " << i;
    EXPECT_EQ(a.robotPath.back().x, b.robotPath.back().x) << "particle " << i;
    distinct_starts.insert(a.robotPath.back().x);
    const auto ga = a.mapTillNow.mapByClass<COccupancyGridMap2D>();
    const auto gb = b.mapTillNow.mapByClass<COccupancyGridMap2D>();
    ASSERT_TRUE(ga && gb);
    EXPECT_EQ(ga->getXMin(), gb->getXMin());
    EXPECT_EQ(ga->getYMax(), gb->getYMax());
    EXPECT_EQ(cells(*ga), cells(*gb)) << "particle " << i;
  }
  // The case worth testing: some survivors were copied.
  ASSERT_LT(distinct_starts.size(), kParticles);

  // A copy owns its grid and its path: changing one changes no other particle.
  for (size_t i = 0; i < ours.m_particles.size(); ++i) {
    auto grid = ours.m_particles[i].d->mapTillNow.mapByClass<COccupancyGridMap2D>();
    grid->setCell(0, 0, 0.2f + 0.05f * static_cast<float>(i));
    ours.m_particles[i].d->robotPath.back().y = static_cast<double>(i);
  }
  for (size_t i = 0; i < ours.m_particles.size(); ++i) {
    auto grid = ours.m_particles[i].d->mapTillNow.mapByClass<COccupancyGridMap2D>();
    EXPECT_NEAR(grid->getCell(0, 0), 0.2f + 0.05f * static_cast<float>(i), 0.01f) << i;
    EXPECT_EQ(ours.m_particles[i].d->robotPath.back().y, static_cast<double>(i));
  }
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, Resampling,
                         ::testing::Values(CParticleFilter::prMultinomial,
                                           CParticleFilter::prResidual,
                                           CParticleFilter::prStratified,
                                           CParticleFilter::prSystematic));

TEST(ResamplingRefuses, AParticleWithAMapThatIsNotAGrid) {
  CMultiMetricMapPDF pdf = make_particles();
  for (auto& particle : pdf.m_particles) {
    particle.d->mapTillNow.maps.clear();
    particle.d->mapTillNow.maps.push_back(std::make_shared<mrpt::maps::CSimplePointsMap>());
  }
  pdf.m_particles[0].log_w = 10.0;  // one survivor, copied: its map must be copied
  EXPECT_THROW(activeslam::slam::resample_particles(pdf, CParticleFilter::prSystematic),
               std::logic_error);
}

}  // namespace
