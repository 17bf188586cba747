// The RPLIDAR protocol: requests as the specification gives them, the response parser on
// clean and damaged streams, and revolutions assembled counter-clockwise with REP-117 values.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "activeslam/drivers/rplidar_protocol.hpp"
#include "activeslam/drivers/scan_assembler.hpp"
#include "drivers/wire.hpp"

using namespace activeslam::drivers;
namespace wire = activeslam::testing::wire;
using Kind = rplidar::Response::Kind;

namespace {
std::vector<rplidar::Response> parse(rplidar::ResponseParser& p, const wire::Bytes& b) {
  std::vector<rplidar::Response> out;
  p.feed(b.data(), b.size(), out);
  return out;
}
// One revolution of n nodes, clockwise from 0 deg, at distance f(angle).
wire::Bytes revolution(int n, double dist_m, bool first_start = true) {
  wire::Bytes b;
  for (int i = 0; i < n; ++i) wire::rplidar_node(b, first_start && i == 0, 40, 360.0 * i / n, dist_m + 0.001 * i);
  return b;
}
}  // namespace

TEST(RplidarRequests, AreTheSpecificationsBytes) {
  EXPECT_EQ(rplidar::encode_request(rplidar::kCmdStop), (std::vector<std::uint8_t>{0xA5, 0x25}));
  EXPECT_EQ(rplidar::encode_request(rplidar::kCmdReset), (std::vector<std::uint8_t>{0xA5, 0x40}));
  EXPECT_EQ(rplidar::encode_request(rplidar::kCmdScan), (std::vector<std::uint8_t>{0xA5, 0x20}));
  EXPECT_EQ(rplidar::encode_request(rplidar::kCmdGetInfo), (std::vector<std::uint8_t>{0xA5, 0x50}));
  EXPECT_EQ(rplidar::encode_request(rplidar::kCmdGetHealth), (std::vector<std::uint8_t>{0xA5, 0x52}));
  // PWM 660 = 0x0294; checksum A5^F0^02^94^02 = C1.
  EXPECT_EQ(rplidar::encode_set_motor_pwm(660), (std::vector<std::uint8_t>{0xA5, 0xF0, 0x02, 0x94, 0x02, 0xC1}));
}

TEST(RplidarParser, HealthAndInfoAnswers) {
  rplidar::ResponseParser p;
  wire::Bytes b = wire::rplidar_health(1, 0x1234);
  const wire::Bytes info = wire::rplidar_info(0x28, 1, 29, 7);
  b.insert(b.end(), info.begin(), info.end());
  const auto out = parse(p, b);
  ASSERT_EQ(out.size(), 2u);
  ASSERT_EQ(out[0].kind, Kind::kHealth);
  EXPECT_EQ(out[0].health.status, rplidar::HealthStatus::kWarning);
  EXPECT_EQ(out[0].health.error_code, 0x1234);
  ASSERT_EQ(out[1].kind, Kind::kInfo);
  EXPECT_EQ(out[1].info.model, 0x28);
  EXPECT_EQ(out[1].info.firmware_major, 1);
  EXPECT_EQ(out[1].info.firmware_minor, 29);
  EXPECT_EQ(out[1].info.hardware, 7);
  EXPECT_EQ(out[1].info.serial_hex(), "A0A1A2A3A4A5A6A7A8A9AAABACADAEAF");
}

TEST(RplidarParser, ScanNodesWholeOrByteByByte) {
  wire::Bytes b = wire::rplidar_scan_descriptor();
  wire::rplidar_node(b, true, 47, 0.0, 1.5);
  wire::rplidar_node(b, false, 10, 359.984375, 0.0);
  wire::rplidar_node(b, false, 63, 123.5, 16.38375);
  for (int bytewise = 0; bytewise < 2; ++bytewise) {
    rplidar::ResponseParser p;
    std::vector<rplidar::Response> out;
    if (bytewise)
      for (std::uint8_t x : b) p.feed(&x, 1, out);
    else
      out = parse(p, b);
    ASSERT_EQ(out.size(), 3u);
    EXPECT_TRUE(out[0].node.start);
    EXPECT_EQ(out[0].node.quality, 47);
    EXPECT_EQ(out[0].node.distance_q2, 6000);
    EXPECT_FALSE(out[1].node.start);
    EXPECT_EQ(out[1].node.angle_q6, 23039);
    EXPECT_EQ(out[1].node.distance_q2, 0);
    EXPECT_DOUBLE_EQ(out[2].node.angle_deg(), 123.5);
    EXPECT_DOUBLE_EQ(out[2].node.distance_m(), 16.38375);
    EXPECT_EQ(p.stats().bad_nodes, 0u);
  }
}

