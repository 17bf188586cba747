// activeslam_kobuki: the Kobuki base's driver for the LCM contract (docs/turtlebot2.md).
// Reads the base's feedback over serial, answers each SCAN with ODOM at the scan's utime
// (odometry interpolated to it), turns CMD_VEL into base control commands, and stops the base
// when no CMD_VEL arrived for cmd_timeout_s, on a bumper, cliff or wheel-drop event (also
// sent as EVENT), on SIGINT/SIGTERM and when the device fails (which it then reopens).

#include <CLI/CLI.hpp>

#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>

#include "activeslam/bus/bus.hpp"
#include "activeslam/bus/messages.hpp"
#include "activeslam/common/config_error.hpp"
#include "activeslam/drivers/drivers_config.hpp"
#include "activeslam/drivers/kobuki_protocol.hpp"
#include "activeslam/drivers/serial_port.hpp"

using namespace activeslam;
namespace kob = drivers::kobuki;

namespace {

volatile std::sig_atomic_t g_stop = 0;

std::int64_t wall_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}
std::int64_t mono_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

activeslam::odometry_t to_msg(const drivers::OdomSample& o) {
  return bus::to_lcm(sensors::OdometryReading{o.utime, {o.x_m, o.y_m, o.yaw_rad}, o.v_mps, o.omega_radps});
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_kobuki: the Kobuki base over serial, publishing the LCM contract"};
  std::string device, url, config_path;
  double max_s = 0;
  bool quiet = false;
  cli.add_option("--device", device, "serial device of the base (overrides kobuki.device; /dev/kobuki)");
  cli.add_option("--lcm-url", url, "LCM URL (overrides lcm_url; default LCM's own)");
  cli.add_option("--config", config_path, "drivers' settings (docs/turtlebot2.yaml lists every key)");
  cli.add_option("--max-s", max_s, "exit after this many seconds (0: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("--quiet", quiet, "only errors and faults on stderr");
  CLI11_PARSE(cli, argc, argv);

  drivers::DriversConfig cfg;
  if (!config_path.empty()) {
    try {
      cfg = drivers::load_drivers_config(config_path);
    } catch (const ConfigError& e) {
      std::cerr << "activeslam_kobuki: invalid configuration: " << e.what() << '\n';
      return 2;
    }
  }
  const drivers::KobukiConfig& kc = cfg.kobuki;
  if (device.empty()) device = kc.device;
  if (url.empty()) url = cfg.lcm_url.empty() ? bus::default_lcm_url() : cfg.lcm_url;
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  std::signal(SIGPIPE, SIG_IGN);

  try {
    bus::Bus bus(url);
    drivers::KobukiBase base(kc.base);
    kob::FeedbackParser parser;
    std::unique_ptr<drivers::SerialPort> port;
    std::uint64_t unpaired_warned = 0;
    bool stale_said = true;  // nothing to say before the first command

    bus.subscribe<activeslam::velocity_command_t>(cfg.channels.cmd_vel, [&](const activeslam::velocity_command_t& m) {
      base.set_command(m.v_mps, m.omega_radps, mono_us());
      if (stale_said && !quiet) std::cerr << "activeslam_kobuki: CMD_VEL: receiving\n";
      stale_said = false;
    });
    if (kc.odom_publish == drivers::OdomPublish::kWithScan)
      bus.subscribe<activeslam::laser_scan_t>(cfg.channels.scan, [&](const activeslam::laser_scan_t& m) {
        if (auto o = base.odometry_at(m.utime)) {
          bus.publish(cfg.channels.odom, to_msg(*o));
        } else if (unpaired_warned++ < 5 || unpaired_warned % 1000 == 0) {
          std::cerr << "activeslam_kobuki: SCAN at utime " << m.utime
                    << " is outside the odometry kept (no feedback from the base?): no ODOM for it ("
                    << base.stats().unpaired << " so far)\n";
        }
      });

    auto send = [&](const kob::BaseControl& c) {
      if (!port) return;
      const auto bytes = kob::encode_base_control(c);
      port->write_all(bytes.data(), bytes.size());
    };
    auto publish_event = [&](const drivers::HazardEvent& e) {
      activeslam::episode_event_t m;
      m.utime = wall_us();
      m.step = static_cast<std::int32_t>(base.stats().packets & 0x7FFFFFFF);
      m.type = !e.active ? activeslam::episode_event_t::RESUMED
               : e.hazard == drivers::Hazard::kBumper ? activeslam::episode_event_t::COLLISION
                                                       : activeslam::episode_event_t::EMERGENCY_STOP;
      m.seed = 0;
      m.world = "kobuki";
      m.detail = e.detail;
      bus.publish(cfg.channels.event, m);
      std::cerr << "activeslam_kobuki: " << e.detail << (e.active ? ": stopping" : "") << '\n';
    };
    auto lose = [&](const std::string& why) {
      std::cerr << "activeslam_kobuki: " << why << "; stopping the base and reopening " << device << " every "
                << kc.reconnect_period_s << " s\n";
      try {
        send({});
      } catch (const drivers::SerialError&) {
      }
      port.reset();
    };

    const std::int64_t t0 = mono_us();
    std::int64_t next_open = t0, last_send = 0, last_packet = t0;
    bool open_failed_said = false;
    std::vector<kob::Feedback> fbs;
    std::vector<drivers::HazardEvent> events;
    std::uint8_t buf[4096];
    drivers::StopReason last_reason = drivers::StopReason::kNoCommand;
    while (!g_stop) {
      const std::int64_t now = mono_us();
      if (max_s > 0 && (now - t0) * 1e-6 > max_s) break;
      if (!port && now >= next_open) {
        try {
          port = std::make_unique<drivers::SerialPort>(device, kc.baud);
          parser.reset();
          base.restart_stream();
          last_packet = now;
          open_failed_said = false;
          std::cerr << "activeslam_kobuki: " << device << " open at " << kc.baud << " baud, on " << url << '\n';
          send({});
        } catch (const drivers::SerialError& e) {
          port.reset();
          if (!open_failed_said)
            std::cerr << "activeslam_kobuki: " << e.what() << "; retrying every " << kc.reconnect_period_s << " s\n";
          open_failed_said = true;
          next_open = now + static_cast<std::int64_t>(kc.reconnect_period_s * 1e6);
        }
      }
      if (!port) {
        bus.handle(5);
        continue;
      }
      try {
        if (port->wait_readable(2)) {
          const std::size_t n = port->read_some(buf, sizeof buf);
          fbs.clear();
          parser.feed(buf, n, fbs);
          for (const auto& fb : fbs) {
            const std::int64_t t = wall_us();
            events.clear();
            base.on_feedback(fb, t, events);
            if (fb.basic) last_packet = mono_us();
            bool onset = false;
            for (const auto& e : events) {
              publish_event(e);
              onset = onset || e.active;
            }
            if (onset) {  // the stop goes out with the packet that showed the hazard
              send(base.command(mono_us()));
              last_send = mono_us();
            }
            if (kc.odom_publish == drivers::OdomPublish::kEveryPacket && fb.basic)
              if (auto o = base.latest()) bus.publish(cfg.channels.odom, to_msg(*o));
          }
        }
        const std::int64_t t = mono_us();
        if (t - last_send >= static_cast<std::int64_t>(kc.command_period_s * 1e6)) {
          drivers::StopReason why;
          send(base.command(t, &why));
          last_send = t;
          if (why == drivers::StopReason::kStaleCommand && last_reason != why)
            std::cerr << "activeslam_kobuki: CMD_VEL: none for " << kc.base.cmd_timeout_s << " s, stopping\n";
          if (why == drivers::StopReason::kStaleCommand) stale_said = true;
          last_reason = why;
        }
        if (t - last_packet > static_cast<std::int64_t>(kc.feedback_timeout_s * 1e6))
          throw drivers::SerialError("no valid packet from " + device + " for " +
                                     std::to_string(kc.feedback_timeout_s) + " s");
      } catch (const drivers::SerialError& e) {
        lose(e.what());
        next_open = mono_us() + static_cast<std::int64_t>(kc.reconnect_period_s * 1e6);
      }
      while (bus.handle(0) > 0) {
      }
    }
    if (port) {
      try {
        for (int k = 0; k < 3; ++k) send({});
      } catch (const drivers::SerialError& e) {
        std::cerr << "activeslam_kobuki: the last stop could not be sent: " << e.what() << '\n';
      }
    }
    const auto& ps = parser.stats();
    const auto& bs = base.stats();
    std::cout << "activeslam_kobuki: " << ps.packets << " packets, " << ps.bad_checksum << " bad checksums, "
              << ps.bad_payload << " bad payloads, " << ps.skipped_bytes << " bytes skipped; " << bs.paired
              << " scans paired, " << bs.unpaired << " unpaired; " << bs.stale_command_stops
              << " stops for a stale CMD_VEL, " << bs.hazard_stops << " hazard stops; base stopped\n";
  } catch (const std::exception& e) {
    std::cerr << "activeslam_kobuki: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
