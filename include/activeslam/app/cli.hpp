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

#include "activeslam/app/nav_node.hpp"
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

/// Adds --estimator and --slam-config (and --seed unless `with_seed` is false) for `params`.
struct NavOptions {
  std::string slam_config;
  void add_to(CLI::App& cli, NavParams& params, bool with_seed = true) {
    if (with_seed)
      cli.add_option("--seed", params.seed, "seed of the particle filter")->capture_default_str();
    cli.add_option("--estimator", params.estimator, "rbpf (FastSLAM) or dead_reckoning")
        ->check(CLI::IsMember({"rbpf", "dead_reckoning"}))
        ->capture_default_str();
    cli.add_option("--slam-config", slam_config,
                   "particle filter settings (YAML; docs/slam.yaml lists every key)");
    // The command-line default: the best mode on the evaluation (README, the headline table).
    params.planner.mode = "d3qn";
    cli.add_option("--mode", params.planner.mode,
                   "planner: d3qn (the goal-directed D3QN), hybrid (A* path + the paper-reward "
                   "D3QN near obstacles), classical (A* + DWA) or goal_seeker (reactive)")
        ->check(CLI::IsMember({"d3qn", "hybrid", "classical", "goal_seeker"}))
        ->capture_default_str();
    cli.add_option("--model", params.planner.model,
                   "network: models/NAME.onnx, its card, or NAME (default d3qn_goal for d3qn, "
                   "d3qn_avoid for hybrid)");
    cli.add_option("--sensor", params.planner.sensor,
                   "what the planner's obstacles come from: lidar, or camera (depth predicted "
                   "from RGB by the FCRN, its pseudo-scan fed to a camera-trained D3QN; d3qn "
                   "mode only; SLAM keeps the lidar)")
        ->check(CLI::IsMember({"lidar", "camera"}))
        ->capture_default_str();
    cli.add_option("--depth-model", params.depth_model,
                   "camera: the depth network, models/NAME.onnx, its card, or NAME")
        ->capture_default_str();
    cli.add_option("--hybrid-avoid-m", params.planner.hybrid.avoid_distance_m,
                   "hybrid: an obstacle this close ahead hands over to the D3QN, m")
        ->capture_default_str()->check(CLI::PositiveNumber);
  }
  /// Layers the --slam-config file over params.slam. Prints "<tool>: invalid SLAM settings:
  /// ..." and returns false when it cannot be used.
  /// Also loads the planner once (its model), printing "<tool>: cannot use the planner: ..."
  /// and returning false for a missing, corrupt or mismatched model.
  bool apply(NavParams& params, const char* tool) const {
    if (!slam_config.empty()) {
      try {
        params.slam = slam::load_rbpf_params(slam_config, params.slam);
      } catch (const ConfigError& e) {
        std::cerr << tool << ": invalid SLAM settings: " << e.what() << '\n';
        return false;
      }
    }
    try {
      nav::make_planner(params.planner);
    } catch (const std::exception& e) {
      std::cerr << tool << ": cannot use the planner (--mode " << params.planner.mode
                << (params.planner.sensor == "camera" ? ", --sensor camera" : "") << "): " << e.what() << '\n';
      return false;
    }
    if (params.planner.sensor == "camera") {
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
};

}  // namespace activeslam::app
