#pragma once
// A soak of the full stack: episodes of activeslam_run (simulator, FastSLAM and the planner in
// lock-step on the in-process bus) back to back over varied worlds, in one process, for a set
// number of control steps, watching the process's resident memory and the size of every
// episode's SLAM grid against the world it maps. A leak shows as resident memory that keeps
// growing once the first episodes have warmed every cache and pool; a filter that goes astray
// shows as a grid that outgrows its world.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "activeslam/node/nav_node.hpp"
#include "activeslam/sim/random_world.hpp"
#include "activeslam/sim/world_spec.hpp"
#include "activeslam/slam/occupancy_grid.hpp"

namespace activeslam::node {

/// The process's resident set (VmRSS of /proc/self/status) in bytes; 0 where it cannot be read.
std::uint64_t resident_bytes();

/// An axis-aligned rectangle in the world frame, m.
struct Extent {
  double min_x_m = 0.0, min_y_m = 0.0, max_x_m = 0.0, max_y_m = 0.0;
  double side_x_m() const { return max_x_m - min_x_m; }
  double side_y_m() const { return max_y_m - min_y_m; }
  double max_side_m() const { return side_x_m() > side_y_m() ? side_x_m() : side_y_m(); }
};

/// What a world occupies: its room with the walls round it and every interior wall.
Extent world_extent(const sim::WorldSpec& world);
/// Every cell of the grid, allocated or not (the grid's own size).
Extent grid_extent(const slam::OccupancyGrid& grid);
/// The cells that are known (free or occupied); an empty extent at the origin when none are.
Extent mapped_extent(const slam::OccupancyGrid& grid);

struct SoakParams {
  std::uint64_t steps = 1000000;   ///< control steps in all, summed over the episodes
  std::uint64_t seed = 1;          ///< seeds every episode and every random world
  /// Every this-many episodes one is a random world (1: all random, 0: none); the others take
  /// the given world files in turn.
  int random_every = 2;
  sim::RandomWorldParams random;   ///< the generator's settings (layout mix by default)
  sim::JitterParams jitter;        ///< the world files' episodes are jittered (activeslam_eval's)
  std::uint64_t sample_every_steps = 10000;  ///< resident memory sampled this often
  /// > 0: no episode starts after this much wall-clock time (the run reports the steps it made)
  double max_wall_s = 0.0;
  /// The mapped cells may reach this far beyond the world's extent (the filter's pose error
  /// and the half cell it shifts by) before the grid counts as larger than its world.
  double mapped_tolerance_m = 0.25;
  double rss_flat_fraction = 0.05;  ///< the bar: middle-to-end growth of resident memory
  SoakParams() { random.layout = sim::WorldLayout::kMix; }
};

struct RssSample {
  std::uint64_t step = 0;
  double wall_s = 0.0;
  std::uint64_t rss_bytes = 0;
  std::string at;  ///< "start", "middle", "end", "middle+end" (no sample between), or ""
};

/// One episode's world and grid.
struct SoakEpisode {
  int index = 0;
  std::string world;
  std::uint64_t seed = 0;
  std::string outcome;
  int steps = 0;
  Extent world_extent;
  Extent grid_extent;
  Extent mapped_extent;
  int grid_width_cells = 0, grid_height_cells = 0;
  double resolution_m = 0.0;
  std::uint64_t rss_bytes = 0;  ///< after the episode
  bool has_grid = false;
};

struct SoakResult {
  std::string stack;  ///< what ran: estimator, particles, planner mode
  std::uint64_t steps = 0;
  double wall_s = 0.0;
  double cpu_s = 0.0;  ///< the process's CPU time over the run (the rate on a shared machine)
  bool stopped_by_wall_limit = false;
  std::vector<RssSample> rss;
  std::vector<SoakEpisode> episodes;
  /// The bars: resident memory from the middle to the end, and the grids against the worlds.
  double rss_middle_to_end_fraction = 0.0;
  bool rss_flat = false;
  bool mapped_within_world = false;     ///< known cells inside the world (+ tolerance), every episode
  bool allocated_within_world = false;  ///< the allocated grid no larger than its world, every episode
  double max_mapped_over_world = 0.0;   ///< largest mapped side / world side over the episodes
  double max_allocated_over_world = 0.0;
};

/// Called after every episode (progress lines); may be empty.
using SoakObserver = std::function<void(const SoakEpisode&, std::uint64_t steps_so_far)>;

class Soak {
 public:
  /// The navigation settings for a world (the episode's seed is put in after).
  using NavFor = std::function<NavParams(const sim::WorldSpec&)>;
  /// `worlds`: the world files' worlds taken in turn; `nav_for`: default node::nav_params_for
  /// with the default settings.
  Soak(SoakParams params, std::vector<sim::WorldSpec> worlds, NavFor nav_for = {});

  /// Runs the episodes. Throws std::invalid_argument when there is nothing to run.
  SoakResult run(const SoakObserver& observer = {}) const;

  /// The world of episode i and its seed (the same for every run of the same params).
  sim::WorldSpec world_of(int episode, std::uint64_t* episode_seed) const;

  const SoakParams& params() const { return params_; }

 private:
  SoakParams params_;
  std::vector<sim::WorldSpec> worlds_;
  NavFor nav_for_;
};

/// The result as results/soak.json writes it, with `stamp` (commit, machine, ...) merged in.
nlohmann::json to_json(const SoakResult& r, const SoakParams& p, const nlohmann::json& stamp);

}  // namespace activeslam::node
