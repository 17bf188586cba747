// activeslam_eval: N episodes of each of one or more worlds (a suite) with seeded jitter of
// start, goal and obstacles, each the full stack of activeslam_run (simulator, FastSLAM and
// the planner over the in-process LCM bus); success, collisions with static obstacles and
// with people, timeouts, SPL, time, path length and ATE, per world and over the suite. Every
// missed episode is put to the simulator as an oracle (sim::classify_miss): could any driver
// have reached the goal? Success over the avoidable episodes is reported beside the raw rate.
//
// Workers are processes (this program run again), not threads: MRPT's particle filter draws
// from MRPT's one global random generator, which two filters in one process would share.
// Episode i is seeded from (seed, i) alone, so the results do not depend on the number of
// workers, nor on --shard: shards run anywhere (tools/ray_pipeline.py runs them on Ray) and
// --merge writes the result of the unsplit run from their files.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "activeslam/app/cli.hpp"
#include "activeslam/app/explore_metrics.hpp"
#include "activeslam/node/episode.hpp"
#include "activeslam/common/hash.hpp"
#include "activeslam/common/rng.hpp"
#include "activeslam/report/map_quality.hpp"
#include "activeslam/report/shards.hpp"
#include "activeslam/sim/oracle.hpp"
#include "activeslam/sim/random_world.hpp"
#include "activeslam/sim/world_io.hpp"

namespace fs = std::filesystem;
using namespace activeslam;