TEST(RplidarParser, RegainsSyncAfterALostByte) {
  wire::Bytes b = wire::rplidar_scan_descriptor();
  const wire::Bytes rev = revolution(40, 2.0);
  b.insert(b.end(), rev.begin(), rev.end());
  b.erase(b.begin() + 7 + 5 * 10 + 2);  // node 10 loses a byte
  rplidar::ResponseParser p;
  const auto out = parse(p, b);
  EXPECT_GT(p.stats().bad_nodes, 0u);
  // The last nodes come out intact, with their angles and distances.
  ASSERT_GE(out.size(), 25u);
  const auto& last = out.back().node;
  EXPECT_NEAR(last.angle_deg(), 360.0 * 39 / 40, 1.0 / 64);
  EXPECT_NEAR(last.distance_m(), 2.039, 1e-3);
  EXPECT_LE(out.size(), 40u);
}

TEST(RplidarParser, GarbageBeforeTheDescriptorIsSkipped) {
  wire::Bytes b{0x00, 0xA5, 0x00, 0x5A, 0x13};
  const wire::Bytes h = wire::rplidar_health(0, 0);
  b.insert(b.end(), h.begin(), h.end());
  rplidar::ResponseParser p;
  const auto out = parse(p, b);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, Kind::kHealth);
  EXPECT_EQ(p.stats().skipped_bytes, 5u);
}

TEST(RplidarParser, ARestartedScanResynchronisesOnItsDescriptor) {
  wire::Bytes b = wire::rplidar_scan_descriptor();
  wire::rplidar_node(b, true, 40, 10.0, 1.0);
  b.insert(b.end(), {0x3E, 0x01});  // a node cut short by STOP
  const wire::Bytes d = wire::rplidar_scan_descriptor();
  b.insert(b.end(), d.begin(), d.end());
  wire::rplidar_node(b, true, 40, 20.0, 1.0);
  rplidar::ResponseParser p;
  const auto out = parse(p, b);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(out[1].node.angle_deg(), 20.0);
  EXPECT_EQ(p.stats().descriptors, 2u);
}

TEST(RplidarParser, RandomBytesNeverCrashAndFailMostChecks) {
  std::uint32_t x = 12345;
  wire::Bytes b = wire::rplidar_scan_descriptor();
  for (int i = 0; i < 20000; ++i) {
    x = x * 1664525u + 1013904223u;
    b.push_back(static_cast<std::uint8_t>(x >> 24));
  }
  rplidar::ResponseParser p;
  parse(p, b);
  EXPECT_GT(p.stats().bad_nodes, 1000u);
}

namespace {
std::vector<Revolution> assemble(ScanAssembler& a, const wire::Bytes& nodes) {
  rplidar::ResponseParser p;
  wire::Bytes b = wire::rplidar_scan_descriptor();
  b.insert(b.end(), nodes.begin(), nodes.end());
  std::vector<Revolution> revs;
  std::int64_t t = 5'000'000;
  for (const auto& r : parse(p, b)) {
    if (auto rev = a.add(r.node, t)) revs.push_back(*rev);
    t += 250;  // 4000 nodes a second
  }
  return revs;
}
}  // namespace

