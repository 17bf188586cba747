// Writes the generated part of the seed corpora: one encoded message of every LCM type
// (fuzz/corpus/lcm, the first byte picking the type as lcm_fuzz.cpp reads it) and small
// rawlogs in both of MRPT's layouts, gzip and plain (fuzz/corpus/rawlog). The fuzzer learns
// much more from a plain rawlog: its mutations of a gzip stream mostly fail the checksum.
//   build/activeslam_fuzz_make_seeds fuzz/corpus

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "activeslam/bus/messages.hpp"
#include "activeslam/slam/rawlog.hpp"

namespace {

using namespace activeslam;
namespace fs = std::filesystem;

template <class T>
void write_lcm(const fs::path& dir, int type, const std::string& name, const T& msg) {
  const std::string why = bus::check_message(msg);
  if (!why.empty()) {
    std::fprintf(stderr, "%s: the sample is invalid: %s\n", name.c_str(), why.c_str());
    std::exit(1);
  }
  std::vector<char> buf(static_cast<size_t>(msg.getEncodedSize()) + 1);
  buf[0] = static_cast<char>(type);
  msg.encode(buf.data() + 1, 0, msg.getEncodedSize());
  std::ofstream(dir / (name + ".lcm"), std::ios::binary).write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

sensors::LaserScan scan(int beams, double phase) {
  sensors::LaserScan s;
  s.angle_min_rad = -M_PI / 2;
  s.angle_increment_rad = M_PI / (beams - 1);
  s.range_min_m = 0.1;
  s.range_max_m = 5.0;
  for (int i = 0; i < beams; ++i)
    s.ranges_m.push_back(i % 7 == 3 ? INFINITY : static_cast<float>(2.0 + std::sin(i * 0.3 + phase)));
  return s;
}

void lcm_seeds(const fs::path& dir) {
  fs::create_directories(dir);
  sensors::LaserScan s = scan(9, 0.0);
  s.utime = 200000;
  write_lcm(dir, 0, "laser_scan", bus::to_lcm(s, 0.1));
  sensors::OdometryReading o;
  o.utime = 200000;
  o.X_OR = {0.5, -0.25, 0.3};
  o.v_mps = 0.2;
  o.omega_radps = -0.1;
  write_lcm(dir, 1, "odometry", bus::to_lcm(o));
  velocity_command_t v;
  v.utime = 200000;
  v.v_mps = 0.4;
  v.omega_radps = 0.26;
  write_lcm(dir, 2, "velocity_command", v);
  write_lcm(dir, 3, "pose_estimate", bus::make_pose(200000, {1.0, 2.0, 0.5}, {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.001}, 30, 27.5));
  slam::OccupancyGrid g;
  g.width = 4;
  g.height = 3;
  g.resolution_m = 0.05;
  g.origin_x_m = -0.1;
  g.origin_y_m = -0.075;
  g.cells = {-1, 0, 100, 50, -1, -1, 0, 0, 100, 100, 3, -1};
  write_lcm(dir, 4, "occupancy_grid", bus::to_lcm(g, 200000));
  goal_t goal;
  goal.utime = 0;
  goal.x_m = 3.0;
  goal.y_m = -1.5;
  goal.tolerance_m = 0.3;
  goal.frame_id = "map";
  write_lcm(dir, 5, "goal", goal);
  sim::GroundTruth gt;
  gt.utime = 200000;
  gt.X_WR = {1.0, 1.0, 0.1};
  gt.v_mps = 0.3;
  gt.obstacles.push_back({});
  gt.obstacles.back().type = sim::ObstacleType::kPerson;
  gt.obstacles.back().X_WO = {2.0, 3.0, -1.0};
  gt.obstacles.push_back({});
  gt.obstacles.back().index = 1;
  gt.obstacles.back().X_WO = {4.0, 1.0, 0.0};
  write_lcm(dir, 6, "ground_truth", bus::to_lcm(gt));
  policy_decision_t p;
  p.utime = 200000;
  p.num_q = 3;
  p.action = 1;
  p.v_mps = 0.4;
  p.omega_radps = 0.0;
  p.q_values = {0.5f, 1.5f, -2.0f};
  p.mode = "d3qn";
  write_lcm(dir, 7, "policy_decision", p);
  episode_event_t e;
  e.utime = 200000;
  e.step = 12;
  e.type = episode_event_t::COLLISION;
  e.seed = 7;
  e.world = "four_static";
  e.detail = "obstacle 2 (cylinder)";
  write_lcm(dir, 8, "episode_event", e);
  camera_image_t c;
  c.utime = 200000;
  c.width_px = 3;
  c.height_px = 2;
  c.num_bytes = 18;
  c.fx_px = 2.5;
  c.mount_height_m = 0.3;
  c.mount_x_m = 0.1;
  c.data.assign(18, 0x7f);
  c.frame_id = "camera";
  write_lcm(dir, 9, "camera_image", c);
}

slam::Rawlog sample_log() {
  slam::Rawlog log;
  log.first_utime = 1600000000000000;
  log.X_RL = {0.1, 0.0, 0.0};
  for (int k = 0; k < 3; ++k) {
    slam::RawlogStep st;
    st.scan = scan(12, k * 0.2);
    st.scan.utime = k * 200000;
    st.odom.utime = st.scan.utime;
    st.odom.X_OR = {0.1 * k, 0.0, 0.05 * k};
    log.steps.push_back(st);
  }
  return log;
}

// The observations-only layout (an odometry observation, then a scan), which write_rawlog
// does not write.
void write_observations_only(const fs::path& path) {
  mrpt::io::CFileOutputStream f(path.string());
  auto arch = mrpt::serialization::archiveFrom(f);
  const slam::Rawlog log = sample_log();
  for (const auto& st : log.steps) {
    const auto t = mrpt::Clock::fromDouble(1.6e9 + st.scan.utime * 1e-6);
    mrpt::obs::CObservationOdometry od;
    od.timestamp = t;
    od.odometry = mrpt::poses::CPose2D(st.odom.X_OR.x, st.odom.X_OR.y, st.odom.X_OR.yaw);
    arch << od;
    mrpt::obs::CObservation2DRangeScan o;
    o.timestamp = t;
    o.aperture = static_cast<float>(M_PI);
    o.maxRange = 5.0f;
    o.resizeScan(st.scan.ranges_m.size());
    for (size_t i = 0; i < st.scan.ranges_m.size(); ++i) {
      const bool ok = std::isfinite(st.scan.ranges_m[i]);
      o.setScanRange(i, ok ? st.scan.ranges_m[i] : 5.0f);
      o.setScanRangeValidity(i, ok);
    }
    arch << o;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR (fuzz/corpus)\n", argv[0]);
    return 2;
  }
  const fs::path root(argv[1]);
  lcm_seeds(root / "lcm");
  fs::create_directories(root / "rawlog");
  const fs::path gz = root / "rawlog" / "actions_observations.rawlog.gz";
  slam::write_rawlog(gz.string(), sample_log(), {});
  {
    mrpt::io::CFileGZInputStream in(gz.string());
    std::ofstream plain(root / "rawlog" / "actions_observations.rawlog", std::ios::binary);
    char buf[4096];
    for (size_t n; (n = in.Read(buf, sizeof buf)) > 0;) plain.write(buf, static_cast<std::streamsize>(n));
  }
  write_observations_only(root / "rawlog" / "observations_only.rawlog");
  return 0;
}
