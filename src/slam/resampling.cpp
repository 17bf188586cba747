#include "resampling.hpp"

#include <mrpt/bayes/CParticleFilterCapable.h>
#include <mrpt/maps/COccupancyGridMap2D.h>

#include "grid_matching.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace activeslam::slam {

void resample_particles(mrpt::maps::CMultiMetricMapPDF& pdf,
                        mrpt::bayes::CParticleFilter::TParticleResamplingAlgorithm method) {
  using mrpt::maps::COccupancyGridMap2D;
  auto& old = pdf.m_particles;
  std::vector<double> log_w(old.size());
  for (size_t i = 0; i < old.size(); ++i) log_w[i] = old[i].log_w;
  std::vector<size_t> index;
  mrpt::bayes::CParticleFilterCapable::computeResampling(method, log_w, index, old.size());
  std::sort(index.begin(), index.end());
  // The first copy of a survivor takes its data; each further copy gets its own maps.
  std::vector<long> taken_by(old.size(), -1);
  std::remove_reference_t<decltype(old)> next(index.size());
  for (size_t i = 0; i < index.size(); ++i) {
    const size_t k = index[i];
    next[i].log_w = old[k].log_w;
    if (taken_by[k] < 0) {
      next[i].d = std::move(old[k].d);
      taken_by[k] = static_cast<long>(i);
      continue;
    }
    const auto& src = *next[static_cast<size_t>(taken_by[k])].d;
    auto copy = std::make_unique<mrpt::maps::CRBPFParticleData>();
    copy->robotPath = src.robotPath;
    for (const auto& map : src.mapTillNow.maps) {
      const auto grid = std::dynamic_pointer_cast<COccupancyGridMap2D>(map);
      if (!grid)
        throw std::logic_error("resample_particles: a particle holds a map that is not a grid (" +
                               std::string(map->GetRuntimeClass()->className) + ")");
      const auto matching = std::dynamic_pointer_cast<MatchingGrid>(grid);
      copy->mapTillNow.maps.push_back(matching ? std::make_shared<MatchingGrid>(*matching)
                                               : std::make_shared<COccupancyGridMap2D>(*grid));
    }
    next[i].d.reset(copy.release());
  }
  old = std::move(next);
}

}  // namespace activeslam::slam
