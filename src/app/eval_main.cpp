// activeslam_eval: N episodes of one world with seeded jitter of start, goal and obstacles,
// each the full stack of activeslam_run (simulator, FastSLAM and the planner over the
// in-process LCM bus); success, collision and timeout rates, SPL, time, path length and ATE.
//
// Workers are processes, not threads: MRPT's particle filter draws from MRPT's one global
// random generator, which two filters in one process would share. Episode i is seeded from
// (seed, i) alone, so the results do not depend on the number of workers.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "activeslam/app/cli.hpp"
#include "activeslam/node/episode.hpp"
#include "activeslam/common/hash.hpp"
#include "activeslam/common/rng.hpp"
#include "activeslam/sim/random_world.hpp"
#include "activeslam/sim/world_io.hpp"

namespace fs = std::filesystem;
using namespace activeslam;

namespace {

nlohmann::json run_one(const sim::WorldSpec& base, const sim::JitterParams& jitter,
                       const node::NavParams& nav_cli, const app::NavOptions& nav_options,
                       std::uint64_t seed, int i,
                       const std::string& failures_dir) {
  const std::uint64_t episode_seed = mix_seed(seed, 1000 + static_cast<std::uint64_t>(i));
  const sim::WorldSpec w = sim::jitter_world(base, jitter, episode_seed);
  node::NavParams nav = nav_options.for_world(w, nav_cli);
  nav.seed = episode_seed;
  node::LockstepOptions o;
  o.nav = nav;
  const node::EpisodeRecord r = node::run_lockstep_episode(w, episode_seed, o);
  // SPL's shortest path: the straight line less the goal tolerance (a lower bound of the
  // free-space geodesic, so SPL here is an upper bound of SPL with the true geodesic).
  const double shortest = std::max(
      0.0, distance({w.robot.start.x, w.robot.start.y}, w.goal.position) - w.goal.tolerance_m);
  std::string replay;
  if (!failures_dir.empty() && r.outcome != sim::Outcome::kGoal) {
    // The jittered world and the episode's seed replay the same run in activeslam_run.
    const fs::path yaml = fs::path(failures_dir) / (base.name + "_episode" + std::to_string(i) + ".yaml");
    std::ofstream f(yaml);
    f << sim::world_to_yaml(w);
    if (!f) throw std::runtime_error("cannot write " + yaml.string());
    replay = "activeslam_run --world " + yaml.string() + " --seed " + std::to_string(episode_seed) +
             " --mode " + nav::to_string(nav.planner.mode) + (nav.planner.model.empty() ? "" : " --model " + nav.planner.model) +
             (nav.planner.mode == nav::PlannerMode::kHybrid ? " --hybrid-avoid-m " + std::to_string(nav.planner.hybrid.avoid_distance_m) : "") +
             (nav.estimator == slam::EstimatorKind::kRbpf ? "" : std::string(" --estimator ") + slam::to_string(nav.estimator)) +
             (nav.planner.sensor == sensors::SensorKind::kLidar ? "" : std::string(" --sensor ") + sensors::to_string(nav.planner.sensor) + " --depth-model " + nav.depth_model);
  }
  return {{"episode", i},
          {"replay", replay},
          {"seed", episode_seed},
          {"outcome", sim::to_string(r.outcome)},
          {"collided_with", r.collided_with},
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_eval: many jittered episodes of one world, the full stack each"};
  std::string world_arg, out_dir, failures_dir;
  int episodes = 100, workers = 2;
  std::uint64_t seed = 1;
  sim::JitterParams jitter;
  node::NavParams nav;
  app::NavOptions nav_options;
  cli.add_option("--world", world_arg, "world file, or a name in worlds/")->required();
  cli.add_option("--episodes", episodes, "episodes")->capture_default_str()->check(CLI::Range(1, 100000));
  cli.add_option("--seed", seed, "seeds the jitter and every episode")->capture_default_str();
  cli.add_option("--workers", workers, "worker processes")->capture_default_str()->check(CLI::Range(1, 64));
  cli.add_option("--jitter-m", jitter.obstacle_m, "obstacle jitter per axis, m")->capture_default_str();
  cli.add_option("--jitter-start-goal-m", jitter.start_goal_m, "start and goal jitter per axis, m")
      ->capture_default_str();
  cli.add_option("--out", out_dir, "write eval.json here (default: print only)");
  cli.add_option("--save-failures", failures_dir,
                 "write the world of every episode that missed the goal here, with the "
                 "activeslam_run command that replays it (in eval.json's per_episode)");
  nav_options.add_to(cli, nav, /*with_seed=*/false);
  CLI11_PARSE(cli, argc, argv);
  const auto base = app::load_world_or_report(world_arg, "activeslam_eval");
  if (!base) return 2;
  if (!nav_options.apply(nav, "activeslam_eval")) return 2;
  try {
    sim::jitter_world(*base, jitter, seed);
  } catch (const std::exception& e) {
    std::cerr << "activeslam_eval: " << e.what() << '\n';
    return 2;
  }

  if (!failures_dir.empty()) {
    std::error_code ec;
    fs::create_directories(failures_dir, ec);
    if (ec) {
      std::cerr << "activeslam_eval: --save-failures " << failures_dir << ": " << ec.message() << '\n';
      return 2;
    }
  }
  const fs::path tmp = fs::temp_directory_path() / ("activeslam_eval_" + std::to_string(getpid()));
  fs::create_directories(tmp);
  std::vector<pid_t> pids;
  for (int k = 0; k < workers; ++k) {
    const pid_t pid = fork();
    if (pid < 0) {
      std::perror("activeslam_eval: fork");
      return 1;
    }
    if (pid == 0) {
      std::ofstream f(tmp / (std::to_string(k) + ".jsonl"));
      try {
        for (int i = k; i < episodes; i += workers) {
          f << run_one(*base, jitter, nav, nav_options, seed, i, failures_dir).dump() << '\n' << std::flush;
          if (k == 0) std::cerr << "\r" << i + 1 << "/" << episodes << std::flush;
        }
      } catch (const std::exception& e) {
        std::cerr << "\nactiveslam_eval: worker " << k << ": " << e.what() << '\n';
        std::_Exit(1);
      }
      std::_Exit(0);
    }
    pids.push_back(pid);
  }
  bool ok = true;
  for (pid_t p : pids) {
    int status = 0;
    waitpid(p, &status, 0);
    ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  std::cerr << '\n';
  std::vector<nlohmann::json> rows(static_cast<size_t>(episodes));
  for (int k = 0; k < workers; ++k) {
    std::ifstream f(tmp / (std::to_string(k) + ".jsonl"));
    for (std::string line; std::getline(f, line);) {
      const auto j = nlohmann::json::parse(line);
      rows[j["episode"].get<size_t>()] = j;
    }
  }
  fs::remove_all(tmp);
  if (!ok) {
    std::cerr << "activeslam_eval: a worker failed\n";
    return 1;
  }

  double goal = 0, coll = 0, timeout = 0, spl = 0, time_s = 0, path = 0, ate = 0, fwd = 0;
  for (const auto& r : rows) {
    const bool success = r["outcome"] == "goal";
    goal += success;
    coll += r["outcome"] == "collision";
    timeout += r["outcome"] == "timeout";
    const double L = r["path_length_m"], S = r["shortest_m"];
    spl += success ? S / std::max(L, S) : 0.0;
    time_s += r["time_s"].get<double>();
    path += L;
    ate += r["ate_rmse_m"].get<double>();
    fwd += r["policy_forward_us_median"].get<double>();
  }
  const double n = episodes;
  const nlohmann::json summary = {
      {"world", base->name}, {"mode", nav::to_string(nav.planner.mode)}, {"sensor", sensors::to_string(nav.planner.sensor)},
      {"estimator", slam::to_string(nav.estimator)},
      {"seed", seed}, {"episodes", episodes},
      {"jitter", {{"start_goal_m", jitter.start_goal_m}, {"start_yaw_rad", jitter.start_yaw_rad},
                  {"obstacle_m", jitter.obstacle_m}}},
      {"success_rate", goal / n}, {"collision_rate", coll / n}, {"timeout_rate", timeout / n},
      {"spl", spl / n}, {"mean_time_s", time_s / n}, {"mean_path_length_m", path / n},
      {"mean_ate_rmse_m", ate / n}, {"mean_policy_forward_us", fwd / n}};
  std::cout << std::fixed << std::setprecision(3) << "| world | mode | episodes | success | collision | timeout | SPL | time s | path m | ATE m |\n"
            << "|---|---|---|---|---|---|---|---|---|---|\n"
            << "| " << base->name << " | " << nav::to_string(nav.planner.mode) << (nav.planner.sensor == sensors::SensorKind::kCamera ? " (camera)" : "") << " | " << episodes << " | "
            << goal / n << " | " << coll / n << " | " << timeout / n << " | " << spl / n << " | "
            << std::setprecision(1) << time_s / n << " | " << std::setprecision(2) << path / n
            << " | " << std::setprecision(3) << ate / n << " |\n";
  if (!out_dir.empty()) {
    fs::create_directories(out_dir);
    nlohmann::json j = summary;
    j["per_episode"] = rows;
    std::ofstream f(fs::path(out_dir) / "eval.json");
    f << j.dump(2) << '\n';
    if (!f) {
      std::cerr << "activeslam_eval: cannot write " << out_dir << "/eval.json\n";
      return 1;
    }
  }
  return 0;
}
