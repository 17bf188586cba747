// The LCM bus: round trips of every message type, the checks that drop bad messages, a
// fuzz run over every handler, staleness and logs. In-process (memq://) only: no packet
// leaves this process.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "activeslam/bus/bus.hpp"
#include "activeslam/bus/channels.hpp"
#include "activeslam/bus/log.hpp"
#include "activeslam/bus/staleness.hpp"
#include "activeslam/common/rng.hpp"

namespace activeslam::bus {
namespace {

template <class T>
std::vector<unsigned char> encode(const T& m) {
  std::vector<unsigned char> b(static_cast<size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  return b;
}

activeslam::laser_scan_t sample_scan(int n = 7) {
  sensors::LaserScan s;
  s.utime = 1200000;
  s.angle_min_rad = -kPi;
  s.angle_increment_rad = 2 * kPi / n;
  s.range_min_m = 0.15;
  s.range_max_m = 12.0;
  for (int i = 0; i < n; ++i) s.ranges_m.push_back(1.0f + i);
  s.ranges_m[1] = std::numeric_limits<float>::infinity();
  return to_lcm(s, 0.2);
}
activeslam::odometry_t sample_odom() {
  sensors::OdometryReading o;
  o.utime = 1200000;
  o.X_OR = {0.5, -0.25, 0.3};
  o.v_mps = 0.4;
  o.omega_radps = -0.2;
  return to_lcm(o);
}
activeslam::occupancy_grid_t sample_grid() {
  activeslam::occupancy_grid_t g;
  g.utime = 5;
  g.width = 3;
  g.height = 5;
  g.num_cells = 15;
  g.resolution_m = 0.05;
  g.origin_x_m = -1;
  g.origin_y_m = -2;
  g.origin_yaw_rad = 0;
  g.cells.assign(15, -1);
  g.cells[4] = 100;
  g.cells[5] = 0;
  g.frame_id = "map";
  return g;
}
activeslam::ground_truth_t sample_truth() {
  sim::GroundTruth gt;
  gt.utime = 7;
  gt.X_WR = {1, 2, 3};
  gt.obstacles = {{0, sim::ObstacleType::kCylinder, {2, 2, 0}}, {1, sim::ObstacleType::kPerson, {3, 1, 1.5}}};
  return to_lcm(gt);
}
activeslam::policy_decision_t sample_policy() {
  activeslam::policy_decision_t p;
  p.utime = 9;
  p.num_q = 10;
  p.action = 3;
  p.v_mps = 0.4;
  p.omega_radps = 0.26;
  for (int i = 0; i < 10; ++i) p.q_values.push_back(0.1f * i);
  p.mode = "d3qn";
  return p;
}
activeslam::goal_t sample_goal() {
  activeslam::goal_t g;
  g.utime = 0;
  g.x_m = 5.2;
  g.y_m = 5.2;
  g.tolerance_m = 0.3;
  g.frame_id = "map";
  return g;
}
activeslam::velocity_command_t sample_cmd() {
  activeslam::velocity_command_t c;
  c.utime = 3;
  c.v_mps = 0.2;
  c.omega_radps = -0.52;
  return c;
}
activeslam::pose_estimate_t sample_pose() {
  return make_pose(11, {1, 2, 0.5}, {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.002}, 30, 21.5);
}
activeslam::episode_event_t sample_event() {
  activeslam::episode_event_t e;
  e.utime = 100;
  e.step = 4;
  e.type = activeslam::episode_event_t::COLLISION;
  e.seed = 3;
  e.world = "four_static";
  e.detail = "obstacles[1] (box)";
  return e;
}
activeslam::camera_image_t sample_camera() {
  sensors::CameraFrame f;
  f.utime = 400000;
  f.width_px = 4;
  f.height_px = 3;
  for (int i = 0; i < 36; ++i) f.rgb.push_back(static_cast<std::uint8_t>(7 * i));
  return to_lcm(f, sensors::Camera{sensors::CameraParams{}});
}

template <class T>
void expect_round_trip(const T& m) {
  const auto bytes = encode(m);
  T back;
  ASSERT_EQ(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  EXPECT_EQ(encode(back), bytes) << T::getTypeName();
  EXPECT_EQ(check_message(back), "") << T::getTypeName();
}

TEST(Messages, EveryTypeRoundTrips) {
  expect_round_trip(sample_scan());
  expect_round_trip(sample_odom());
  expect_round_trip(sample_cmd());
  expect_round_trip(sample_pose());
  expect_round_trip(sample_grid());
  expect_round_trip(sample_goal());
  expect_round_trip(sample_truth());
  expect_round_trip(sample_policy());
  expect_round_trip(sample_event());
  expect_round_trip(sample_camera());
  const sensors::CameraFrame cam = from_lcm(sample_camera());
  EXPECT_EQ(cam.width_px, 4);
  EXPECT_EQ(cam.rgb.size(), 36u);
  EXPECT_EQ(cam.rgb[5], 35);
  // The camera's geometry survives the trip: the same focal length and mount.
  const sensors::Camera sent{sensors::CameraParams{}};
  sensors::CameraFrame full;
  full.width_px = sent.params().width_px;
  full.height_px = sent.params().height_px;
  full.rgb.assign(static_cast<size_t>(full.width_px) * full.height_px * 3, 0);
  const sensors::Camera got{camera_params_of(to_lcm(full, sent))};
  EXPECT_NEAR(got.fx_px(), sent.fx_px(), 1e-9);
  EXPECT_DOUBLE_EQ(got.params().X_RC.x, sent.params().X_RC.x);
  EXPECT_DOUBLE_EQ(got.params().mount_height_m, sent.params().mount_height_m);
  // And the conversions from the plain structs come back exact.
  const sensors::LaserScan s = from_lcm(sample_scan());
  EXPECT_EQ(s.ranges_m.size(), 7u);
  EXPECT_EQ(s.ranges_m[1], std::numeric_limits<float>::infinity());
  EXPECT_DOUBLE_EQ(from_lcm(sample_odom()).X_OR.yaw, 0.3);
  EXPECT_EQ(sample_truth().obstacles[1].type, activeslam::obstacle_state_t::PERSON);
}

template <class T>
void expect_layout_covers(const T& m) {
  const auto b = encode(m);
  EXPECT_EQ(check_wire<T>(b.data(), b.size()), "") << T::getTypeName();
  // One byte less or more is caught too.
  EXPECT_NE(check_wire<T>(b.data(), b.size() - 1), "") << T::getTypeName();
  auto longer = b;
  longer.push_back(0);
  EXPECT_NE(check_wire<T>(longer.data(), longer.size()), "") << T::getTypeName();
}

TEST(Messages, WireLayoutsAccountForEveryByte) {
  expect_layout_covers(sample_scan(7));
  expect_layout_covers(sample_scan(360));
  expect_layout_covers(sample_odom());
  expect_layout_covers(sample_cmd());
  expect_layout_covers(sample_pose());
  expect_layout_covers(sample_grid());
  expect_layout_covers(sample_goal());
  expect_layout_covers(sample_truth());
  expect_layout_covers(sample_policy());
  expect_layout_covers(sample_event());
  expect_layout_covers(sample_camera());
  auto empty_truth = sample_truth();
  empty_truth.obstacles.clear();
  empty_truth.num_obstacles = 0;
  expect_layout_covers(empty_truth);
}

TEST(Messages, ChecksNameWhatIsWrong) {
  auto odom = sample_odom();
  odom.x_m = std::nan("");
  EXPECT_NE(check_message(odom).find("x_m"), std::string::npos);
  auto scan = sample_scan();
  scan.num_ranges = 9;  // disagrees with the 7 ranges
  EXPECT_NE(check_message(scan).find("num_ranges"), std::string::npos);
  scan = sample_scan();
  scan.range_min_m = 20;
  EXPECT_NE(check_message(scan).find("range_min_m"), std::string::npos);
  scan = sample_scan();
  scan.ranges_m[0] = std::nanf("");  // NaN beams are allowed (REP-117: invalid measurement)
  EXPECT_EQ(check_message(scan), "");
  auto grid = sample_grid();
  grid.width = 4;
  EXPECT_NE(check_message(grid).find("width * height"), std::string::npos);
  grid = sample_grid();
  grid.cells[2] = 101;
  EXPECT_NE(check_message(grid).find("cells[2]"), std::string::npos);
  auto pol = sample_policy();
  pol.q_values[4] = std::numeric_limits<float>::infinity();
  EXPECT_NE(check_message(pol).find("q_values[4]"), std::string::npos);
  auto ev = sample_event();
  ev.type = activeslam::episode_event_t::SLAM_RECOVERED + 1;
  EXPECT_NE(check_message(ev).find("type"), std::string::npos);
  auto cam = sample_camera();
  cam.width_px = 5;  // 5 x 3 x 3 is not the 36 bytes it holds
  EXPECT_NE(check_message(cam).find("num_bytes"), std::string::npos);
  cam = sample_camera();
  cam.fx_px = std::nan("");
  EXPECT_NE(check_message(cam).find("fx_px"), std::string::npos);
  auto goal = sample_goal();
  goal.tolerance_m = 0;
  EXPECT_NE(check_message(goal).find("tolerance_m"), std::string::npos);
}

struct Captured {
  std::vector<std::string> warnings;
};

TEST(Bus, DeliversInPublishOrderInProcess) {
  Bus bus(kInProcessUrl);
  std::vector<double> got;
  bus.subscribe<activeslam::velocity_command_t>(
      channel::kCmdVel, [&](const activeslam::velocity_command_t& c) { got.push_back(c.v_mps); });
  for (int i = 0; i < 5; ++i) {
    auto c = sample_cmd();
    c.v_mps = i;
    bus.publish(channel::kCmdVel, c);
  }
  EXPECT_TRUE(got.empty());  // nothing is delivered before the bus is handled
  EXPECT_EQ(bus.handle_pending(), 5);
  EXPECT_EQ(got, (std::vector<double>{0, 1, 2, 3, 4}));
}

TEST(Bus, AnEmptyArrayAfterAFullOneArrivesEmpty) {
  // The hybrid planner sends Q-values only while its network drives; the next message's
  // empty array must not inherit them (lcm-gen's decode skips a zero-length array).
  Bus bus(kInProcessUrl);
  std::vector<size_t> sizes;
  bus.subscribe<activeslam::policy_decision_t>(
      channel::kPolicy, [&](const activeslam::policy_decision_t& p) { sizes.push_back(p.q_values.size()); });
  activeslam::policy_decision_t p;
  p.utime = 1;
  p.num_q = 10;
  p.q_values.assign(10, 0.5f);
  p.action = 3;
  p.mode = "hybrid/avoid";
  bus.publish(channel::kPolicy, p);
  p.utime = 2;
  p.num_q = 0;
  p.q_values.clear();
  p.mode = "hybrid/path";
  bus.publish(channel::kPolicy, p);
  bus.handle_pending();
  EXPECT_EQ(sizes, (std::vector<size_t>{10, 0}));
  EXPECT_EQ(bus.total_dropped(), 0u);
}

TEST(Bus, RefusesToPublishABadMessage) {
  Bus bus(kInProcessUrl);
  auto scan = sample_scan();
  scan.num_ranges = 100;  // would make LCM read past the array
  EXPECT_THROW(bus.publish(channel::kScan, scan), std::invalid_argument);
  auto odom = sample_odom();
  odom.yaw_rad = std::numeric_limits<double>::infinity();
  try {
    bus.publish(channel::kOdom, odom);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ODOM"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("yaw_rad"), std::string::npos);
  }
}

TEST(Bus, DropsAndCountsBadMessagesWithAWarningNamingTheChannel) {
  Bus bus(kInProcessUrl);
  Captured cap;
  bus.set_warning_sink([&](const std::string& s) { cap.warnings.push_back(s); });
  int delivered = 0;
  bus.subscribe<activeslam::laser_scan_t>(channel::kScan, [&](const auto&) { ++delivered; });
  bus.subscribe<activeslam::odometry_t>(channel::kOdom, [&](const auto&) { ++delivered; });

  const auto scan = encode(sample_scan());
  bus.publish_raw(channel::kScan, scan.data(), scan.size() / 2);          // truncated
  const auto odom_bytes = encode(sample_odom());
  bus.publish_raw(channel::kScan, odom_bytes.data(), odom_bytes.size());  // another type
  auto huge = scan;
  huge[16] = 0x7f;  // num_ranges = 2^31 - something: must not be allocated
  bus.publish_raw(channel::kScan, huge.data(), huge.size());
  auto negative = scan;
  negative[16] = 0xff;
  bus.publish_raw(channel::kScan, negative.data(), negative.size());
  auto nan_odom = sample_odom();
  nan_odom.v_mps = std::nan("");
  const auto nan_bytes = encode(nan_odom);
  bus.publish_raw(channel::kOdom, nan_bytes.data(), nan_bytes.size());
  bus.publish_raw(channel::kOdom, "", 0);                                 // empty
  bus.publish_raw(channel::kScan, scan.data(), scan.size());              // and one good one
  bus.handle_pending();

  EXPECT_EQ(delivered, 1);
  EXPECT_EQ(bus.stats().at(channel::kScan).dropped, 4u);
  EXPECT_EQ(bus.stats().at(channel::kOdom).dropped, 2u);
  EXPECT_EQ(bus.stats().at(channel::kScan).received, 5u);
  EXPECT_EQ(bus.total_dropped(), 6u);
  ASSERT_EQ(cap.warnings.size(), 6u);
  EXPECT_NE(cap.warnings[0].find("SCAN"), std::string::npos);
  EXPECT_NE(cap.warnings[2].find("array count"), std::string::npos) << cap.warnings[2];
  EXPECT_NE(cap.warnings[3].find("negative"), std::string::npos) << cap.warnings[3];
  EXPECT_NE(cap.warnings[4].find("ODOM"), std::string::npos);
  EXPECT_NE(cap.warnings[4].find("v_mps"), std::string::npos);
}

TEST(Bus, AThrowingHandlerIsCountedNotFatal) {
  Bus bus(kInProcessUrl);
  bus.set_warning_sink([](const std::string&) {});
  bus.subscribe<activeslam::goal_t>(channel::kGoal,
                                    [](const auto&) { throw std::runtime_error("boom"); });
  bus.publish(channel::kGoal, sample_goal());
  EXPECT_NO_THROW(bus.handle_pending());
  EXPECT_EQ(bus.stats().at(channel::kGoal).handler_errors, 1u);
  EXPECT_EQ(bus.stats().at(channel::kGoal).last_error, "boom");
}

// Thousands of random and mutated messages to a handler of every type: none may crash,
// every one is either delivered valid or dropped and counted.
TEST(Bus, FuzzEveryHandler) {
  Bus bus(kInProcessUrl);
  int warnings = 0;
  bus.set_warning_sink([&](const std::string&) { ++warnings; });
  std::map<std::string, int> delivered;
  std::map<std::string, std::vector<unsigned char>> valid;
  auto add = [&](const std::string& ch, auto sample) {
    using T = decltype(sample);
    valid[ch] = encode(sample);
    bus.subscribe<T>(ch, [&delivered, ch](const T& m) {
      EXPECT_EQ(check_message(m), "") << ch;
      ++delivered[ch];
    });
  };
  add("F_SCAN", sample_scan(360));
  add("F_ODOM", sample_odom());
  add("F_CMD", sample_cmd());
  add("F_POSE", sample_pose());
  add("F_MAP", sample_grid());
  add("F_GOAL", sample_goal());
  add("F_TRUTH", sample_truth());
  add("F_POLICY", sample_policy());
  add("F_EVENT", sample_event());
  add("F_CAMERA", sample_camera());

  Rng rng(2024);
  int sent = 0;
  for (const auto& [ch, good] : valid) {
    for (int k = 0; k < 1500; ++k) {
      std::vector<unsigned char> m(good);
      switch (k % 5) {
        case 0: {  // random bytes, sometimes with the right type hash in front
          m.resize(static_cast<size_t>(rng.uniform_int(0, 3000)));
          for (auto& b : m) b = static_cast<unsigned char>(rng.uniform_int(0, 255));
          if (k % 2 && m.size() >= 8) std::copy(good.begin(), good.begin() + 8, m.begin());
          break;
        }
        case 1: {  // bit flips
          for (int f = rng.uniform_int(1, 8); f > 0; --f)
            m[static_cast<size_t>(rng.uniform_int(0, static_cast<int>(m.size()) - 1))] ^=
                static_cast<unsigned char>(1 << rng.uniform_int(0, 7));
          break;
        }
        case 2:  // truncation
          m.resize(static_cast<size_t>(rng.uniform_int(0, static_cast<int>(good.size()) - 1)));
          break;
        case 3: {  // a random int32 written over a random aligned place (counts, lengths)
          if (m.size() >= 12) {
            const int off = 8 + 4 * rng.uniform_int(0, static_cast<int>(m.size() - 12) / 4);
            const std::uint32_t v = static_cast<std::uint32_t>(rng.uniform_int(-2000000000, 2000000000));
            for (int i = 0; i < 4; ++i) m[off + i] = static_cast<unsigned char>(v >> (24 - 8 * i));
          }
          break;
        }
        default: {  // extra bytes appended or inserted
          const size_t at = static_cast<size_t>(rng.uniform_int(0, static_cast<int>(m.size())));
          m.insert(m.begin() + static_cast<long>(at), static_cast<size_t>(rng.uniform_int(1, 64)),
                   static_cast<unsigned char>(rng.uniform_int(0, 255)));
        }
      }
      bus.publish_raw(ch, m.data(), m.size());
      ++sent;
      if (k % 100 == 0) bus.handle_pending();
    }
  }
  bus.handle_pending();
  std::uint64_t received = 0, dropped = 0;
  int got = 0;
  for (const auto& [ch, st] : bus.stats()) {
    received += st.received;
    dropped += st.dropped;
    EXPECT_EQ(st.received, st.dropped + static_cast<std::uint64_t>(delivered[ch])) << ch;
    EXPECT_GT(st.dropped, 500u) << ch;  // most mutations are caught
    got += delivered[ch];
  }
  EXPECT_EQ(received, static_cast<std::uint64_t>(sent));
  EXPECT_EQ(dropped + static_cast<std::uint64_t>(got), static_cast<std::uint64_t>(sent));
  EXPECT_EQ(bus.total_handler_errors(), 0u);
  EXPECT_LT(warnings, static_cast<int>(valid.size()) * 10);  // rate-limited: 5 per channel, then every 1000th
}

TEST(Staleness, ReportsChannelsThatStopAndComeBack) {
  StalenessMonitor m({channel::kScan, channel::kOdom}, 0.5, 0);
  m.seen(channel::kScan, 100000);
  m.seen(channel::kOdom, 100000);
  EXPECT_FALSE(m.any_stale(500000));
  EXPECT_TRUE(m.transitions(500000).empty());
  m.seen(channel::kOdom, 700000);
  EXPECT_EQ(m.stale(700000), std::vector<std::string>{channel::kScan});
  const auto t = m.transitions(700000);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NE(t[0].find("SCAN: no message for 0.60 s"), std::string::npos) << t[0];
  EXPECT_TRUE(m.transitions(800000).empty());  // said once
  m.seen(channel::kScan, 900000);
  EXPECT_EQ(m.transitions(900000), std::vector<std::string>{"SCAN: receiving again"});
  // Before any message, the watch starts from the start time.
  StalenessMonitor fresh({channel::kScan}, 0.5, 1000000);
  EXPECT_FALSE(fresh.any_stale(1400000));
  EXPECT_TRUE(fresh.any_stale(1600000));
}

TEST(Log, WritesWhatTheBusCarriesAndReadsItBack) {
  const auto path = (std::filesystem::temp_directory_path() / "activeslam_log_test.lcmlog").string();
  std::int64_t clock = 0;
  {
    Bus bus(kInProcessUrl);
    LogWriter log(bus, path, [&] { return clock; });
    for (int i = 0; i < 10; ++i) {
      clock = i * 200000;
      auto c = sample_cmd();
      c.utime = clock;
      bus.publish(channel::kCmdVel, c);
      bus.publish(channel::kScan, sample_scan());
      bus.handle_pending();
    }
    EXPECT_EQ(log.events(), 20u);
  }
  LogContents c = read_log(path);
  EXPECT_EQ(c.error, "");
  ASSERT_EQ(c.events.size(), 20u);
  EXPECT_EQ(c.events[2].channel, channel::kCmdVel);
  EXPECT_EQ(c.events[2].timestamp_utime, 200000);
  EXPECT_EQ(c.events[3].data, encode(sample_scan()));

  // Cut the file inside the last event: the events before it are kept, the cut is reported.
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 10);
  c = read_log(path);
  EXPECT_EQ(c.events.size(), 19u);
  EXPECT_NE(c.error.find("corrupt or truncated after event 19"), std::string::npos) << c.error;
  {
    std::ofstream garbage(path, std::ios::trunc);
    garbage << "this is not an LCM log at all";
  }
  c = read_log(path);
  EXPECT_TRUE(c.events.empty());
  EXPECT_NE(c.error, "");
  std::filesystem::remove(path);
  EXPECT_THROW(read_log(path), std::runtime_error);
  EXPECT_THROW(LogWriter(*std::make_unique<Bus>(kInProcessUrl), "/nonexistent/dir/x.lcmlog", {}),
               std::runtime_error);
}

}  // namespace
}  // namespace activeslam::bus
