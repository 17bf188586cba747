// Driver latency: from the last byte of a packet written to a pseudo-terminal to the LCM
// publish it causes, through the drivers' own pieces (SerialPort, the parsers, KobukiBase,
// ScanAssembler, bus::Bus) the way activeslam_kobuki and activeslam_rplidar chain them.
//   BM_KobukiBumperToStop: a feedback packet with the bumper pressed (or released) to the
//     base control stop written back and the EVENT published;
//   BM_RplidarStartNodeToScan: the start node that closes a 360-node revolution to SCAN
//     published;
//   BM_KobukiScanToOdom: a SCAN delivered by the bus to its ODOM published.
// Run pinned: taskset -c 0 build/activeslam_drivers_bench --benchmark_repetitions=5

#include <benchmark/benchmark.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include "activeslam/bus/bus.hpp"
#include "activeslam/drivers/kobuki_base.hpp"
#include "activeslam/drivers/rplidar_protocol.hpp"
#include "activeslam/drivers/scan_assembler.hpp"
#include "activeslam/drivers/serial_port.hpp"
#include "drivers/wire.hpp"

using namespace activeslam;
namespace wire = activeslam::testing::wire;

namespace {

struct Pty {
  int master = -1, slave = -1;
  std::string path;
  Pty() {
    termios raw{};
    ::cfmakeraw(&raw);
    char name[256];
    if (::openpty(&master, &slave, name, &raw, nullptr) != 0) throw std::runtime_error("openpty");
    path = name;
  }
  ~Pty() {
    ::close(master);
    ::close(slave);
  }
  void write(const wire::Bytes& b) {
    if (::write(master, b.data(), b.size()) != static_cast<ssize_t>(b.size())) throw std::runtime_error("write");
  }
};

std::int64_t fake_clock = 1'000'000'000;

void BM_KobukiBumperToStop(benchmark::State& state) {
  Pty pty;
  drivers::SerialPort port(pty.path, 115200);
  bus::Bus bus(bus::kInProcessUrl);
  drivers::KobukiBase base;
  drivers::kobuki::FeedbackParser parser;
  std::vector<drivers::kobuki::Feedback> fbs;
  std::vector<drivers::HazardEvent> events;
  std::uint8_t buf[4096], back[64];
  wire::KobukiState ks;
  std::uint64_t published = 0;
  for (auto _ : state) {
    ks.timestamp_ms = static_cast<std::uint16_t>(ks.timestamp_ms + 20);
    ks.bumper = ks.bumper ? 0 : 0x02;
    pty.write(wire::kobuki_feedback(ks));
    bool done = false;
    while (!done) {
      if (!port.wait_readable(100)) throw std::runtime_error("no bytes");
      const std::size_t n = port.read_some(buf, sizeof buf);
      fbs.clear();
      parser.feed(buf, n, fbs);
      for (const auto& fb : fbs) {
        events.clear();
        base.on_feedback(fb, fake_clock += 20000, events);
        for (const auto& e : events) {
          activeslam::episode_event_t m;
          m.utime = fake_clock;
          m.step = 0;
          m.seed = 0;
          m.type = e.active ? activeslam::episode_event_t::COLLISION : activeslam::episode_event_t::RESUMED;
          m.world = "kobuki";
          m.detail = e.detail;
          bus.publish("EVENT", m);
          const auto cmd = drivers::kobuki::encode_base_control(base.command(fake_clock));
          port.write_all(cmd.data(), cmd.size());
          ++published;
          done = true;
        }
      }
    }
    state.PauseTiming();
    while (::read(pty.master, back, sizeof back) == sizeof back) {
    }
    bus.handle_pending();
    state.ResumeTiming();
  }
  state.counters["events"] = static_cast<double>(published);
}
BENCHMARK(BM_KobukiBumperToStop)->Unit(benchmark::kMicrosecond);

void BM_RplidarStartNodeToScan(benchmark::State& state) {
  Pty pty;
  drivers::SerialPort port(pty.path, 115200);
  bus::Bus bus(bus::kInProcessUrl);
  drivers::rplidar::ResponseParser parser;
  drivers::ScanAssembler assembler;
  std::vector<drivers::rplidar::Response> rs;
  std::uint8_t buf[8192];
  const wire::Bytes d = wire::rplidar_scan_descriptor();
  parser.feed(d.data(), d.size(), rs);
  wire::Bytes rest, start;
  for (int i = 1; i < 360; ++i) wire::rplidar_node(rest, false, 40, i, 2.0 + 0.01 * (i % 50));
  wire::rplidar_node(start, true, 40, 0.0, 2.0);
  parser.feed(start.data(), start.size(), rs);
  assembler.add(rs.back().node, fake_clock);
  activeslam::laser_scan_t msg;
  msg.frame_id = "laser";
  msg.range_min_m = 0.15;
  msg.range_max_m = 12.0;
  std::uint64_t scans = 0;
  for (auto _ : state) {
    state.PauseTiming();
    rs.clear();
    parser.feed(rest.data(), rest.size(), rs);  // the revolution so far
    for (const auto& r : rs) assembler.add(r.node, fake_clock += 250);
    bus.handle_pending();
    state.ResumeTiming();
    pty.write(start);
    bool done = false;
    while (!done) {
      if (!port.wait_readable(100)) throw std::runtime_error("no bytes");
      const std::size_t n = port.read_some(buf, sizeof buf);
      rs.clear();
      parser.feed(buf, n, rs);
      for (const auto& r : rs)
        if (auto rev = assembler.add(r.node, fake_clock += 250)) {
          msg.utime = rev->utime;
          msg.num_ranges = static_cast<std::int32_t>(rev->ranges_m.size());
          msg.angle_min_rad = rev->angle_min_rad;
          msg.angle_increment_rad = rev->angle_increment_rad;
          msg.scan_time_s = rev->scan_time_s;
          msg.ranges_m = std::move(rev->ranges_m);
          bus.publish("SCAN", msg);
          ++scans;
          done = true;
        }
    }
  }
  state.counters["scans"] = static_cast<double>(scans);
}
BENCHMARK(BM_RplidarStartNodeToScan)->Unit(benchmark::kMicrosecond);

void BM_KobukiScanToOdom(benchmark::State& state) {
  bus::Bus bus(bus::kInProcessUrl);
  drivers::KobukiBase base;
  std::vector<drivers::HazardEvent> events;
  for (int k = 0; k < 100; ++k) {
    drivers::kobuki::Feedback fb;
    fb.basic = drivers::kobuki::BasicSensorData{};
    fb.basic->timestamp_ms = static_cast<std::uint16_t>(20 * k);
    fb.basic->left_encoder = fb.basic->right_encoder = static_cast<std::uint16_t>(100 * k);
    base.on_feedback(*&fb, fake_clock + 20000 * k, events);
  }
  std::uint64_t odoms = 0;
  bus.subscribe<activeslam::laser_scan_t>("SCAN", [&](const activeslam::laser_scan_t& m) {
    if (auto o = base.odometry_at(m.utime)) {
      activeslam::odometry_t out;
      out.utime = o->utime;
      out.x_m = o->x_m;
      out.y_m = o->y_m;
      out.yaw_rad = o->yaw_rad;
      out.v_mps = o->v_mps;
      out.omega_radps = o->omega_radps;
      out.frame_id = "odom";
      out.child_frame_id = "base_link";
      bus.publish("ODOM", out);
      ++odoms;
    }
  });
  activeslam::laser_scan_t scan;
  scan.num_ranges = 360;
  scan.ranges_m.assign(360, 2.0f);
  scan.angle_min_rad = -3.14159;
  scan.angle_increment_rad = 2 * 3.14159 / 360;
  scan.range_min_m = 0.15;
  scan.range_max_m = 12;
  scan.frame_id = "laser";
  std::int64_t k = 0;
  for (auto _ : state) {
    scan.utime = fake_clock + 10000 + 20000 * (k++ % 98);
    bus.publish("SCAN", scan);
    bus.handle_pending();
  }
  state.counters["odoms"] = static_cast<double>(odoms);
}
BENCHMARK(BM_KobukiScanToOdom)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
