// activeslam_export: a run's LCM log as a ROS 2 bag in MCAP (rosbag2's layout), for RViz,
// Foxglove and the ROS tools (docs/ros.md).

#include <CLI/CLI.hpp>

#include <iostream>

#include "activeslam/app/cli.hpp"
#include "activeslam/bus/ros_export.hpp"

using namespace activeslam;

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_export: an LCM log as ROS messages in an MCAP file"};
  std::string log_path, out_path, world_arg;
  bool quiet = false;
  cli.add_option("--log", log_path, "LCM event log (run.lcmlog)")->required();
  cli.add_option("--out", out_path,
                 "MCAP file to write (run.mcap), or a rosbag2 folder (a path not ending in .mcap: "
                 "FOLDER/FOLDER_0.mcap and metadata.yaml)")
      ->required();
  cli.add_option("--world", world_arg,
                 "world the log was recorded in, for the lidar mount (default: the shipped "
                 "worlds' mount)");
  std::size_t chunk_kib = 1024;
  cli.add_option("--chunk-kib", chunk_kib, "MCAP chunk size, KiB")
      ->capture_default_str()->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20));
  cli.add_flag("--quiet", quiet, "print nothing but errors and warnings");
  CLI11_PARSE(cli, argc, argv);

  bus::RosExportParams params;
  params.X_RL = sensors::LidarParams{}.X_RL;
  params.chunk_bytes = chunk_kib * 1024;
  if (!world_arg.empty()) {
    const auto world = app::load_world_or_report(world_arg, "activeslam_export");
    if (!world) return 2;
    params.X_RL = world->lidar.X_RL;
  }
  bus::LogContents log;
  try {
    log = bus::read_log(log_path);
  } catch (const std::exception& e) {
    std::cerr << "activeslam_export: " << e.what() << '\n';
    return 2;
  }
  if (!log.error.empty())
    std::cerr << "activeslam_export: warning: " << log.error << "; exporting what came before\n";
  bus::RosExportReport r;
  try {
    r = bus::export_mcap(log, out_path, params);
  } catch (const std::exception& e) {
    std::cerr << "activeslam_export: " << e.what() << '\n';
    return 1;
  }
  for (const auto& [channel, n] : r.invalid)
    std::cerr << "activeslam_export: warning: " << n << " " << channel
              << " events in " << log_path << " failed the message checks and were left out\n";
  if (!quiet) {
    std::cout << out_path << ":";
    for (const auto& [topic, n] : r.messages) std::cout << ' ' << topic << ' ' << n;
    if (!r.skipped.empty()) {
      std::cout << "; not exported:";
      for (const auto& [channel, n] : r.skipped) std::cout << ' ' << channel << ' ' << n;
    }
    std::cout << '\n';
  }
  return 0;
}
