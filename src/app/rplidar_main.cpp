// activeslam_rplidar: the RPLIDAR A2's driver for the LCM contract (docs/turtlebot2.md).
// Stops any scan in progress, checks the device's health (an error: RESET, then once more),
// reads its info, starts the motor, runs the standard SCAN and publishes each revolution as
// a laser_scan_t on SCAN (counter-clockwise, REP-117). Lost sync bytes and dropped nodes are
// counted and skipped; a stream that goes quiet is restarted; a device that fails is
// reopened; the motor is stopped on exit.

#include <CLI/CLI.hpp>

#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "activeslam/bus/bus.hpp"
#include "activeslam/common/config_error.hpp"
#include "activeslam/drivers/drivers_config.hpp"
#include "activeslam/drivers/rplidar_protocol.hpp"
#include "activeslam/drivers/scan_assembler.hpp"
#include "activeslam/drivers/serial_port.hpp"

using namespace activeslam;
namespace rp = drivers::rplidar;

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
void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::microseconds(static_cast<std::int64_t>(s * 1e6))); }

// A device that answers wrongly or not at all: reopened, as an unplugged one.
struct DeviceFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A device that reports itself broken: the driver exits.
struct DeviceBroken : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Lidar {
 public:
  Lidar(const drivers::RplidarConfig& cfg, const std::string& device, bool quiet)
      : cfg_(cfg), device_(device), quiet_(quiet), assembler_(cfg.scan) {}

  // Opens the device and starts scanning. Throws SerialError, DeviceFault or DeviceBroken.
  void start() {
    port_ = std::make_unique<drivers::SerialPort>(device_, cfg_.baud);
    port_->set_dtr(false);  // the A2's USB adapter: DTR low lets the motor run
    request(rp::encode_request(rp::kCmdStop));
    sleep_s(0.01);
    port_->flush_input();
    parser_.reset();
    assembler_.reset();
    rp::DeviceHealth h = health();
    if (h.status == rp::HealthStatus::kError) {
      std::cerr << "activeslam_rplidar: health: error, code 0x" << std::hex << h.error_code << std::dec
                << "; RESET and trying again\n";
      request(rp::encode_request(rp::kCmdReset));
      sleep_s(1.0);
      port_->flush_input();
      parser_.reset();
      h = health();
      if (h.status == rp::HealthStatus::kError)
        throw DeviceBroken("the device reports an error (code 0x" + to_hex(h.error_code) +
                           ") after RESET: power-cycle it");
    }
    if (h.status == rp::HealthStatus::kWarning)
      std::cerr << "activeslam_rplidar: health: warning, code 0x" << std::hex << h.error_code << std::dec << '\n';
    if (auto info = wait_for(rp::Response::Kind::kInfo, rp::encode_request(rp::kCmdGetInfo), 1.0)) {
      if (!quiet_)
        std::cerr << "activeslam_rplidar: " << device_ << ": model " << int(info->info.model) << ", firmware "
                  << int(info->info.firmware_major) << '.' << int(info->info.firmware_minor) << ", hardware "
                  << int(info->info.hardware) << ", serial " << info->info.serial_hex() << ", health "
                  << (h.status == rp::HealthStatus::kGood ? "good" : "warning") << '\n';
    } else {
      throw DeviceFault("no answer to GET_INFO");
    }
    request(rp::encode_set_motor_pwm(cfg_.motor_pwm));
    sleep_s(cfg_.spin_up_s);
    start_scan();
  }

  void start_scan() {
    request(rp::encode_request(rp::kCmdScan));
    last_node_us_ = mono_us();
    assembler_.reset();
  }

  // Stops the scan and the motor; errors are ignored (the device may be gone).
  void stop() noexcept {
    if (!port_) return;
    try {
      request(rp::encode_request(rp::kCmdStop));
      sleep_s(0.002);
      request(rp::encode_set_motor_pwm(0));
      port_->set_dtr(true);
    } catch (const std::exception&) {
    }
  }
  void close() { port_.reset(); }
  bool open() const { return static_cast<bool>(port_); }

  // Reads what is there and returns the revolutions it completes. Throws SerialError.
  void pump(int timeout_ms, std::vector<drivers::Revolution>& out) {
    if (!port_->wait_readable(timeout_ms)) return;
    const std::size_t n = port_->read_some(buf_, sizeof buf_);
    const std::int64_t t = wall_us();
    responses_.clear();
    parser_.feed(buf_, n, responses_);
    for (const auto& r : responses_) {
      if (r.kind != rp::Response::Kind::kNode) continue;
      last_node_us_ = mono_us();
      if (auto rev = assembler_.add(r.node, t)) out.push_back(std::move(*rev));
    }
  }
  std::int64_t since_last_node_us() const { return mono_us() - last_node_us_; }
  const rp::ParserStats& parser_stats() const { return parser_.stats(); }
  const drivers::AssemblerStats& assembler_stats() const { return assembler_.stats(); }

 private:
  static std::string to_hex(unsigned v) {
    char b[16];
    std::snprintf(b, sizeof b, "%X", v);
    return b;
  }
  void request(const std::vector<std::uint8_t>& bytes) { port_->write_all(bytes.data(), bytes.size()); }

  rp::DeviceHealth health() {
    auto r = wait_for(rp::Response::Kind::kHealth, rp::encode_request(rp::kCmdGetHealth), 1.0);
    if (!r) throw DeviceFault("no answer to GET_HEALTH");
    return r->health;
  }

