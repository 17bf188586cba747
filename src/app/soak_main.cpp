// activeslam_soak: a soak benchmark of the full stack. Episodes of activeslam_run (simulator,
// FastSLAM, planner, in-process LCM bus in lock-step) back to back in one process over the
// paper worlds, worlds/benchmark and seeded random worlds, for --steps control steps; resident
// memory sampled along the way and every episode's SLAM grid measured against its world
// (node::Soak). Writes the json (results/soak.json) and prints a summary.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <unistd.h>

#include "activeslam/app/cli.hpp"
#include "activeslam/node/soak.hpp"
#include "activeslam/sim/world_io.hpp"

namespace fs = std::filesystem;
using namespace activeslam;

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_soak: the full stack for many steps over varied worlds, watching "
               "resident memory and the SLAM grid's size"};
  node::SoakParams p;
  std::vector<std::string> world_args, suite_dirs;
  std::string out, commit = "unknown", machine = "unknown";
  bool quiet = false;
  node::NavParams nav;
  app::NavOptions nav_options;
  nav_options.add_to(cli, nav, /*with_seed=*/false);  // --seed seeds the whole soak
  cli.add_option("--steps", p.steps, "control steps in all (one SCAN and one CMD_VEL each)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  cli.add_option("--seed", p.seed, "seeds every episode and every random world")->capture_default_str();
  cli.add_option("--out", out, "write the json here (default: print only)");
  cli.add_option("--world", world_args, "world file or name in worlds/ (repeatable; default: the "
                                        "paper worlds and worlds/benchmark)");
  cli.add_option("--suite", suite_dirs, "every *.yaml in this directory (repeatable)");
  cli.add_option("--random-every", p.random_every,
                 "every N-th episode is a random world (1: all, 0: none)")
      ->capture_default_str()->check(CLI::Range(0, 1000000));
  app::add_enum_option(cli, "--layout", p.random.layout, sim::kWorldLayoutNames, "random worlds' layout");
  cli.add_option("--sample-every", p.sample_every_steps, "sample resident memory this often, steps")
      ->capture_default_str();
  cli.add_option("--max-wall-s", p.max_wall_s,
                 "start no episode after this many seconds; the json says how many steps ran "
                 "(default: no limit)")->check(CLI::NonNegativeNumber);
  cli.add_option("--commit", commit, "stamp: git rev-parse --short HEAD");
  cli.add_option("--machine", machine, "stamp: <CPU model name>, <nproc> cores");
  cli.add_flag("--quiet", quiet, "no progress line");
  CLI11_PARSE(cli, argc, argv);

  if (world_args.empty() && suite_dirs.empty()) {
    world_args = {"two_static", "four_static", "dynamic"};
    try {
      suite_dirs = {(fs::path(sim::resolve_world_path("four_static")).parent_path() / "benchmark").string()};
    } catch (const std::exception& e) {
      std::cerr << "activeslam_soak: " << e.what() << '\n';
      return 2;
    }
  }
  for (const auto& d : suite_dirs) {
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(d, ec))
      if (e.path().extension() == ".yaml") files.push_back(e.path().string());
    if (ec || files.empty()) {
      std::cerr << "activeslam_soak: --suite " << d << ": " << (ec ? ec.message() : "no *.yaml world files") << '\n';
      return 2;
    }
    std::sort(files.begin(), files.end());
    world_args.insert(world_args.end(), files.begin(), files.end());
  }
  if (!nav_options.apply(nav, "activeslam_soak")) return 2;
  std::vector<sim::WorldSpec> worlds;
  for (const auto& a : world_args) {
    const auto w = app::load_world_or_report(a, "activeslam_soak");
    if (!w) return 2;
    worlds.push_back(*w);
  }

  const bool tty = isatty(STDERR_FILENO);
  node::SoakResult r;
  try {
    const node::Soak soak(p, worlds, [&](const sim::WorldSpec& w) { return nav_options.for_world(w, nav); });
    r = soak.run([&](const node::SoakEpisode& e, std::uint64_t steps) {
      if (quiet) return;
      std::fprintf(stderr, "%sepisode %5d  %-40s %-9s steps %9llu/%llu  rss %7.1f MiB%s",
                   tty ? "\r" : "", e.index, e.world.c_str(), e.outcome.c_str(),
                   static_cast<unsigned long long>(steps), static_cast<unsigned long long>(p.steps),
                   static_cast<double>(e.rss_bytes) / (1 << 20), tty ? "" : "\n");
    });
  } catch (const std::exception& e) {
    std::cerr << "\nactiveslam_soak: " << e.what() << '\n';
    return 1;
  }
  if (!quiet && tty) std::fprintf(stderr, "\n");

  const nlohmann::json j = node::to_json(r, p, {{"commit", commit}, {"machine", machine}});
  if (!out.empty()) {
    std::error_code ec;
    if (fs::path(out).has_parent_path()) fs::create_directories(fs::path(out).parent_path(), ec);
    std::ofstream f(out);
    f << j.dump(2) << '\n';
    if (!f) {
      std::cerr << "activeslam_soak: cannot write " << out << '\n';
      return 1;
    }
  }
  const auto pass = [](const nlohmann::json& b) { return b["pass"].get<bool>() ? "pass" : "FAIL"; };
  std::cout << std::fixed << std::setprecision(1) << "activeslam_soak: " << r.steps << " steps, "
            << r.episodes.size() << " episodes, " << r.wall_s << " s wall ("
            << j["steps_per_s"].get<double>() << " steps/s)"
            << (r.stopped_by_wall_limit ? ", stopped by --max-wall-s before --steps" : "") << "\n"
            << "resident memory: start " << j["rss_start_mib"].get<double>() << " MiB, middle "
            << j["rss_middle_mib"].get<double>() << " MiB, end " << j["rss_end_mib"].get<double>()
            << " MiB, peak " << j["rss_peak_mib"].get<double>() << " MiB; middle to end "
            << std::showpos << 100.0 * r.rss_middle_to_end_fraction << std::noshowpos << "% ("
            << pass(j["bars"]["rss_flat"]) << ", limit " << 100.0 * p.rss_flat_fraction << "%)\n"
            << std::setprecision(2) << "SLAM grid: mapped side at most " << r.max_mapped_over_world
            << "x its world's (" << pass(j["bars"]["grid_within_world"]) << "), allocated at most "
            << r.max_allocated_over_world << "x (" << pass(j["bars"]["allocated_grid_within_world"])
            << "); largest grid " << j["grid_max_side_m"].get<double>() << " m ("
            << j["grid_max_side_cells"] << " cells), largest world " << j["world_max_side_m"].get<double>()
            << " m\n";
  return 0;
}
