#include "activeslam/node/soak.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <malloc.h>
#include <stdexcept>
#include <sys/resource.h>

#include "activeslam/common/rng.hpp"
#include "activeslam/nav/planner.hpp"
#include "activeslam/node/episode.hpp"

namespace activeslam::node {

namespace {

// A "kB" line of /proc/self/status, in bytes.
std::uint64_t status_kib(const std::string& key) {
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);)
    if (line.compare(0, key.size(), key) == 0 && line.size() > key.size() && line[key.size()] == ':')
      return std::stoull(line.substr(key.size() + 1)) * 1024;
  return 0;
}

// User and system CPU time of the process so far: the rate on a shared machine.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Resident memory after glibc has handed its free pages back: what the process holds, not
// what the largest episode so far left cached in the allocator's arenas. Without the trim a
// sample taken after a large world reads that world's high-water mark, and the middle and the
// end differ by which world ran last.
std::uint64_t held_bytes() {
  malloc_trim(0);
  return resident_bytes();
}

double mib(std::uint64_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

nlohmann::json extent_json(const Extent& e) {
  return {{"min_x_m", e.min_x_m}, {"min_y_m", e.min_y_m}, {"max_x_m", e.max_x_m},
          {"max_y_m", e.max_y_m}, {"max_side_m", e.max_side_m()}};
}

bool inside(const Extent& inner, const Extent& outer, double tolerance_m) {
  return inner.min_x_m >= outer.min_x_m - tolerance_m && inner.min_y_m >= outer.min_y_m - tolerance_m &&
         inner.max_x_m <= outer.max_x_m + tolerance_m && inner.max_y_m <= outer.max_y_m + tolerance_m;
}

}  // namespace

std::uint64_t resident_bytes() { return status_kib("VmRSS"); }

Extent world_extent(const sim::WorldSpec& w) {
  const double t = w.room.wall_thickness_m;
  Extent e{-t, -t, w.room.width_m + t, w.room.height_m + t};
  for (const auto& wall : w.walls) {
    // The simulator's box: the segment widened by half the thickness on either side, no
    // further past its ends.
    const double len = std::hypot(wall.to.x - wall.from.x, wall.to.y - wall.from.y);
    const double h = wall.thickness_m / 2;
    const double nx = len > 0 ? -(wall.to.y - wall.from.y) / len * h : h;
    const double ny = len > 0 ? (wall.to.x - wall.from.x) / len * h : h;
    for (const auto& end : {wall.from, wall.to})
      for (const double sign : {-1.0, 1.0}) {
        const double x = end.x + sign * nx, y = end.y + sign * ny;
        e.min_x_m = std::min(e.min_x_m, x);
        e.min_y_m = std::min(e.min_y_m, y);
        e.max_x_m = std::max(e.max_x_m, x);
        e.max_y_m = std::max(e.max_y_m, y);
      }
  }
  return e;
}

Extent grid_extent(const slam::OccupancyGrid& g) {
  return {g.origin_x_m, g.origin_y_m, g.origin_x_m + g.width * g.resolution_m,
          g.origin_y_m + g.height * g.resolution_m};
}

Extent mapped_extent(const slam::OccupancyGrid& g) {
  int x0 = g.width, y0 = g.height, x1 = -1, y1 = -1;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      if (g.at(x, y) >= 0) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
  if (x1 < 0) return {};
  return {g.origin_x_m + x0 * g.resolution_m, g.origin_y_m + y0 * g.resolution_m,
          g.origin_x_m + (x1 + 1) * g.resolution_m, g.origin_y_m + (y1 + 1) * g.resolution_m};
}

Soak::Soak(SoakParams params, std::vector<sim::WorldSpec> worlds, NavFor nav_for)
    : params_(std::move(params)), worlds_(std::move(worlds)), nav_for_(std::move(nav_for)) {
  if (!nav_for_) nav_for_ = [](const sim::WorldSpec& w) { return nav_params_for(w); };
  if (params_.random_every < 0) throw std::invalid_argument("soak: random_every must be >= 0");
  if (worlds_.empty() && params_.random_every != 1)
    throw std::invalid_argument("soak: no world files, and not every episode is a random world");
}

sim::WorldSpec Soak::world_of(int i, std::uint64_t* episode_seed) const {
  const auto idx = static_cast<std::uint64_t>(i);
  // activeslam_eval's seeding of episode i.
  std::uint64_t seed_here = 0;
  if (!episode_seed) episode_seed = &seed_here;
  *episode_seed = mix_seed(params_.seed, 1000 + idx);
  const int every = params_.random_every;
  if (every > 0 && i % every == every - 1) {
    const std::uint64_t world_seed =
        mix_seed(mix_seed(params_.seed, static_cast<std::uint64_t>(RngStream::kWorldGenerator)), idx);
    sim::WorldSpec w = sim::generate_random_world(params_.random, world_seed);
    w.name = "random_" + std::string(sim::to_string(params_.random.layout)) + "_" + std::to_string(world_seed);
    return w;
  }
  const int fixed = every > 0 ? i - i / every : i;  // world-file episodes before this one
  // Jittered as activeslam_eval jitters its episodes: each pass over the files sees new worlds.
  return sim::jitter_world(worlds_[static_cast<size_t>(fixed) % worlds_.size()], params_.jitter,
                           *episode_seed);
}

