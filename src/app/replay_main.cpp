// activeslam_replay: re-runs the pose estimator and the planner, open-loop, on a recorded
// LCM log (from activeslam_run, activeslam_sim or a robot) and compares what they produce
// with the estimates and commands recorded in it, byte for byte.

#include <CLI/CLI.hpp>

#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "activeslam/app/cli.hpp"
#include "activeslam/node/episode.hpp"
#include "activeslam/node/nav_node.hpp"
#include "activeslam/bus/channels.hpp"
#include "activeslam/bus/log.hpp"
#include "activeslam/sim/world_io.hpp"

using namespace activeslam;
namespace ch = bus::channel;

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_replay: re-run estimation and planning on an LCM log"};
  std::string log_path, world_arg, out_log, mirror_url;
  std::optional<std::uint64_t> seed;
  node::NavParams params;
  app::NavOptions nav_options;
  cli.add_option("--log", log_path, "LCM event log to replay")->required();
  cli.add_option("--world", world_arg,
                 "world the log was recorded in (lidar mount, robot size, noise model)");
  cli.add_option("--out-log", out_log, "write the replayed inputs and new outputs here");
  cli.add_option("--lcm-url", mirror_url,
                 "the replay runs in-process (memq://); also publish its traffic on this URL, "
                 "e.g. to watch it with lcm-spy (default: none)");
  cli.add_option("--seed", seed, "seed of the particle filter (default: the run's, from EVENT)");
  bool print_commands = false;
  cli.add_flag("--print-commands", print_commands,
               "only print every CMD_VEL in the log (log time s, utime, v m/s, omega rad/s) and exit");
  nav_options.add_to(cli, params, /*with_seed=*/false);
  CLI11_PARSE(cli, argc, argv);

  if (!world_arg.empty()) {
    const auto world = app::load_world_or_report(world_arg, "activeslam_replay");
    if (!world) return 2;
    params = node::nav_params_for(*world, params);
  }
  bus::LogContents log;
  try {
    log = bus::read_log(log_path);
  } catch (const std::exception& e) {
    std::cerr << "activeslam_replay: " << e.what() << '\n';
    return 2;
  }
  if (!log.error.empty())
    std::cerr << "activeslam_replay: warning: " << log.error << "; replaying what came before\n";
  if (print_commands) {
    for (const auto& ev : log.events) {
      if (ev.channel != ch::kCmdVel) continue;
      activeslam::velocity_command_t c;
      const std::string bad = bus::decode_checked(ev.data.data(), ev.data.size(), c);
      if (!bad.empty()) {
        std::cerr << "activeslam_replay: CMD_VEL at log time " << ev.timestamp_utime << " skipped: " << bad << '\n';
        continue;
      }
      std::cout << "CMD_VEL " << ev.timestamp_utime / 1000000 << '.' << std::setw(6) << std::setfill('0')
                << ev.timestamp_utime % 1000000 << std::setfill(' ') << ' ' << c.utime << ' ' << c.v_mps
                << ' ' << c.omega_radps << '\n';
    }
    return 0;
  }
  if (!nav_options.apply(params, "activeslam_replay")) return 2;
  if (!seed) {
    // The run's seed travels in its EVENT messages.
    for (const auto& ev : log.events) {
      activeslam::episode_event_t e;
      if (ev.channel == ch::kEvent && bus::decode_checked(ev.data.data(), ev.data.size(), e).empty()) {
        seed = static_cast<std::uint64_t>(e.seed);
        break;
      }
    }
  }
  params.seed = seed.value_or(1);

  const std::set<std::string> inputs{ch::kScan, ch::kOdom, ch::kGoal, ch::kInitialPose, ch::kEvent};
  const std::set<std::string> outputs{ch::kPose, ch::kCmdVel, ch::kPolicy};
  std::map<std::string, std::vector<std::vector<unsigned char>>> recorded, produced;
  try {
    bus::Bus bus(bus::kInProcessUrl);
    std::int64_t clock = 0;
    std::unique_ptr<bus::LogWriter> writer;
    if (!out_log.empty())
      writer = std::make_unique<bus::LogWriter>(bus, out_log, [&clock] { return clock; });
    std::unique_ptr<bus::Bus> mirror;
    if (!mirror_url.empty()) {
      mirror = std::make_unique<bus::Bus>(mirror_url);
      bus.subscribe_raw(".*", [&mirror](const bus::RawMessage& m) {
        mirror->publish_raw(m.channel, m.data, m.size);
      });
    }
    node::NavNode node(bus, params);
    for (const auto& c : outputs)
      bus.subscribe_raw(c, [&produced](const bus::RawMessage& m) {
        const auto* d = static_cast<const unsigned char*>(m.data);
        produced[m.channel].emplace_back(d, d + m.size);
      });
    for (const auto& ev : log.events) {
      if (outputs.count(ev.channel)) recorded[ev.channel].push_back(ev.data);
      if (!inputs.count(ev.channel)) continue;
      clock = ev.timestamp_utime;
      bus.publish_raw(ev.channel, ev.data.data(), ev.data.size());
      bus.handle_pending();
    }
    std::cout << "replayed " << log.events.size() << " events, " << node.ticks()
              << " control steps; " << bus.total_dropped() << " bad messages dropped\n";
  } catch (const std::exception& e) {
    std::cerr << "activeslam_replay: " << e.what() << '\n';
    return 1;
  }

  bool all_same = true, any_recorded = false;
  for (const auto& c : outputs) {
    const auto& r = recorded[c];
    const auto& p = produced[c];
    if (r.empty()) {
      std::cout << c << ": " << p.size() << " produced (none recorded to compare)\n";
      continue;
    }
    any_recorded = true;
    size_t same = 0, first_diff = std::min(r.size(), p.size());
    for (size_t i = 0; i < std::min(r.size(), p.size()); ++i) {
      if (r[i] == p[i]) ++same;
      else if (first_diff == std::min(r.size(), p.size())) first_diff = i;
    }
    const size_t common = std::min(r.size(), p.size());
    // A log cut short may end between an input and the output it caused.
    const bool cut = !log.error.empty() && (p.size() == r.size() + 1 || r.size() == p.size() + 1);
    const bool ok = same == common && (r.size() == p.size() || cut);
    all_same = all_same && ok;
    std::cout << c << ": " << same << " of " << r.size() << " recorded identical, " << p.size()
              << " produced";
    if (!ok) std::cout << " - first difference at message " << first_diff;
    std::cout << '\n';
  }
  if (any_recorded && !all_same) {
    std::cerr << "activeslam_replay: the replay does not reproduce the recorded estimates\n";
    return 3;
  }
  return 0;
}
