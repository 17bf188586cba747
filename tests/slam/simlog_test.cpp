// Simulated rawlogs: the route follower, the rawlog writer against the reader (what MRPT's
// serialization gives back is what was simulated), and the ground-truth file checks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "activeslam/common/config_error.hpp"
#include "activeslam/sim/route.hpp"
#include "activeslam/sim/simulator.hpp"
#include "activeslam/sim/world_io.hpp"
#include "activeslam/slam/rawlog.hpp"

namespace activeslam {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("activeslam_simlog_test_" + name)).string();
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string p = temp_path(name);
  std::ofstream(p) << text;
  return p;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

sim::WorldSpec four_static() {
  sim::WorldSpec w = sim::load_world_file(ACTIVESLAM_WORLDS_DIR "/four_static.yaml");
  w.max_steps = 10000;
  return w;
}

// Drives four_static's robot along `waypoints` and records every step as activeslam_simlog does.
slam::Rawlog drive(sim::WorldSpec w, const std::vector<Vec2>& waypoints) {
  sim::Simulator sim(w, 3);
  sim::Route route;
  route.source = "test";
  route.waypoints = waypoints;
  slam::Rawlog log;
  log.X_RL = w.lidar.X_RL;
  log.first_utime = 1'577'836'800'123'456;
  auto record = [&] { log.steps.push_back({sim.scan(), sim.odometry()}); };
  record();
  sim::drive_route(sim, route, record);
  return log;
}

TEST(Route, FollowsTheWaypointsAndEndsWithinToleranceOfTheLast) {
  sim::Simulator sim(four_static(), 1);
  sim::Route route;
  route.source = "test";
  route.waypoints = {{3.0, 0.8}, {3.0, 1.4}};
  int calls = 0;
  const int steps = sim::drive_route(sim, route, [&] { ++calls; });
  EXPECT_EQ(steps, calls);
  EXPECT_GT(steps, 10);
  const Pose2 p = sim.ground_truth().X_WR;
  EXPECT_LT(std::hypot(p.x - 3.0, p.y - 1.4), route.follower.waypoint_tolerance_m + 1e-9);
}

TEST(Route, AWallOnTheWayOrAWaypointNeverReachedIsAnErrorNamingTheWaypoint) {
  sim::Route route;
  route.source = "r.yaml";
  route.waypoints = {{3.0, 0.8}, {3.0, -1.0}};  // the second behind the south wall
  {
    sim::Simulator sim(four_static(), 1);
    const std::string e = error_of([&] { sim::drive_route(sim, route, [] {}); });
    EXPECT_NE(e.find("r.yaml: waypoints[1] (3, -1)"), std::string::npos) << e;
    EXPECT_NE(e.find("hits"), std::string::npos) << e;
  }
  route.waypoints = {{3.0, 0.8}, {3.0, 2.5}};
  route.follower.waypoint_timeout_s = 2.0;  // 1.7 m at 0.4 m/s takes 4 s
  {
    sim::Simulator sim(four_static(), 1);
    const std::string e = error_of([&] { sim::drive_route(sim, route, [] {}); });
    EXPECT_NE(e.find("r.yaml: waypoints[0] (3, 0.8): not reached within 2"), std::string::npos) << e;
  }
}

