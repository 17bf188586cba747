// activeslam_turtlebot_emulator: a Turtlebot2's Kobuki base and RPLIDAR A2 on two
// pseudo-terminals, written from the two protocol documents (wire.hpp), for testing the
// drivers without hardware. The base is the project's simulator (Box2D) driven by the base
// control commands it receives; its feedback (encoder ticks from the true motion, gyro
// angle, bumper) goes out at 50 Hz; the lidar answers STOP, RESET, GET_INFO, GET_HEALTH,
// SET_MOTOR_PWM and SCAN, and streams measurement nodes raycast in the simulated room while
// its motor runs and a scan is on. Faults on demand (--fault KIND@T[:D]): garbage bytes,
// a wrong checksum, a truncated packet, the devices unplugged for D s (the ptys closed and
// new ones linked in their place), the bumper pressed for D s, the lidar reporting an error
// (that a RESET clears, or not).
// Prints the two device paths, then what happened; exit 0 at the goal, 3 on a collision,
// 4 at --max-s, 2 for bad arguments.

#include <CLI/CLI.hpp>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <random>
#include <thread>

#include "activeslam/sim/simulator.hpp"
#include "activeslam/sim/world_io.hpp"
#include "drivers/wire.hpp"

using namespace activeslam;
namespace wire = activeslam::testing::wire;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

volatile std::sig_atomic_t g_stop = 0;

double wall_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
constexpr double kTrack_m = 0.230;
constexpr double kTickToMeter = 0.000085292090497737556558;

// One end of a device: the master side of a pty, linked at `link`.
struct Device {
  std::string link;
  int master = -1, slave = -1;
  std::uint64_t overflow_bytes = 0;  // written while nobody read: dropped, as a full UART would
  void open_pty() {
    termios raw{};
    ::cfmakeraw(&raw);
    char name[256];
    if (::openpty(&master, &slave, name, &raw, nullptr) != 0) throw std::runtime_error("openpty failed");
    ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
    if (!link.empty()) {
      const std::string tmp = link + ".new";
      fs::remove(tmp);
      fs::create_symlink(name, tmp);
      fs::rename(tmp, link);
    }
    std::cout << "emulator: " << link << " -> " << name << std::endl;
  }
  void unplug() {
    if (master >= 0) ::close(master);
    if (slave >= 0) ::close(slave);
    master = slave = -1;
  }
  bool plugged() const { return master >= 0; }
  void write(const wire::Bytes& b) {
    if (!plugged()) return;
    const ssize_t n = ::write(master, b.data(), b.size());
    if (n < static_cast<ssize_t>(b.size())) overflow_bytes += b.size() - static_cast<std::size_t>(n < 0 ? 0 : n);
  }
  // Appends what the driver sent.
  void read(wire::Bytes& in) {
    if (!plugged()) return;
    std::uint8_t buf[1024];
    for (;;) {
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n <= 0) return;
      in.insert(in.end(), buf, buf + n);
    }
  }
};

enum class FaultKind { kGarbage, kChecksum, kTruncate, kUnplug, kBumper, kHealthError, kHealthBroken };
struct Fault {
  FaultKind kind;
  double at_s = 0, for_s = 0;
  bool started = false, ended = false;
};

Fault parse_fault(const std::string& s) {
  const auto at = s.find('@');
  if (at == std::string::npos) throw CLI::ValidationError("--fault", "expected KIND@T[:D], got " + s);
  const std::string kind = s.substr(0, at);
  Fault f;
  const std::string rest = s.substr(at + 1);
  const auto colon = rest.find(':');
  f.at_s = std::stod(rest.substr(0, colon));
  if (colon != std::string::npos) f.for_s = std::stod(rest.substr(colon + 1));
  if (kind == "garbage") f.kind = FaultKind::kGarbage;
  else if (kind == "checksum") f.kind = FaultKind::kChecksum;
  else if (kind == "truncate") f.kind = FaultKind::kTruncate;
  else if (kind == "unplug") f.kind = FaultKind::kUnplug;
  else if (kind == "bumper") f.kind = FaultKind::kBumper;
  else if (kind == "health_error") f.kind = FaultKind::kHealthError;
  else if (kind == "health_broken") f.kind = FaultKind::kHealthBroken;
  else throw CLI::ValidationError("--fault", "unknown fault kind " + kind);
  return f;
}