SoakResult Soak::run(const SoakObserver& observer) const {
  if (params_.steps == 0) throw std::invalid_argument("soak: steps must be positive");
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const double cpu0 = cpu_seconds();
  const auto elapsed = [&t0] { return std::chrono::duration<double>(clock::now() - t0).count(); };
  SoakResult out;
  const auto sample = [&](const std::string& at, std::uint64_t bytes) {
    out.rss.push_back({out.steps, elapsed(), bytes, at});
  };
  sample("start", held_bytes());
  // Samples are taken between episodes, when the process holds only what outlives an episode:
  // what a leak grows. Inside an episode the filter's particles and the record come and go.
  std::uint64_t next_sample = params_.sample_every_steps;
  for (int i = 0; out.steps < params_.steps; ++i) {
    if (params_.max_wall_s > 0 && elapsed() >= params_.max_wall_s) {
      out.stopped_by_wall_limit = true;
      break;
    }
    std::uint64_t seed = 0;
    sim::WorldSpec w = world_of(i, &seed);
    const std::uint64_t left = params_.steps - out.steps;
    if (static_cast<std::uint64_t>(w.max_steps) > left) w.max_steps = static_cast<int>(left);
    NavParams nav = nav_for_(w);
    nav.seed = seed;
    if (out.stack.empty())
      out.stack = std::string("simulator, ") + slam::to_string(nav.estimator) +
                  (nav.estimator == slam::EstimatorKind::kRbpf
                       ? " (" + std::to_string(nav.slam.particles) + " particles)" : std::string()) +
                  ", planner " + nav::to_string(nav.planner.mode) +
                  ", in-process LCM bus in lock-step (activeslam_run's episode)";
    LockstepOptions o;
    o.nav = nav;
    const EpisodeRecord r = run_lockstep_episode(w, seed, o);
    out.steps += static_cast<std::uint64_t>(r.steps);

    SoakEpisode e;
    e.index = i;
    e.world = w.name;
    e.seed = seed;
    e.outcome = sim::to_string(r.outcome);
    e.steps = r.steps;
    e.world_extent = world_extent(w);
    if (r.map) {
      e.has_grid = true;
      e.grid_extent = grid_extent(*r.map);
      e.mapped_extent = mapped_extent(*r.map);
      e.grid_width_cells = r.map->width;
      e.grid_height_cells = r.map->height;
      e.resolution_m = r.map->resolution_m;
    }
    e.rss_bytes = held_bytes();
    out.episodes.push_back(e);
    if (params_.sample_every_steps > 0 && out.steps >= next_sample && out.steps < params_.steps) {
      sample("", e.rss_bytes);
      while (next_sample <= out.steps) next_sample += params_.sample_every_steps;
    }
    if (observer) observer(out.episodes.back(), out.steps);
  }
  out.wall_s = elapsed();
  out.cpu_s = cpu_seconds() - cpu0;
  sample("end", held_bytes());
  // The middle is the regular sample nearest half the steps run (a run the wall-clock limit
  // stopped has its middle where it really was); with none, the end stands for it.
  size_t middle = out.rss.size() - 1;
  for (size_t k = 1; k + 1 < out.rss.size(); ++k) {
    const auto off = [&](size_t m) {
      const double d = static_cast<double>(out.rss[m].step) - static_cast<double>(out.steps) / 2;
      return std::abs(d);
    };
    if (middle == out.rss.size() - 1 || off(k) < off(middle)) middle = k;
  }
  if (middle == out.rss.size() - 1) out.rss.back().at = "middle+end";
  else out.rss[middle].at = "middle";

  const auto at = [&](const std::string& which) -> const RssSample& {
    for (const auto& s : out.rss)
      if (s.at == which || (s.at == "middle+end" && (which == "middle" || which == "end"))) return s;
    return out.rss.back();
  };
  const double mid = static_cast<double>(at("middle").rss_bytes);
  const double end = static_cast<double>(at("end").rss_bytes);
  out.rss_middle_to_end_fraction = mid > 0 ? (end - mid) / mid : 0.0;
  out.rss_flat = mid > 0 && std::abs(out.rss_middle_to_end_fraction) <= params_.rss_flat_fraction;
  out.mapped_within_world = out.allocated_within_world = true;
  for (const auto& e : out.episodes) {
    if (!e.has_grid) continue;
    const double world_side = e.world_extent.max_side_m();
    out.max_mapped_over_world = std::max(out.max_mapped_over_world, e.mapped_extent.max_side_m() / world_side);
    out.max_allocated_over_world = std::max(out.max_allocated_over_world, e.grid_extent.max_side_m() / world_side);
    out.mapped_within_world = out.mapped_within_world &&
                              inside(e.mapped_extent, e.world_extent, params_.mapped_tolerance_m);
    out.allocated_within_world = out.allocated_within_world &&
                                 inside(e.grid_extent, e.world_extent, params_.mapped_tolerance_m);
  }
  return out;
}