TEST(Route, FilesAndInlineRoutesAreReadStrictly) {
  const std::string good = write_file("good.yaml", "waypoints: [[1, 2], [3, 4]]\nspeed_mps: 0.3\n");
  const sim::Route r = sim::load_route(good);
  ASSERT_EQ(r.waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(r.waypoints[1].y, 4.0);
  EXPECT_DOUBLE_EQ(r.follower.speed_mps, 0.3);
  EXPECT_EQ(sim::load_route("[[5, 6]]").waypoints.at(0).x, 5.0);
  const std::string typo = write_file("typo.yaml", "waypoints: [[1, 2]]\nsped_mps: 0.3\n");
  std::string e = error_of([&] { sim::load_route(typo); });
  EXPECT_NE(e.find(typo), std::string::npos) << e;
  EXPECT_NE(e.find("sped_mps"), std::string::npos) << e;
  const std::string bad = write_file("bad.yaml", "waypoints: [[1, 2], [3]]\n");
  e = error_of([&] { sim::load_route(bad); });
  EXPECT_NE(e.find("waypoints[1]"), std::string::npos) << e;
  e = error_of([&] { sim::load_route("/nonexistent/route.yaml"); });
  EXPECT_NE(e.find("/nonexistent/route.yaml: no such route file"), std::string::npos) << e;
  e = error_of([&] { sim::load_route("[[1, 2], [3, x]]"); });
  EXPECT_NE(e.find("--route"), std::string::npos) << e;
  EXPECT_NE(e.find("waypoints[1][1]"), std::string::npos) << e;
}

TEST(SimulatedRawlog, ReadsBackTheSameRangesAlongTheSameDirectionsTimesAndOdometry) {
  sim::WorldSpec w = four_static();
  w.lidar.X_RL = {0.05, -0.02, 0.1};  // a mount off the centre and turned
  w.lidar.dropout_prob = 0.05;         // some beams without a return
  w.lidar.range_max_m = 3.0;           // and some out of range
  const slam::Rawlog log = drive(w, {{2.0, 0.8}});
  ASSERT_GE(log.steps.size(), 10u);
  const std::string path = temp_path("round_trip.rawlog");
  slam::write_rawlog(path, log, {});
  const slam::Rawlog back = slam::read_rawlog(path);

  EXPECT_EQ(back.format, "actions-observations");
  EXPECT_EQ(back.first_utime, log.first_utime);
  ASSERT_EQ(back.steps.size(), log.steps.size());
  EXPECT_NEAR(back.X_RL.x, w.lidar.X_RL.x, 1e-12);
  EXPECT_NEAR(back.X_RL.y, w.lidar.X_RL.y, 1e-12);
  int invalid = 0;
  for (std::size_t k = 0; k < log.steps.size(); ++k) {
    const auto& a = log.steps[k];
    const auto& b = back.steps[k];
    EXPECT_EQ(b.scan.utime, a.scan.utime) << k;
    EXPECT_EQ(b.odom.utime, a.scan.utime) << k;
    EXPECT_NEAR(b.odom.X_OR.x, a.odom.X_OR.x, 1e-9) << k;
    EXPECT_NEAR(b.odom.X_OR.y, a.odom.X_OR.y, 1e-9) << k;
    EXPECT_NEAR(wrap_angle(b.odom.X_OR.yaw - a.odom.X_OR.yaw), 0.0, 1e-9) << k;
    ASSERT_EQ(b.scan.ranges_m.size(), a.scan.ranges_m.size());
    EXPECT_FLOAT_EQ(b.scan.range_max_m, a.scan.range_max_m);
    for (std::size_t i = 0; i < a.scan.ranges_m.size(); ++i) {
      const float ra = a.scan.ranges_m[i], rb = b.scan.ranges_m[i];
      if (std::isfinite(ra)) {
        EXPECT_EQ(rb, ra) << "scan " << k << " beam " << i;
      } else {
        EXPECT_EQ(rb, std::numeric_limits<float>::infinity()) << "scan " << k << " beam " << i;
        ++invalid;
      }
      // The beam's direction in the robot frame: the mount's yaw plus the beam's angle.
      const double da = log.X_RL.yaw + a.scan.angle_min_rad + i * a.scan.angle_increment_rad;
      const double db = back.X_RL.yaw + b.scan.angle_min_rad + i * b.scan.angle_increment_rad;
      EXPECT_NEAR(wrap_angle(db - da), 0.0, 2e-6) << "beam " << i;  // MRPT's float aperture
    }
  }
  EXPECT_GT(invalid, 0);
  fs::remove(path);
}

TEST(GuardedRawlog, ReadsWhatTheReaderReadsAndTurnsMrptCrashesAndHugeAllocationsIntoErrors) {
  const std::string path = temp_path("guarded.rawlog");
  slam::write_rawlog(path, drive(four_static(), {{1.0, 0.3}}), {});
  const slam::Rawlog plain = slam::read_rawlog(path), guarded = slam::read_rawlog_guarded(path);
  ASSERT_GE(plain.steps.size(), 3u);
  ASSERT_EQ(guarded.steps.size(), plain.steps.size());
  EXPECT_EQ(guarded.steps.back().scan.ranges_m, plain.steps.back().scan.ranges_m);
  EXPECT_EQ(guarded.first_utime, plain.first_utime);
  // The probe program's verdict is the one given: a probe that fails (/bin/false) refuses a
  // good file, and a missing probe is named.
  for (const std::string probe : {"/bin/false", "/nonexistent/activeslam_rawlog_probe"}) {
    try {
      slam::read_rawlog_guarded(path, 0, probe);
      ADD_FAILURE() << "read with the probe " << probe;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), path);
      const std::string why = probe == "/bin/false" ? "MRPT's reader failed on it" : probe + ", which reads it";
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
#if defined(__SANITIZE_ADDRESS__)
  // Under AddressSanitizer the child's SIGSEGV and failed allocation are ASan's to report (a
  // report file and exit 86, by design of the sanitized run), not a signal or bad_alloc the
  // guard could see; the normal build runs the rest of this test.
  GTEST_SKIP() << "MRPT's crashes in the child are AddressSanitizer's to report in this build";
#endif
  // Inputs the rawlog fuzz target found: MRPT dereferences null on the first two (SIGSEGV in
  // this very process with read_rawlog) and asks for gigabytes on the third.
  const fs::path upstream = fs::path(ACTIVESLAM_FUZZ_DIR) / "upstream" / "rawlog";
  for (const char* name : {"segv-action_collection_null_action.rawlog", "segv-robot_movement_null_pdf.rawlog"}) {
    const std::string bad = (upstream / name).string();
    try {
      slam::read_rawlog_guarded(bad);
      ADD_FAILURE() << name << " was read";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), bad);
      EXPECT_NE(std::string(e.what()).find("crashed"), std::string::npos) << e.what();
    }
  }
  // MRPT turns the failed allocation inside the child's limit into its own exception: the
  // reader's refusal, as read_rawlog gives it without a limit after gigabytes.
  const std::string huge = (upstream / "oom-range_scan_count.rawlog").string();
  try {
    slam::read_rawlog_guarded(huge, std::size_t{256} << 20);
    ADD_FAILURE() << "the out-of-memory input was read";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), huge);
    EXPECT_NE(std::string(e.what()).find("truncated or corrupt rawlog"), std::string::npos) << e.what();
  }
  // A refusal of the reader's own comes through as it is.
  const std::string none = temp_path("none.rawlog");
  EXPECT_EQ(error_of([&] { slam::read_rawlog_guarded(none); }), error_of([&] { slam::read_rawlog(none); }));
}