// The base's side of the Kobuki protocol: base control commands in.
struct KobukiSide {
  wire::Bytes in;
  int speed_mmps = 0, radius_mm = 0;
  std::uint64_t commands = 0, bad = 0, zero_commands = 0;
  bool moving = false;
  void parse() {
    std::size_t i = 0;
    while (i + 3 <= in.size()) {
      if (in[i] != 0xAA || in[i + 1] != 0x55) {
        ++i;
        continue;
      }
      const std::size_t len = in[i + 2];
      if (i + 4 + len > in.size()) break;
      std::uint8_t cs = 0;
      for (std::size_t k = i + 2; k < i + 3 + len; ++k) cs ^= in[k];
      if (cs != in[i + 3 + len]) {
        ++bad;
        ++i;
        continue;
      }
      const std::uint8_t* p = in.data() + i + 3;
      for (std::size_t k = 0; k + 2 <= len;) {
        const std::uint8_t id = p[k], sz = p[k + 1];
        if (id == 1 && sz == 4 && k + 6 <= len) {
          speed_mmps = static_cast<std::int16_t>(p[k + 2] | (p[k + 3] << 8));
          radius_mm = static_cast<std::int16_t>(p[k + 4] | (p[k + 5] << 8));
          ++commands;
          if (speed_mmps == 0) ++zero_commands;
          // Transitions, stamped with the wall clock for the test to compare with its own.
          const bool now_moving = speed_mmps != 0;
          if (now_moving != moving)
            std::cout << "emulator: base " << (now_moving ? "moving" : "stopped") << " at "
                      << std::fixed << std::setprecision(3) << wall_s() << std::defaultfloat << std::endl;
          moving = now_moving;
        }
        k += 2 + sz;
      }
      i += 4 + len;
    }
    in.erase(in.begin(), in.begin() + static_cast<std::ptrdiff_t>(i));
  }
};

