#pragma once
// What the executables share: the wall clock, a stop flag set by SIGINT and SIGTERM, and
// the --estimator/--slam-config/--seed options of the navigation stack.

#include <CLI/CLI.hpp>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "activeslam/node/episode.hpp"
#include "activeslam/node/nav_node.hpp"
#include "activeslam/sim/world_io.hpp"

namespace activeslam::app {

/// µs since the Unix epoch.
inline std::int64_t wall_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// Set by SIGINT or SIGTERM once install_stop_handlers() ran.
inline volatile std::sig_atomic_t g_stop_requested = 0;
inline void install_stop_handlers() {
  auto on_signal = [](int) { g_stop_requested = 1; };
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

/// Reads a --world argument (resolve_world_path, load_world_file). On a bad world prints
/// "<tool>: invalid world: <file>: <field>: ..." and returns nothing.
inline std::optional<sim::WorldSpec> load_world_or_report(const std::string& arg, const char* tool) {
  try {
    return sim::load_world_file(sim::resolve_world_path(arg));
  } catch (const sim::WorldError& e) {
    std::cerr << tool << ": invalid world: " << e.what() << '\n';
    return std::nullopt;
  }
}

/// An option's value read into an enum through its table of names (common::EnumNames): only
/// the names are accepted, and --help lists them.
template <class E, std::size_t N>
CLI::Option* add_enum_option(CLI::App& cli, const std::string& name, E& value,
                             const common::EnumNames<E, N>& names, const std::string& help) {
  std::vector<std::string> choices;
  for (const auto& [v, n] : names) choices.emplace_back(n);
  return cli.add_option_function<std::string>(
                name, [&value, &names](const std::string& s) { value = common::parse_enum(names, s, "value"); }, help)
      ->check(CLI::IsMember(choices))
      ->default_str(common::enum_name(names, value));
}

/// Adds the navigation stack's options (--estimator, --slam-config, --mode, --model, --sensor,
/// --depth-model, --hybrid-avoid-m, --explore-strategy, --explore-drive, --return-home,
/// --explore-config, and --seed unless `with_seed` is false) for `params`.
struct NavOptions {
  std::string slam_config;
  std::string explore_config;
  CLI::Option* mode_option = nullptr;
  CLI::Option* model_option = nullptr;
  void add_to(CLI::App& cli, node::NavParams& params, bool with_seed = true) {
    if (with_seed)
      cli.add_option("--seed", params.seed, "seed of the particle filter")->capture_default_str();
    add_enum_option(cli, "--estimator", params.estimator, slam::kEstimatorKindNames,
                    "rbpf (FastSLAM) or dead_reckoning");
    cli.add_option("--slam-config", slam_config,
                   "particle filter settings (YAML; docs/slam.yaml lists every key)");
    // The command-line default: the best mode on the benchmark suite (docs/results.md).
    params.planner.mode = nav::kDefaultPlannerMode;
    mode_option = add_enum_option(cli, "--mode", params.planner.mode, nav::kPlannerModeNames,
                    "planner: classical (A* + DWA that watches the people it tracks), d3qn (the "
                    "goal-directed D3QN), hybrid (A* path + the paper-reward D3QN near "
                    "obstacles), goal_seeker (reactive) or explore (no goal: maps the world by "
                    "itself, docs/exploration.md); without --mode, --model or --sensor "
                    "camera ask for d3qn");
    model_option = cli.add_option("--model", params.planner.model,
                   "network: models/NAME.onnx, its card, or NAME (default d3qn_goal for d3qn, "
                   "d3qn_avoid for hybrid)");
    add_enum_option(cli, "--sensor", params.planner.sensor, sensors::kSensorKindNames,
                    "what the planner's obstacles come from: lidar, or camera (depth predicted "
                    "from RGB by the FCRN, its pseudo-scan fed to a camera-trained D3QN; d3qn "
                    "mode only; SLAM keeps the lidar)");
    cli.add_option("--depth-model", params.depth_model,
                   "camera: the depth network, models/NAME.onnx, its card, or NAME")
        ->capture_default_str();
    cli.add_option("--hybrid-avoid-m", params.planner.hybrid.avoid_distance_m,
                   "hybrid: an obstacle this close ahead hands over to the D3QN, m")
        ->capture_default_str()->check(CLI::PositiveNumber);
    add_enum_option(cli, "--explore-strategy", params.planner.explore.explorer.strategy,
                    nav::kExploreStrategyNames,
                    "explore: information (gain - travel - pose uncertainty, loop closures when "
                    "uncertain) or nearest (the closest frontier, explore_lite's behaviour)");
    add_enum_option(cli, "--explore-drive", params.planner.explore.drive, nav::kPlannerModeNames,
                    "explore: the stack that reaches each viewpoint, classical (A* + DWA) or hybrid "
                    "(A* with the learned avoider near obstacles and people)");
    cli.add_flag("--return-home", params.planner.explore.return_home,
                 "explore: drive back to the start once nothing is left to explore");
    cli.add_option("--explore-config", explore_config,
                   "explore: the viewpoint utility's weights and thresholds (YAML; "
                   "docs/explore.yaml lists every key)");
  }
  /// Layers the --slam-config file over params.slam and the --explore-config file over
  /// params.planner.explore.explorer. Prints "<tool>: invalid SLAM settings: ..." (or
  /// explorer settings) and returns false when one cannot be used.
  /// Also loads the planner once (its model), printing "<tool>: cannot use the planner: ..."
  /// and returning false for a missing, corrupt or mismatched model.
  bool apply(node::NavParams& params, const char* tool) const {
    // A network or the camera needs a network to drive: without --mode they ask for d3qn.
    if (mode_option && mode_option->count() == 0 &&
        ((model_option && model_option->count() > 0) || params.planner.sensor == sensors::SensorKind::kCamera))
      params.planner.mode = nav::PlannerMode::kD3qn;
    if (!slam_config.empty()) {
      try {
        params.slam = slam::load_rbpf_params(slam_config, params.slam);
      } catch (const ConfigError& e) {
        std::cerr << tool << ": invalid SLAM settings: " << e.what() << '\n';
        return false;
      }
    }
    if (!explore_config.empty()) {
      try {
        params.planner.explore.explorer = nav::load_explorer_params(explore_config, params.planner.explore.explorer);
      } catch (const ConfigError& e) {
        std::cerr << tool << ": invalid explorer settings: " << e.what() << '\n';
        return false;
      }
    }
    try {
      nav::make_planner(params.planner);
    } catch (const std::exception& e) {
      std::cerr << tool << ": cannot use the planner (--mode " << nav::to_string(params.planner.mode)
                << (params.planner.sensor == sensors::SensorKind::kCamera ? ", --sensor camera" : "") << "): "
                << e.what() << '\n';
      return false;
    }
    if (params.planner.sensor == sensors::SensorKind::kCamera) {
      try {
        sensors::DepthNet(params.depth_model).check_camera(sensors::Camera{sensors::CameraParams{}});
      } catch (const std::exception& e) {
        std::cerr << tool << ": cannot use the depth network (--depth-model " << params.depth_model
                  << "): " << e.what() << '\n';
        return false;
      }
    }
    return true;
  }
  /// `chosen` for `world` (node::nav_params_for), the --slam-config file layered over the
  /// world's SLAM settings as it is over the defaults without a world.
  node::NavParams for_world(const sim::WorldSpec& world, const node::NavParams& chosen) const {
    node::NavParams p = node::nav_params_for(world, chosen);
    if (!slam_config.empty()) p.slam = slam::load_rbpf_params(slam_config, p.slam);
    return p;
  }
};

}  // namespace activeslam::app