  std::optional<rp::Response> wait_for(rp::Response::Kind kind, const std::vector<std::uint8_t>& req, double timeout_s) {
    request(req);
    const std::int64_t until = mono_us() + static_cast<std::int64_t>(timeout_s * 1e6);
    while (mono_us() < until && !g_stop) {
      if (!port_->wait_readable(10)) continue;
      const std::size_t n = port_->read_some(buf_, sizeof buf_);
      responses_.clear();
      parser_.feed(buf_, n, responses_);
      for (const auto& r : responses_)
        if (r.kind == kind) return r;
    }
    return std::nullopt;
  }

  drivers::RplidarConfig cfg_;
  std::string device_;
  bool quiet_;
  std::unique_ptr<drivers::SerialPort> port_;
  rp::ResponseParser parser_;
  drivers::ScanAssembler assembler_;
  std::vector<rp::Response> responses_;
  std::uint8_t buf_[8192];
  std::int64_t last_node_us_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_rplidar: the RPLIDAR A2 over serial, publishing SCAN"};
  std::string device, url, config_path;
  double max_s = 0;
  bool quiet = false;
  cli.add_option("--device", device, "serial device of the lidar (overrides rplidar.device; /dev/rplidar)");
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
      std::cerr << "activeslam_rplidar: invalid configuration: " << e.what() << '\n';
      return 2;
    }
  }
  const drivers::RplidarConfig& rc = cfg.rplidar;
  if (device.empty()) device = rc.device;
  if (url.empty()) url = cfg.lcm_url.empty() ? bus::default_lcm_url() : cfg.lcm_url;
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  std::signal(SIGPIPE, SIG_IGN);

  int rc_exit = 0;
  std::uint64_t published = 0, restarts = 0, reopens = 0;
  try {
    bus::Bus bus(url);
    Lidar lidar(rc, device, quiet);
    const std::int64_t t0 = mono_us();
    std::int64_t next_open = t0;
    bool open_failed_said = false;
    int quiet_restarts = 0;
    std::vector<drivers::Revolution> revs;
    activeslam::laser_scan_t msg;
    msg.frame_id = rc.frame_id;
    msg.range_min_m = rc.scan.range_min_m;
    msg.range_max_m = rc.scan.range_max_m;
    msg.time_increment_s = 0.0;  // beams are stored by angle, not in the order measured
    while (!g_stop) {
      const std::int64_t now = mono_us();
      if (max_s > 0 && (now - t0) * 1e-6 > max_s) break;
      if (!lidar.open()) {
        if (now < next_open) {
          sleep_s(0.01);
          continue;
        }
        try {
          lidar.start();
          std::cerr << "activeslam_rplidar: " << device << " scanning, publishing " << cfg.channels.scan << " on "
                    << url << '\n';
          open_failed_said = false;
          quiet_restarts = 0;
        } catch (const DeviceBroken&) {
          throw;
        } catch (const std::exception& e) {
          if (!open_failed_said)
            std::cerr << "activeslam_rplidar: " << device << ": " << e.what() << "; retrying every "
                      << rc.reconnect_period_s << " s\n";
          open_failed_said = true;
          lidar.stop();
          lidar.close();
          next_open = mono_us() + static_cast<std::int64_t>(rc.reconnect_period_s * 1e6);
          ++reopens;
          continue;
        }
      }
      try {
        revs.clear();
        lidar.pump(5, revs);
        for (auto& rev : revs) {
          msg.utime = rev.utime;
          msg.num_ranges = static_cast<std::int32_t>(rev.ranges_m.size());
          msg.angle_min_rad = rev.angle_min_rad;
          msg.angle_increment_rad = rev.angle_increment_rad;
          msg.scan_time_s = rev.scan_time_s;
          msg.ranges_m = std::move(rev.ranges_m);
          bus.publish(cfg.channels.scan, msg);
          ++published;
          quiet_restarts = 0;
        }
        if (lidar.since_last_node_us() > static_cast<std::int64_t>(rc.scan_timeout_s * 1e6)) {
          if (++quiet_restarts > 2) throw DeviceFault("no scan data after 2 restarts of the scan");
          std::cerr << "activeslam_rplidar: no scan data for " << rc.scan_timeout_s << " s: restarting the scan\n";
          ++restarts;
          lidar.start_scan();
        }
      } catch (const std::exception& e) {
        std::cerr << "activeslam_rplidar: " << e.what() << "; reopening " << device << " every "
                  << rc.reconnect_period_s << " s\n";
        lidar.stop();
        lidar.close();
        next_open = mono_us() + static_cast<std::int64_t>(rc.reconnect_period_s * 1e6);
      }
    }
    lidar.stop();
    const auto& ps = lidar.parser_stats();
    const auto& as = lidar.assembler_stats();
    std::cout << "activeslam_rplidar: " << published << " scans published, " << as.nodes << " nodes, "
              << ps.bad_nodes << " bad nodes, " << ps.skipped_bytes << " bytes skipped, " << as.implausible
              << " nodes out of sequence, " << as.stray_starts << " stray start flags, " << as.partial_dropped
              << " partial revolutions dropped, " << restarts << " scan restarts, " << reopens
              << " failed opens; motor stopped\n";
  } catch (const DeviceBroken& e) {
    std::cerr << "activeslam_rplidar: " << device << ": " << e.what() << '\n';
    rc_exit = 1;
  } catch (const std::exception& e) {
    std::cerr << "activeslam_rplidar: " << e.what() << '\n';
    rc_exit = 1;
  }
  return rc_exit;
}