// The lidar's side of the RPLIDAR protocol: requests in, answers out.
struct LidarSide {
  wire::Bytes in;
  bool scanning = false;
  int pwm = 0;
  bool health_error = false, broken = false;
  std::uint64_t requests = 0, scans_started = 0, bad_requests = 0;
  void parse(Device& dev) {
    std::size_t i = 0;
    while (i + 2 <= in.size()) {
      if (in[i] != 0xA5) {
        ++i;
        ++bad_requests;
        continue;
      }
      const std::uint8_t cmd = in[i + 1];
      std::size_t used = 2;
      wire::Bytes payload;
      if (cmd & 0x80) {  // requests with a payload: size, payload, checksum
        if (i + 3 > in.size()) break;
        const std::size_t sz = in[i + 2];
        if (i + 4 + sz > in.size()) break;
        std::uint8_t cs = 0;
        for (std::size_t k = i; k < i + 3 + sz; ++k) cs ^= in[k];
        if (cs != in[i + 3 + sz]) {
          ++bad_requests;
          i += 1;
          continue;
        }
        payload.assign(in.begin() + static_cast<std::ptrdiff_t>(i + 3), in.begin() + static_cast<std::ptrdiff_t>(i + 3 + sz));
        used = 4 + sz;
      }
      ++requests;
      switch (cmd) {
        case 0x25: scanning = false; break;                       // STOP
        case 0x40: scanning = false; health_error = broken; break;  // RESET
        case 0x20:                                                 // SCAN
          dev.write(wire::rplidar_scan_descriptor());
          scanning = true;
          ++scans_started;
          break;
        case 0x50: dev.write(wire::rplidar_info(0x28, 1, 29, 7)); break;  // GET_INFO: an A2M8
        case 0x52: dev.write(wire::rplidar_health(health_error ? 2 : 0, health_error ? 0x8001 : 0)); break;
        case 0xF0:
          if (payload.size() == 2) pwm = payload[0] | (payload[1] << 8);
          break;
        default: ++bad_requests;
      }
      i += used;
    }
    in.erase(in.begin(), in.begin() + static_cast<std::ptrdiff_t>(i));
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"activeslam_turtlebot_emulator: a Kobuki and an RPLIDAR A2 on pseudo-terminals"};
  std::string world_arg, kobuki_link, rplidar_link;
  std::vector<std::string> fault_args;
  double max_s = 60, rev_hz = 10, linger_s = 0;
  int nodes_per_rev = 360;
  std::uint64_t seed = 1;
  cli.add_option("--world", world_arg, "world file or name in worlds/")->required();
  cli.add_option("--kobuki-link", kobuki_link, "symlink made to the Kobuki's pty")->required();
  cli.add_option("--rplidar-link", rplidar_link, "symlink made to the RPLIDAR's pty")->required();
  cli.add_option("--max-s", max_s, "give up after this long (exit 4)")->capture_default_str();
  cli.add_option("--linger-s", linger_s, "after the goal or a collision, go on serving the devices this long")
      ->capture_default_str();
  cli.add_option("--rev-hz", rev_hz, "lidar revolutions a second")->capture_default_str();
  cli.add_option("--nodes", nodes_per_rev, "measurement nodes a revolution")->capture_default_str();
  cli.add_option("--seed", seed, "seed of the simulator and of the garbage")->capture_default_str();
  cli.add_option("--fault", fault_args, "KIND@T[:D]: garbage, checksum, truncate, unplug (for D s), "
                                        "bumper (for D s), health_error (cleared by RESET), health_broken "
                                        "(not cleared; for these two T is ignored)");
  CLI11_PARSE(cli, argc, argv);
  std::vector<Fault> faults;
  try {
    for (const auto& f : fault_args) faults.push_back(parse_fault(f));
  } catch (const std::exception& e) {
    std::cerr << "emulator: " << e.what() << '\n';
    return 2;
  }
  sim::WorldSpec world;
  try {
    world = sim::load_world_file(sim::resolve_world_path(world_arg));
  } catch (const std::exception& e) {
    std::cerr << "emulator: " << e.what() << '\n';
    return 2;
  }
  // 50 Hz physics, the Kobuki's feedback rate; the lidar is raycast here, node by node.
  world.dt_s = 0.02;
  world.substeps = 1;
  world.max_steps = static_cast<int>(max_s / world.dt_s) + 10;
  const double range_max_m = world.lidar.range_max_m;
  const Pose2 X_RL = world.lidar.X_RL;
  world.lidar.beams = 1;
  sim::Simulator sim(world, seed);
  std::mt19937 rng(static_cast<std::uint32_t>(seed));
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });

  Device kobuki{kobuki_link}, lidar{rplidar_link};
  KobukiSide base;
  LidarSide rp;
  for (const auto& f : faults) {
    rp.broken = rp.broken || f.kind == FaultKind::kHealthBroken;
    rp.health_error = rp.health_error || rp.broken || f.kind == FaultKind::kHealthError;
  }
  try {
    kobuki.open_pty();
    lidar.open_pty();
  } catch (const std::exception& e) {
    std::cerr << "emulator: " << e.what() << '\n';
    return 2;
  }

  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  wire::KobukiState ks;
  double left_m = 0, right_m = 0;
  std::int64_t step = 0;
  std::int64_t node_index = 0;  // nodes emitted since the scan started
  double scan_t0 = -1;
  bool bumper = false;
  Pose2 prev = sim.ground_truth().X_WR;
  const Pose2 start = prev;
  int rc = 4;
  double end_at = -1;  // when the episode is over: the time to stop serving
  std::uint64_t garbage_bytes = 0;

  while (!g_stop) {
    const double t = elapsed();
    if (end_at >= 0 && t >= end_at) break;
    if (end_at < 0 && t > max_s) {
      std::cout << "emulator: no goal after " << max_s << " s" << std::endl;
      break;
    }
    // Faults due now.
    for (auto& f : faults) {
      if (f.kind == FaultKind::kHealthError || f.kind == FaultKind::kHealthBroken) continue;
      if (!f.started && t >= f.at_s) {
        f.started = true;
        std::cout << "emulator: fault " << fault_args[static_cast<std::size_t>(&f - faults.data())] << " at "
                  << std::fixed << std::setprecision(3) << wall_s() << std::defaultfloat << std::endl;
        wire::Bytes g;
        switch (f.kind) {
          case FaultKind::kGarbage:
            for (int k = 0; k < 300; ++k) g.push_back(static_cast<std::uint8_t>(rng()));
            kobuki.write(g);
            lidar.write(g);
            garbage_bytes += 2 * g.size();
            break;
          case FaultKind::kChecksum: {
            g = wire::kobuki_feedback(ks);
            g.back() ^= 0x5A;
            kobuki.write(g);
            wire::Bytes n;
            wire::rplidar_node(n, false, 40, 10, 1.0);
            n[1] &= 0xFE;  // the check bit C cleared
            lidar.write(n);
            break;
          }
          case FaultKind::kTruncate: {
            g = wire::kobuki_feedback(ks);
            g.resize(g.size() / 2);
            kobuki.write(g);
            wire::Bytes n;
            wire::rplidar_node(n, false, 40, 10, 1.0);
            n.resize(3);
            lidar.write(n);
            break;
          }
          case FaultKind::kUnplug:
            kobuki.unplug();
            lidar.unplug();
            rp.scanning = false;
            rp.pwm = 0;
            break;
          case FaultKind::kBumper: bumper = true; break;
          case FaultKind::kHealthError:
          case FaultKind::kHealthBroken: break;
        }
      }
      if (f.started && !f.ended && t >= f.at_s + f.for_s) {
        f.ended = true;
        if (f.kind == FaultKind::kUnplug) {
          kobuki.open_pty();
          lidar.open_pty();
          std::cout << "emulator: plugged in again at " << t << " s" << std::endl;
        }
        if (f.kind == FaultKind::kBumper) bumper = false;
      }
    }

    kobuki.read(base.in);
    base.parse();
    lidar.read(rp.in);
    rp.parse(lidar);

    // The base: one physics step per 20 ms of wall time, feedback after it.
    while (step * world.dt_s <= t) {
      double v, w;
      wire::base_control_to_twist(base.speed_mmps, base.radius_mm, kTrack_m, v, w);
      if (bumper && v > 0) v = 0;  // pressed against something: no way forward
      ++step;
      if (end_at < 0) {  // after the episode the base stands where it ended, still reporting
        const auto& res = sim.step({v, w});
        const Pose2 now = sim.ground_truth().X_WR;
        const double dx = now.x - prev.x, dy = now.y - prev.y;
        const double ds = dx * std::cos(prev.yaw) + dy * std::sin(prev.yaw);
        const double dyaw = wrap_angle(now.yaw - prev.yaw);
        left_m += ds - dyaw * kTrack_m / 2;
        right_m += ds + dyaw * kTrack_m / 2;
        prev = now;
        int a = static_cast<int>(std::lround(wrap_angle(now.yaw - start.yaw) * 18000.0 / kPi));
        if (a >= 18000) a -= 36000;
        ks.angle_centideg = static_cast<std::int16_t>(a);
        ks.angle_rate_centidegps = static_cast<std::int16_t>(std::lround(w * 18000.0 / kPi));
        if (res.outcome == sim::Outcome::kGoal) {
          std::cout << "emulator: goal reached after " << t << " s at (" << now.x << ", " << now.y << ")" << std::endl;
          rc = 0;
        } else if (res.outcome == sim::Outcome::kCollision) {
          std::cout << "emulator: collision with " << res.collided_with << " after " << t << " s" << std::endl;
          rc = 3;
        }
        if (res.done()) end_at = t + linger_s;
      }
      ks.timestamp_ms = static_cast<std::uint16_t>(std::lround(step * world.dt_s * 1000.0) & 0xFFFF);
      ks.left_ticks = static_cast<std::uint16_t>(std::llround(left_m / kTickToMeter) & 0xFFFF);
      ks.right_ticks = static_cast<std::uint16_t>(std::llround(right_m / kTickToMeter) & 0xFFFF);
      ks.bumper = bumper ? 0x02 : 0;
      kobuki.write(wire::kobuki_feedback(ks));
    }

    // The lidar: the nodes due since the scan started, raycast from where the robot is.
    if (rp.scanning && rp.pwm > 0) {
      if (scan_t0 < 0) {
        scan_t0 = t;
        node_index = 0;
      }
      const double node_dt = 1.0 / (rev_hz * nodes_per_rev);
      wire::Bytes out;
      const Pose2 X_WL = sim.ground_truth().X_WR * X_RL;
      while (scan_t0 + node_index * node_dt <= t) {
        const int k = static_cast<int>(node_index % nodes_per_rev);
        const double angle_cw_deg = 360.0 * k / nodes_per_rev;
        const double dir = X_WL.yaw - angle_cw_deg * kPi / 180.0;  // clockwise from the front
        const double r = sim.cast_ray({X_WL.x, X_WL.y}, std::cos(dir), std::sin(dir), range_max_m);
        const bool hit = std::isfinite(r);
        wire::rplidar_node(out, k == 0, hit ? 47 : 0, angle_cw_deg, hit ? r : 0.0);
        ++node_index;
      }
      lidar.write(out);
    } else {
      scan_t0 = -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const Pose2 end = sim.ground_truth().X_WR;
  std::cout << "emulator: base got " << base.commands << " base control commands (" << base.zero_commands
            << " stops, " << base.bad << " bad), the last speed " << base.speed_mmps << " mm/s; lidar got " << rp.requests << " requests, " << rp.scans_started
            << " scans started, motor pwm " << rp.pwm << "; " << garbage_bytes << " garbage bytes sent; robot at ("
            << end.x << ", " << end.y << ")" << std::endl;
  kobuki.unplug();
  lidar.unplug();
  for (const std::string& l : {kobuki_link, rplidar_link}) fs::remove(l);
  return rc;
}