nlohmann::json to_json(const SoakResult& r, const SoakParams& p, const nlohmann::json& stamp) {
  nlohmann::json j = stamp;
  const auto find = [&](const std::string& which) {
    for (const auto& s : r.rss)
      if (s.at == which || (s.at == "middle+end" && (which == "middle" || which == "end")))
        return mib(s.rss_bytes);
    return 0.0;
  };
  nlohmann::json samples = nlohmann::json::array();
  for (const auto& s : r.rss)
    samples.push_back({{"step", s.step}, {"wall_s", s.wall_s}, {"rss_mib", mib(s.rss_bytes)}, {"at", s.at}});
  nlohmann::json episodes = nlohmann::json::array();
  const Extent* widest = nullptr;
  const SoakEpisode* widest_ep = nullptr;
  for (const auto& e : r.episodes) {
    nlohmann::json row = {{"episode", e.index}, {"world", e.world}, {"seed", e.seed},
                          {"outcome", e.outcome}, {"steps", e.steps},
                          {"world_extent", extent_json(e.world_extent)},
                          {"rss_mib", mib(e.rss_bytes)}};
    if (e.has_grid) {
      row["grid_extent"] = extent_json(e.grid_extent);
      row["mapped_extent"] = extent_json(e.mapped_extent);
      row["grid_cells"] = {e.grid_width_cells, e.grid_height_cells};
      row["resolution_m"] = e.resolution_m;
      if (!widest || e.mapped_extent.max_side_m() / e.world_extent.max_side_m() >
                         widest->max_side_m() / widest_ep->world_extent.max_side_m()) {
        widest = &e.mapped_extent;
        widest_ep = &e;
      }
    }
    episodes.push_back(std::move(row));
  }
  std::uint64_t max_cells = 0;
  double max_grid_side = 0.0, max_world_side = 0.0;
  for (const auto& e : r.episodes) {
    max_cells = std::max<std::uint64_t>(max_cells, static_cast<std::uint64_t>(std::max(e.grid_width_cells, e.grid_height_cells)));
    max_grid_side = std::max(max_grid_side, e.grid_extent.max_side_m());
    max_world_side = std::max(max_world_side, e.world_extent.max_side_m());
  }
  j["tool"] = "activeslam_soak";
  j["stack"] = r.stack;
  j["step"] = "one control step: the simulator publishes one SCAN and is driven by one CMD_VEL";
  j["seed"] = p.seed;
  j["steps_requested"] = p.steps;
  j["steps"] = r.steps;
  j["max_wall_s"] = p.max_wall_s;
  j["stopped_by_wall_limit"] = r.stopped_by_wall_limit;
  j["episodes"] = r.episodes.size();
  j["wall_time_s"] = r.wall_s;
  j["steps_per_s"] = r.wall_s > 0 ? static_cast<double>(r.steps) / r.wall_s : 0.0;
  j["cpu_time_s"] = r.cpu_s;
  j["steps_per_cpu_s"] = r.cpu_s > 0 ? static_cast<double>(r.steps) / r.cpu_s : 0.0;
  j["rss_samples"] = samples;
  j["rss_after_malloc_trim"] = true;
  j["rss_start_mib"] = find("start");
  j["rss_middle_mib"] = find("middle");
  j["rss_end_mib"] = find("end");
  j["rss_peak_mib"] = mib(status_kib("VmHWM"));
  j["rss_middle_to_end_fraction"] = r.rss_middle_to_end_fraction;
  j["grid_max_side_m"] = max_grid_side;
  j["grid_max_side_cells"] = max_cells;
  j["world_max_side_m"] = max_world_side;
  j["max_mapped_over_world"] = r.max_mapped_over_world;
  j["max_allocated_over_world"] = r.max_allocated_over_world;
  if (widest_ep)
    j["widest_mapped"] = {{"episode", widest_ep->index}, {"world", widest_ep->world},
                          {"mapped_side_m", widest->max_side_m()},
                          {"grid_side_m", widest_ep->grid_extent.max_side_m()},
                          {"world_side_m", widest_ep->world_extent.max_side_m()}};
  j["bars"] = {
      {"rss_flat", {{"what", "resident memory from the middle to the end within the limit"},
                    {"limit_fraction", p.rss_flat_fraction},
                    {"value_fraction", r.rss_middle_to_end_fraction},
                    {"pass", r.rss_flat}}},
      {"grid_within_world", {{"what", "every episode's mapped cells inside its world's extent"},
                             {"tolerance_m", p.mapped_tolerance_m},
                             {"max_mapped_over_world", r.max_mapped_over_world},
                             {"pass", r.mapped_within_world}}},
      {"allocated_grid_within_world", {{"what", "every episode's allocated grid inside its world's extent"},
                                       {"tolerance_m", p.mapped_tolerance_m},
                                       {"max_allocated_over_world", r.max_allocated_over_world},
                                       {"pass", r.allocated_within_world}}}};
  j["per_episode"] = episodes;
  return j;
}

}  // namespace activeslam::node