TEST(ScanAssembler, ARevolutionCounterClockwiseWithRep117Values) {
  ScanParams sp;
  sp.beams = 360;
  sp.min_nodes = 100;
  ScanAssembler a(sp);
  wire::Bytes b;
  for (int i = 0; i < 360; ++i) {
    if (i == 45) continue;  // no node for device angle 45 deg: NaN there
    double d = 3.0;
    if (i == 90) d = 1.25;  // 90 deg clockwise: the right, -pi/2 counter-clockwise
    if (i == 100) d = 0.0;  // no return: +inf
    if (i == 110) d = 0.05;  // closer than range_min: -inf
    if (i == 120) d = 14.0;  // beyond range_max: +inf
    wire::rplidar_node(b, i == 0, 40, i, d);
  }
  wire::Bytes next = revolution(10, 1.0);  // the next start closes the revolution
  b.insert(b.end(), next.begin(), next.end());
  const auto revs = assemble(a, b);
  ASSERT_EQ(revs.size(), 1u);
  const Revolution& r = revs[0];
  ASSERT_EQ(r.ranges_m.size(), 360u);
  EXPECT_DOUBLE_EQ(r.angle_min_rad, -M_PI);
  auto beam = [&](double ccw_deg) {
    const int k = static_cast<int>(std::lround((ccw_deg * M_PI / 180 + M_PI) / r.angle_increment_rad)) % 360;
    return r.ranges_m[static_cast<std::size_t>(k)];
  };
  EXPECT_FLOAT_EQ(beam(0), 3.0f);
  EXPECT_FLOAT_EQ(beam(-90), 1.25f);
  EXPECT_TRUE(std::isnan(beam(-45)));
  EXPECT_EQ(beam(-100), std::numeric_limits<float>::infinity());
  EXPECT_EQ(beam(-110), -std::numeric_limits<float>::infinity());
  EXPECT_EQ(beam(-120), std::numeric_limits<float>::infinity());
  EXPECT_FLOAT_EQ(beam(90), 3.0f);
  EXPECT_EQ(r.nodes, 359);
  EXPECT_EQ(r.utime, 5'000'000);
  EXPECT_NEAR(r.scan_time_s, 359 * 250e-6, 1e-9);
}

TEST(ScanAssembler, UpsideDownMountKeepsTheDevicesDirection) {
  ScanParams sp;
  sp.clockwise = false;
  sp.min_nodes = 1;
  ScanAssembler a(sp);
  wire::Bytes b;
  for (int deg = 0; deg < 360; deg += 30) wire::rplidar_node(b, deg == 0, 40, deg, deg == 90 ? 1.25 : 3.0);
  wire::rplidar_node(b, true, 40, 0, 1.0);
  const auto revs = assemble(a, b);
  ASSERT_EQ(revs.size(), 1u);
  EXPECT_FLOAT_EQ(revs[0].ranges_m[270], 1.25f);  // +90 deg
  EXPECT_FLOAT_EQ(revs[0].ranges_m[180], 3.0f);
}

TEST(ScanAssembler, GarbageThatPassesTheCheckBitsNeitherSplitsNorLands) {
  ScanParams sp;
  sp.min_nodes = 100;
  ScanAssembler a(sp);
  wire::Bytes b;
  for (int i = 0; i < 360; ++i) {
    wire::rplidar_node(b, i == 0, 40, i, 2.0);
    if (i == 100) wire::rplidar_node(b, true, 40, 101, 0.5);   // a start flag out of place
    if (i == 200) wire::rplidar_node(b, false, 40, 300, 0.5);  // a jump ahead: garbage
    if (i == 250) wire::rplidar_node(b, false, 40, 10, 0.5);   // a jump back: garbage
  }
  wire::rplidar_node(b, true, 40, 0, 2.0);
  const auto revs = assemble(a, b);
  ASSERT_EQ(revs.size(), 1u);
  EXPECT_EQ(a.stats().stray_starts, 1u);
  EXPECT_EQ(a.stats().implausible, 2u);
  EXPECT_EQ(a.stats().partial_dropped, 0u);
  EXPECT_EQ(revs[0].nodes, 361);
  EXPECT_FLOAT_EQ(revs[0].ranges_m[180 - 300 + 360], 2.0f);  // device 300 deg: untouched
  EXPECT_FLOAT_EQ(revs[0].ranges_m[180 - 10], 2.0f);
}

TEST(ScanAssembler, DropsPartialRevolutionsAndSplitsWhereTheStartFlagWasLost) {
  ScanParams sp;
  sp.min_nodes = 100;
  ScanAssembler a(sp);
  wire::Bytes b = revolution(50, 2.0);  // too few nodes: dropped
  for (int k = 0; k < 3; ++k) {
    wire::Bytes r = revolution(360, 2.0, /*first_start=*/k != 1);  // the second lost its start flag
    b.insert(b.end(), r.begin(), r.end());
  }
  wire::Bytes end = revolution(1, 2.0);
  b.insert(b.end(), end.begin(), end.end());
  const auto revs = assemble(a, b);
  EXPECT_EQ(a.stats().partial_dropped, 1u);
  ASSERT_EQ(revs.size(), 3u);
  for (const auto& r : revs) EXPECT_EQ(r.nodes, 360);
}
