#pragma once
// Explore mode's figures of one run, as activeslam_run's metrics.json and activeslam_eval's
// rows both carry them.

#include <nlohmann/json.hpp>

#include "activeslam/node/episode.hpp"
#include "activeslam/sim/simulator.hpp"

namespace activeslam::app {

/// outcome ("explored" when the explorer finished, else the simulator's), coverage,
/// explored_m2, reachable_m2, the times and path to 90 / 95% (null where not reached),
/// explore_loop_closures and coverage_over_time.
inline nlohmann::json explore_metrics(const node::EpisodeRecord& r) {
  const node::ExploreSummary ex = node::summarize_exploration(r);
  const auto or_null = [](double v) { return v < 0 ? nlohmann::json(nullptr) : nlohmann::json(v); };
  nlohmann::json series = nlohmann::json::array();
  for (const auto& c : r.coverage)
    series.push_back({{"t_s", c.t_s}, {"coverage", c.coverage}, {"map_precision", c.precision}});
  return {{"outcome", r.explored ? "explored" : sim::to_string(r.outcome)},
          {"coverage", ex.coverage},
          {"explored_m2", ex.explored_m2},
          {"reachable_m2", ex.reachable_m2},
          {"time_to_90_coverage_s", or_null(ex.time_to_90_coverage_s)},
          {"time_to_95_coverage_s", or_null(ex.time_to_95_coverage_s)},
          {"path_to_95_coverage_m", or_null(ex.path_to_95_coverage_m)},
          {"explore_loop_closures", r.explore_loop_closures},
          {"coverage_over_time", std::move(series)}};
}

}  // namespace activeslam::app