TEST(SimulatedRawlog, AZeroFirstTimestampOrAnUnwritablePathIsAnError) {
  slam::Rawlog log = drive(four_static(), {{1.2, 0.8}});
  const std::string path = temp_path("zero.rawlog");
  log.first_utime = 0;
  EXPECT_NE(error_of([&] { slam::write_rawlog(path, log, {}); }).find("first_utime"),
            std::string::npos);
  log.first_utime = 1;
  EXPECT_NE(error_of([&] { slam::write_rawlog("/nonexistent/x.rawlog", log, {}); })
                .find("/nonexistent/x.rawlog"),
            std::string::npos);
}

TEST(GroundTruth, WrittenStampsAreExactAndTheFileReadsBack) {
  const std::string path = temp_path("gt.txt");
  slam::write_ground_truth_txt(path, {{1'577'836'800'000'001, {0, 0, 0}},
                                      {1'577'836'800'200'000, {0.08, -0.01, 0.5}}});
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "1577836800.000001 0.000000 0.000000 0.000000");
  const auto gt = slam::read_ground_truth_txt(path);
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_DOUBLE_EQ(gt[1].second.yaw, 0.5);
  fs::remove(path);
}

TEST(GroundTruth, AMissingFileOrOtherThanFourColumnsIsAnErrorNamingTheFileAndLine) {
  std::string e = error_of([] { slam::read_ground_truth_txt("/nonexistent/gt.txt"); });
  EXPECT_NE(e.find("/nonexistent/gt.txt"), std::string::npos) << e;
  const std::string five = write_file("five.txt", "1.0 0 0 0\n1.2 0 0 0 7\n");
  e = error_of([&] { slam::read_ground_truth_txt(five); });
  EXPECT_NE(e.find(five + ":2"), std::string::npos) << e;
  EXPECT_NE(e.find("4 numbers"), std::string::npos) << e;
  const std::string three = write_file("three.txt", "% t x y yaw\n1.0 0 0\n");
  e = error_of([&] { slam::read_ground_truth_txt(three); });
  EXPECT_NE(e.find(three + ":2"), std::string::npos) << e;
}

TEST(GroundTruth, ThatDoesNotCoverTheLogIsAnErrorNamingTheFileAndTheScan) {
  slam::Rawlog log;
  log.path = "x.rawlog";
  log.first_utime = 100'000'000;  // 100 s
  for (int k = 0; k < 10; ++k) {
    slam::RawlogStep st;
    st.scan.utime = k * 200'000;  // 100.0 to 101.8 s
    log.steps.push_back(st);
  }
  std::vector<std::pair<double, Pose2>> gt;
  for (int k = 0; k < 10; ++k) gt.push_back({100.0 + 0.2 * k, {}});
  EXPECT_NO_THROW(slam::check_ground_truth_covers(log, gt, "gt.txt"));
  gt.resize(5);  // up to 100.8 s
  std::string e = error_of([&] { slam::check_ground_truth_covers(log, gt, "gt.txt"); });
  EXPECT_EQ(e.rfind("gt.txt", 0), 0u) << e;
  EXPECT_NE(e.find("scan 7 of 10"), std::string::npos) << e;  // 101.4 s: 0.6 s after 100.8
  for (auto& g : gt) g.first += 1000.0;  // another log's clock
  e = error_of([&] { slam::check_ground_truth_covers(log, gt, "gt.txt"); });
  EXPECT_NE(e.find("scan 0 of 10"), std::string::npos) << e;
}

}  // namespace
}  // namespace activeslam