namespace {

// With a --save-failures directory: the episode's jittered world written there, and the
// activeslam_run command that replays the episode (the world and its seed fix the run).
std::string save_failure(const std::string& failures_dir, const sim::WorldSpec& base, const sim::WorldSpec& w,
                         const node::NavParams& nav, const std::string& explore_config,
                         std::uint64_t episode_seed, int i, double coverage_target) {
  if (failures_dir.empty()) return "";
  const fs::path yaml = fs::path(failures_dir) / (base.name + "_episode" + std::to_string(i) + ".yaml");
  std::ofstream f(yaml);
  f << sim::world_to_yaml(w);
  if (!f) throw std::runtime_error("cannot write " + yaml.string());
  std::string cmd = "activeslam_run --world " + yaml.string() + " --seed " + std::to_string(episode_seed) +
                    " --mode " + nav::to_string(nav.planner.mode);
  if (!nav.planner.model.empty()) cmd += " --model " + nav.planner.model;
  if (nav.planner.mode == nav::PlannerMode::kHybrid)
    cmd += " --hybrid-avoid-m " + std::to_string(nav.planner.hybrid.avoid_distance_m);
  if (nav.planner.mode == nav::PlannerMode::kExplore) {
    cmd += std::string(" --explore-strategy ") + nav::to_string(nav.planner.explore.explorer.strategy) +
           " --explore-drive " + nav::to_string(nav.planner.explore.drive);
    if (nav.planner.explore.return_home) cmd += " --return-home";
    if (!explore_config.empty()) cmd += " --explore-config " + explore_config;
    if (coverage_target > 0) cmd += " --coverage-target " + std::to_string(coverage_target);
  }
  if (nav.estimator != slam::EstimatorKind::kRbpf) cmd += std::string(" --estimator ") + slam::to_string(nav.estimator);
  if (nav.planner.sensor != sensors::SensorKind::kLidar)
    cmd += std::string(" --sensor ") + sensors::to_string(nav.planner.sensor) + " --depth-model " + nav.depth_model;
  return cmd;
}

// "person" or "static" for a collision, "" for any other outcome.
std::string collision_kind(const node::EpisodeRecord& r) {
  if (r.outcome != sim::Outcome::kCollision) return "";
  return r.collided_with.find("(person)") != std::string::npos ? "person" : "static";
}

// Explore mode's row: coverage, its times and paths, map quality, ATE and collisions.
nlohmann::json explore_row(const sim::WorldSpec& base, const sim::WorldSpec& w, const node::EpisodeRecord& r,
                           std::uint64_t episode_seed, int i, const std::string& replay) {
  report::MapQuality mq;
  if (r.map) mq = report::evaluate_map(*r.map, w, r.X_WR_true, w.lidar.beams);
  nlohmann::json row = app::explore_metrics(r);
  row.update({{"world", base.name},
              {"episode", i},
              {"replay", replay},
              {"seed", episode_seed},
              {"collided_with", r.collided_with},
              {"collision", collision_kind(r)},
              {"steps", r.steps},
              {"trajectory_hash", hex64(r.trajectory_hash)},
              {"time_s", r.sim_time_s},
              {"wall_time_s", r.wall_time_s},
              {"path_length_m", r.path_length_m},
              {"map_precision", mq.precision},
              {"map_recall", mq.recall},
              {"ate_rmse_m", r.ate_rmse_m}});
  return row;
}

// `world_seed`: a generated world's seed, mixed into its episodes' seeds, so that the episodes
// of different random worlds draw different sensor noise; none for a world file, whose
// episode i is seeded from (seed, i) alone, in a suite as on its own.
nlohmann::json run_one(const sim::WorldSpec& base, const sim::JitterParams& jitter,
                       const node::NavParams& nav_cli, const app::NavOptions& nav_options,
                       std::uint64_t seed, std::optional<std::uint64_t> world_seed, int i,
                       const std::string& failures_dir, double coverage_target) {
  const std::uint64_t episode_seed =
      mix_seed(world_seed ? mix_seed(seed, *world_seed) : seed, 1000 + static_cast<std::uint64_t>(i));
  const sim::WorldSpec w = sim::jitter_world(base, jitter, episode_seed);
  node::NavParams nav = nav_options.for_world(w, nav_cli);
  nav.seed = episode_seed;
  node::LockstepOptions o;
  o.nav = nav;
  o.stop_at_coverage = coverage_target;
  const node::EpisodeRecord r = node::run_lockstep_episode(w, episode_seed, o);
  if (nav.planner.mode == nav::PlannerMode::kExplore)
    return explore_row(base, w, r, episode_seed, i,
                       r.explored ? "" : save_failure(failures_dir, base, w, nav, nav_options.explore_config, episode_seed, i, coverage_target));
  // SPL's shortest path: the geodesic on the true map from the start to the goal disc.
  const sim::TrueMapField field(w);
  const double shortest = field.start_goal_distance_m();
  nlohmann::json avoidable = nullptr;
  int oracle_drives = 0;
  if (r.outcome != sim::Outcome::kGoal) {
    sim::OracleParams op;
    op.seed = episode_seed;
    const auto v = sim::classify_miss(w, episode_seed, r.commands, r.outcome, op, &field);
    avoidable = v.avoidable;
    oracle_drives = v.drives;
  }
  const std::string replay = r.outcome == sim::Outcome::kGoal ? "" : save_failure(failures_dir, base, w, nav, nav_options.explore_config, episode_seed, i, 0.0);
  return {{"world", base.name},
          {"episode", i},
          {"replay", replay},
          {"seed", episode_seed},
          {"outcome", sim::to_string(r.outcome)},
          {"collided_with", r.collided_with},
          {"collision", collision_kind(r)},
          {"avoidable", avoidable},
          {"oracle_drives", oracle_drives},
          {"steps", r.steps},
          {"trajectory_hash", hex64(r.trajectory_hash)},
          {"time_s", r.sim_time_s},
          {"wall_time_s", r.wall_time_s},
          {"path_length_m", r.path_length_m},
          {"shortest_m", shortest},
          {"min_clearance_m", r.min_clearance_m},
          {"ate_rmse_m", r.ate_rmse_m},
          {"policy_forward_us_median", r.policy_forward_us_median}};
}

// Rates over a set of episodes (one world's, or a suite's).
nlohmann::json summarize(const std::vector<const nlohmann::json*>& rows) {
  double goal = 0, coll_static = 0, coll_person = 0, timeout = 0, unavoidable = 0, spl = 0,
         time_s = 0, path = 0, ate = 0, fwd = 0;
  for (const auto* r : rows) {
    const bool success = (*r)["outcome"] == "goal";
    goal += success;
    coll_static += (*r)["collision"] == "static";
    coll_person += (*r)["collision"] == "person";
    timeout += (*r)["outcome"] == "timeout";
    unavoidable += (*r)["avoidable"] == false;
    const double L = (*r)["path_length_m"], S = (*r)["shortest_m"];
    spl += success ? S / std::max(L, S) : 0.0;
    time_s += (*r)["time_s"].get<double>();
    path += L;
    ate += (*r)["ate_rmse_m"].get<double>();
    fwd += (*r)["policy_forward_us_median"].get<double>();
  }
  const double n = static_cast<double>(rows.size());
  const double avoidable_n = n - unavoidable;
  return {{"episodes", rows.size()},
          {"success_rate", goal / n},
          {"avoidable_episodes", static_cast<int>(avoidable_n)},
          {"success_rate_avoidable", avoidable_n > 0 ? nlohmann::json(goal / avoidable_n) : nlohmann::json(nullptr)},
          {"collision_rate", (coll_static + coll_person) / n},
          {"collision_static_rate", coll_static / n},
          {"collision_person_rate", coll_person / n},
          {"timeout_rate", timeout / n},
          {"unavoidable_rate", unavoidable / n},
          {"spl", spl / n},
          {"mean_time_s", time_s / n},
          {"mean_path_length_m", path / n},
          {"mean_ate_rmse_m", ate / n},
          {"mean_policy_forward_us", fwd / n}};
}

// Explore mode over a set of episodes: the means, and the share that met the coverage bar.
nlohmann::json summarize_explore(const std::vector<const nlohmann::json*>& rows) {
  double cov = 0, cov_min = 1, reached95 = 0, m2 = 0, t90 = 0, n90 = 0, p95 = 0, n95 = 0, path = 0,
         prec = 0, prec_min = 1, rec = 0, ate = 0, ate_max = 0, coll_static = 0, coll_person = 0, done = 0;
  for (const auto* r : rows) {
    const double c = (*r)["coverage"];
    cov += c;
    cov_min = std::min(cov_min, c);
    reached95 += c >= 0.95;
    m2 += (*r)["explored_m2"].get<double>();
    if (!(*r)["time_to_90_coverage_s"].is_null()) {
      t90 += (*r)["time_to_90_coverage_s"].get<double>();
      ++n90;
    }
    if (!(*r)["path_to_95_coverage_m"].is_null()) {
      p95 += (*r)["path_to_95_coverage_m"].get<double>();
      ++n95;
    }
    path += (*r)["path_length_m"].get<double>();
    prec += (*r)["map_precision"].get<double>();
    prec_min = std::min(prec_min, (*r)["map_precision"].get<double>());
    rec += (*r)["map_recall"].get<double>();
    ate += (*r)["ate_rmse_m"].get<double>();
    ate_max = std::max(ate_max, (*r)["ate_rmse_m"].get<double>());
    coll_static += (*r)["collision"] == "static";
    coll_person += (*r)["collision"] == "person";
    done += (*r)["outcome"] == "explored";
  }
  const double n = static_cast<double>(rows.size());
  const auto mean_or_null = [](double sum, double k) { return k > 0 ? nlohmann::json(sum / k) : nlohmann::json(nullptr); };
  return {{"episodes", rows.size()},
          {"mean_coverage", cov / n},
          {"min_coverage", cov_min},
          {"coverage_95_rate", reached95 / n},
          {"explored_rate", done / n},
          {"mean_explored_m2", m2 / n},
          {"mean_time_to_90_coverage_s", mean_or_null(t90, n90)},
          {"mean_path_to_95_coverage_m", mean_or_null(p95, n95)},
          {"episodes_reaching_95", static_cast<int>(n95)},
          {"mean_path_length_m", path / n},
          {"mean_map_precision", prec / n},
          {"min_map_precision", prec_min},
          {"mean_map_recall", rec / n},
          {"mean_ate_rmse_m", ate / n},
          {"max_ate_rmse_m", ate_max},
          {"collision_static_rate", coll_static / n},
          {"collision_person_rate", coll_person / n}};
}

void print_explore_row(std::ostream& out, const std::string& world, const std::string& mode,
                       const nlohmann::json& s) {
  const auto num = [](const nlohmann::json& v, int digits) {
    std::ostringstream o;
    if (v.is_null()) o << "-";
    else o << std::fixed << std::setprecision(digits) << v.get<double>();
    return o.str();
  };
  out << "| " << world << " | " << mode << " | " << s["episodes"] << " | " << num(s["mean_coverage"], 3)
      << " | " << num(s["min_coverage"], 3) << " | " << num(s["coverage_95_rate"], 3) << " | "
      << num(s["mean_time_to_90_coverage_s"], 1) << " | " << num(s["mean_path_to_95_coverage_m"], 2)
      << " | " << num(s["mean_path_length_m"], 2) << " | " << num(s["min_map_precision"], 3) << " | "
      << num(s["mean_ate_rmse_m"], 3) << " | " << num(s["max_ate_rmse_m"], 3) << " | "
      << num(s["collision_static_rate"], 3) << " |\n";
}

void print_row(std::ostream& out, const std::string& world, const std::string& mode,
               const nlohmann::json& s) {
  const auto rate = [](const nlohmann::json& v) {
    std::ostringstream o;
    if (v.is_null()) o << "-";
    else o << std::fixed << std::setprecision(3) << v.get<double>();
    return o.str();
  };
  out << "| " << world << " | " << mode << " | " << s["episodes"] << " | " << rate(s["success_rate"])
      << " | " << rate(s["success_rate_avoidable"]) << " | " << rate(s["collision_static_rate"])
      << " | " << rate(s["collision_person_rate"]) << " | " << rate(s["timeout_rate"]) << " | "
      << rate(s["unavoidable_rate"]) << " | " << rate(s["spl"]) << " | " << std::fixed
      << std::setprecision(1) << s["mean_time_s"].get<double>() << " | " << std::setprecision(2)
      << s["mean_path_length_m"].get<double>() << " | " << std::setprecision(3)
      << s["mean_ate_rmse_m"].get<double>() << " |\n";
}

// The table and eval.json / suite.json of a run from its header and every task's row.
int report_results(const nlohmann::json& header, const std::vector<nlohmann::json>& rows,
                   const std::string& out_dir) {
  const nlohmann::json& settings = header["settings"];
  const nlohmann::json& worlds = header["worlds"];
  const int episodes = header["episodes_per_world"];
  const bool suite = header["suite"];
  const bool explore = settings["mode"] == "explore";
  const std::string mode =
      explore ? "explore/" + settings["explore_strategy"].get<std::string>() + " (" +
                    settings["explore_drive"].get<std::string>() + ")"
              : settings["mode"].get<std::string>() + (settings["sensor"] == "camera" ? " (camera)" : "");
  const auto summary = [&](const std::vector<const nlohmann::json*>& rs) {
    return explore ? summarize_explore(rs) : summarize(rs);
  };
  const auto row_out = [&](const std::string& world, const nlohmann::json& s) {
    if (explore) print_explore_row(std::cout, world, mode, s);
    else print_row(std::cout, world, mode, s);
  };
  if (explore)
    std::cout << "| world | mode | episodes | coverage | min coverage | >= 95% | time to 90% s | "
                 "path to 95% m | path m | min precision | ATE m | max ATE m | collision static |\n"
              << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  else
    std::cout << "| world | mode | episodes | success | success (avoidable) | collision static | "
                 "collision person | timeout | unavoidable | SPL | time s | path m | ATE m |\n"
              << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  // Random worlds are too many for a row each: the table has one per layout, the json every world.
  const bool random = header.contains("random") && !header["random"].is_null();
  nlohmann::json per_world = nlohmann::json::array();
  std::vector<const nlohmann::json*> all;
  std::vector<std::pair<std::string, std::vector<const nlohmann::json*>>> groups;
  for (size_t w = 0; w < worlds.size(); ++w) {
    std::vector<const nlohmann::json*> mine;
    for (int i = 0; i < episodes; ++i) mine.push_back(&rows[w * static_cast<size_t>(episodes) + i]);
    all.insert(all.end(), mine.begin(), mine.end());
    nlohmann::json j = summary(mine);
    if (random) {
      const std::string g = worlds[w]["group"];
      auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& p) { return p.first == g; });
      if (it == groups.end()) it = groups.insert(groups.end(), {g, {}});
      it->second.insert(it->second.end(), mine.begin(), mine.end());
    } else {
      row_out(worlds[w]["name"], j);
    }
    j["world"] = worlds[w]["name"];
    j["description"] = worlds[w]["description"];
    j["file"] = worlds[w]["file"];
    j["per_episode"] = nlohmann::json::array();
    for (const auto* r : mine) j["per_episode"].push_back(*r);
    per_world.push_back(std::move(j));
  }
  nlohmann::json per_group = nlohmann::json::array();
  for (const auto& [g, rs] : groups) {
    nlohmann::json s = summary(rs);
    const int n = static_cast<int>(rs.size()) / episodes;
    row_out(std::to_string(n) + " random " + g + " world" + (n == 1 ? "" : "s"), s);
    s["layout"] = g;
    s["worlds"] = n;
    per_group.push_back(std::move(s));
  }
  const nlohmann::json overall = summary(all);
  if (suite) row_out("all " + std::to_string(worlds.size()) + (random ? " random" : "") + " worlds", overall);
  if (out_dir.empty()) return 0;
  fs::create_directories(out_dir);
  nlohmann::json j = settings;
  fs::path file;
  if (suite) {
    j["suite"] = header["suite_dir"];
    j["episodes_per_world"] = episodes;
    j["overall"] = overall;
    if (random) {
      j["random"] = header["random"];
      j["layouts"] = per_group;
    }
    j["worlds"] = per_world;
    file = fs::path(out_dir) / "suite.json";
  } else {
    j.update(per_world[0]);
    file = fs::path(out_dir) / "eval.json";
  }
  std::ofstream f(file);
  f << j.dump(2) << '\n';
  if (!f) {
    std::cerr << "activeslam_eval: cannot write " << file.string() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_eval: many jittered episodes of each world, the full stack each"};
  std::vector<std::string> world_args, merge_files;
  std::string suite_dir, out_dir, failures_dir, shard_text;
  int episodes = 100, workers = 2;
  std::uint64_t seed = 1;
  sim::JitterParams jitter;
  node::NavParams nav;
  app::NavOptions nav_options;
  int random_worlds = 0;
  std::uint64_t random_seed_base = 1ULL << 62;
  sim::RandomWorldParams random_params;
  random_params.layout = sim::WorldLayout::kMix;
  auto* world_opt = cli.add_option("--world", world_args, "world file, or a name in worlds/ (repeatable)");
  auto* suite_opt = cli.add_option("--suite", suite_dir, "every *.yaml in this directory (e.g. worlds/benchmark)")
      ->excludes(world_opt);
  auto* random_opt =
      cli.add_option("--random", random_worlds,
                     "N random worlds of the generator (--layout; world seeds from --random-seed-base "
                     "on), as activeslam_worldgen writes them, not jittered; one episode each "
                     "unless --episodes")
          ->check(CLI::Range(1, 100000))->excludes(world_opt)->excludes(suite_opt);
  cli.add_option("--random-seed-base", random_seed_base,
                 "first random world's seed: the held-out test worlds start at 2^62, validation at "
                 "2^61, training stays below")
      ->capture_default_str()->needs(random_opt);
  app::add_enum_option(cli, "--layout", random_params.layout, sim::kWorldLayoutNames, "random worlds' layout")
      ->needs(random_opt);
  auto* episodes_opt =
      cli.add_option("--episodes", episodes, "episodes per world")->capture_default_str()->check(CLI::Range(1, 100000));
  cli.add_option("--seed", seed, "seeds the jitter and every episode")->capture_default_str();
  cli.add_option("--workers", workers, "worker processes")->capture_default_str()->check(CLI::Range(1, 64));
  cli.add_option("--jitter-m", jitter.obstacle_m, "obstacle jitter per axis, m")->capture_default_str();
  cli.add_option("--jitter-start-goal-m", jitter.start_goal_m, "start and goal jitter per axis, m")
      ->capture_default_str();
  cli.add_option("--out", out_dir,
                 "write eval.json (one world) or suite.json (a suite) here, or with --shard "
                 "shard_K_of_N.json (default: print only)");
  cli.add_option("--save-failures", failures_dir,
                 "write the world of every episode that missed the goal here, with the "
                 "activeslam_run command that replays it (in the json's per_episode)");
  auto* shard_opt = cli.add_option("--shard", shard_text,
                                   "run shard K/N only: the tasks (world, episode) numbered t with "
                                   "t % N == K; needs --out");
  cli.add_option("--merge", merge_files,
                 "run nothing: merge the shard files of one run (every K of N) into the result "
                 "of the unsplit run")
      ->excludes(world_opt)->excludes(suite_opt)->excludes(shard_opt)->excludes(random_opt);
  nav_options.add_to(cli, nav, /*with_seed=*/false);
  double coverage_target = 0.0;
  cli.add_option("--coverage-target", coverage_target,
                 "explore: also end an episode once the map covers this fraction of the reachable "
                 "free area (default: when no reachable frontier is left)")
      ->check(CLI::Range(0.0, 1.0));
  // Hidden: set only on the worker processes this program spawns (below).
  int worker_index = -1;
  std::string worker_dir;
  cli.add_option("--worker", worker_index)->group("")->check(CLI::Range(0, 63));
  cli.add_option("--worker-dir", worker_dir)->group("");
  CLI11_PARSE(cli, argc, argv);
  if (worker_index >= 0 && (worker_dir.empty() || worker_index >= workers)) {
    std::cerr << "activeslam_eval: --worker is for the worker processes it starts itself\n";
    return 2;
  }
  if (!merge_files.empty()) {
    try {
      const auto m = report::merge_shards("activeslam_eval", merge_files);
      return report_results(m.header, m.rows, out_dir);
    } catch (const std::exception& e) {
      std::cerr << "activeslam_eval: --merge: " << e.what() << '\n';
      return 2;
    }
  }
  report::ShardSpec shard;
  if (!shard_text.empty()) {
    try {
      shard = report::parse_shard(shard_text);
    } catch (const std::exception& e) {
      std::cerr << "activeslam_eval: --shard: " << e.what() << '\n';
      return 2;
    }
    if (out_dir.empty()) {
      std::cerr << "activeslam_eval: --shard " << shard_text << " needs --out DIR for its shard file\n";
      return 2;
    }
  }
  if (!suite_dir.empty()) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(suite_dir, ec))
      if (e.path().extension() == ".yaml") world_args.push_back(e.path().string());
    if (ec) {
      std::cerr << "activeslam_eval: --suite " << suite_dir << ": " << ec.message() << '\n';
      return 2;
    }
    if (world_args.empty()) {
      std::cerr << "activeslam_eval: --suite " << suite_dir << ": no *.yaml world files\n";
      return 2;
    }
    std::sort(world_args.begin(), world_args.end());
  }
  if (world_args.empty() && random_worlds == 0) {
    std::cerr << "activeslam_eval: give --world (one or more), --suite DIR or --random N\n";
    return 2;
  }
  const bool suite = world_args.size() > 1 || !suite_dir.empty() || random_worlds > 0;
  std::vector<sim::WorldSpec> worlds;
  std::vector<std::uint64_t> world_seeds;  // of the random worlds, which come first
  if (random_worlds > 0) {
    if (episodes_opt->count() == 0) episodes = 1;
    jitter = {0.0, 0.0, 0.0};
    for (int i = 0; i < random_worlds; ++i) {
      const std::uint64_t s = random_seed_base + static_cast<std::uint64_t>(i);
      try {
        worlds.push_back(sim::generate_random_world(random_params, s));
      } catch (const std::exception& e) {
        std::cerr << "activeslam_eval: --random: " << e.what() << '\n';
        return 2;
      }
      worlds.back().source = "activeslam_worldgen --layout " + std::string(sim::to_string(random_params.layout)) +
                             " --seed " + std::to_string(s);
      world_seeds.push_back(s);
    }
  }
  for (const auto& a : world_args) {
    const auto w = app::load_world_or_report(a, "activeslam_eval");
    if (!w) return 2;
    for (const auto& other : worlds)
      if (other.name == w->name) {
        std::cerr << "activeslam_eval: two worlds named '" << w->name << "' (" << other.source
                  << ", " << w->source << ")\n";
        return 2;
      }
    worlds.push_back(*w);
  }
  if (!nav_options.apply(nav, "activeslam_eval")) return 2;
  const bool explore = nav.planner.mode == nav::PlannerMode::kExplore;
  for (const auto& w : worlds)
    if (!explore && !w.has_goal) {
      std::cerr << "activeslam_eval: invalid world: " << w.source << ": goal: missing, and --mode "
                << nav::to_string(nav.planner.mode) << " drives to it (--mode explore needs none)\n";
      return 2;
    }
  for (const auto& w : worlds) {
    try {
      sim::jitter_world(w, jitter, seed);
    } catch (const std::exception& e) {
      std::cerr << "activeslam_eval: " << e.what() << '\n';
      return 2;
    }
  }

  if (!failures_dir.empty()) {
    std::error_code ec;
    fs::create_directories(failures_dir, ec);
    if (ec) {
      std::cerr << "activeslam_eval: --save-failures " << failures_dir << ": " << ec.message() << '\n';
      return 2;
    }
  }
  const nlohmann::json header = {
      {"settings",
       {{"mode", nav::to_string(nav.planner.mode)}, {"sensor", sensors::to_string(nav.planner.sensor)},
        {"estimator", slam::to_string(nav.estimator)}, {"model", nav.planner.model},
        {"explore_strategy", explore ? nlohmann::json(nav::to_string(nav.planner.explore.explorer.strategy)) : nlohmann::json(nullptr)},
        {"explore_drive", explore ? nlohmann::json(nav::to_string(nav.planner.explore.drive)) : nlohmann::json(nullptr)},
        {"explore_config", explore && !nav_options.explore_config.empty() ? nlohmann::json(nav_options.explore_config) : nlohmann::json(nullptr)},
        {"coverage_target", coverage_target},
        {"seed", seed},
        {"jitter", {{"start_goal_m", jitter.start_goal_m}, {"start_yaw_rad", jitter.start_yaw_rad},
                    {"obstacle_m", jitter.obstacle_m}}}}},
      {"suite", suite},
      {"suite_dir", suite_dir},
      {"episodes_per_world", episodes},
      {"random", random_worlds > 0 ? nlohmann::json{{"worlds", random_worlds},
                                                     {"seed_base", random_seed_base},
                                                     {"layout", sim::to_string(random_params.layout)}}
                                   : nlohmann::json(nullptr)},
      {"worlds", [&] {
         nlohmann::json a = nlohmann::json::array();
         for (size_t k = 0; k < worlds.size(); ++k) {
           const auto& w = worlds[k];
           a.push_back({{"name", w.name}, {"description", w.description}, {"file", w.source}});
           if (k < world_seeds.size())
             a.back()["group"] = sim::to_string(sim::layout_of(random_params, world_seeds[k]));
         }
         return a;
       }()}};
  // One task per (world, episode); episode i of a world has the same seed in a suite as alone.
  const int tasks = static_cast<int>(worlds.size()) * episodes;
  std::vector<int> mine;
  for (int t = 0; t < tasks; ++t)
    if (shard.contains(t)) mine.push_back(t);
  const int n_mine = static_cast<int>(mine.size());
  if (worker_index >= 0) {
    // A worker: this program run afresh by the one below with the same flags, so it has
    // loaded and checked the same worlds; it runs every workers-th task from its index.
    std::ofstream f(fs::path(worker_dir) / (std::to_string(worker_index) + ".jsonl"));
    try {
      for (int j = worker_index; j < n_mine; j += workers) {
        const int t = mine[static_cast<size_t>(j)];
        const auto w = static_cast<size_t>(t / episodes);
        nlohmann::json row = run_one(worlds[w], jitter, nav, nav_options, seed,
                                     w < world_seeds.size() ? std::optional(world_seeds[w]) : std::nullopt, t % episodes,
                                     failures_dir, coverage_target);
        row["task"] = t;
        f << row.dump() << '\n' << std::flush;
        if (worker_index == 0) std::cerr << "\r" << j + 1 << "/" << n_mine << std::flush;
      }
    } catch (const std::exception& e) {
      std::cerr << "\nactiveslam_eval: worker " << worker_index << ": " << e.what() << '\n';
      return 1;
    }
    return f ? 0 : 1;
  }
  const fs::path tmp = fs::temp_directory_path() / ("activeslam_eval_" + std::to_string(getpid()));
  fs::create_directories(tmp);
  // Workers are this program spawned afresh, not forks: a fork of a process that has threads
  // (OpenCV's, MRPT's) can inherit a lock one of them held and wait on it for ever.
  std::vector<pid_t> pids;
  for (int k = 0; k < workers; ++k) {
    std::vector<std::string> args(argv, argv + argc);
    args.insert(args.end(), {"--worker", std::to_string(k), "--worker-dir", tmp.string()});
    std::vector<char*> child_argv;
    for (auto& a : args) child_argv.push_back(a.data());
    child_argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, child_argv.data(), environ);
    if (rc != 0) {
      std::cerr << "activeslam_eval: cannot start a worker: " << std::strerror(rc) << '\n';
      for (pid_t p : pids) waitpid(p, nullptr, 0);
      fs::remove_all(tmp);
      return 1;
    }
    pids.push_back(pid);
  }
  bool ok = true;
  for (pid_t p : pids) {
    int status = 0;
    while (waitpid(p, &status, 0) < 0 && errno == EINTR) {
    }
    ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  std::cerr << '\n';
  std::vector<nlohmann::json> rows(static_cast<size_t>(tasks));
  for (int k = 0; k < workers; ++k) {
    std::ifstream f(tmp / (std::to_string(k) + ".jsonl"));
    for (std::string line; std::getline(f, line);) {
      auto j = nlohmann::json::parse(line);
      const auto t = j["task"].get<size_t>();
      j.erase("task");
      rows[t] = std::move(j);
    }
  }
  fs::remove_all(tmp);
  if (!ok) {
    std::cerr << "activeslam_eval: a worker failed\n";
    return 1;
  }
  if (!shard_text.empty()) {
    std::vector<nlohmann::json> shard_rows;  // in task order: `mine` is
    for (const int t : mine) {
      shard_rows.push_back(std::move(rows[static_cast<size_t>(t)]));
      shard_rows.back()["task"] = t;
    }
    const fs::path file = fs::path(out_dir) / ("shard_" + std::to_string(shard.index) + "_of_" +
                                                std::to_string(shard.count) + ".json");
    try {
      fs::create_directories(out_dir);
      report::write_shard(file.string(), "activeslam_eval", shard, tasks, header, std::move(shard_rows));
    } catch (const std::exception& e) {
      std::cerr << "activeslam_eval: " << e.what() << '\n';
      return 1;
    }
    std::cout << "shard " << shard.index << "/" << shard.count << ": " << n_mine << " of " << tasks
              << " tasks -> " << file.string() << '\n';
    return 0;
  }
  return report_results(header, rows, out_dir);
}
