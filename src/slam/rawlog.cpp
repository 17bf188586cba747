#include "activeslam/slam/rawlog.hpp"

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/system/datetime.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "activeslam/common/config_error.hpp"

namespace activeslam::slam {

namespace {

using mrpt::obs::CObservation2DRangeScan;

sensors::LaserScan to_scan(const CObservation2DRangeScan& o) {
  sensors::LaserScan s;
  const size_t n = o.getScanSize();
  // MRPT's own convention for scoring: beam i at -aperture/2 + i * aperture/(N-1),
  // counter-clockwise when rightToLeft.
  const double inc = n > 1 ? o.aperture / (n - 1) : 0.0;
  s.angle_min_rad = o.rightToLeft ? -o.aperture / 2 : o.aperture / 2;
  s.angle_increment_rad = o.rightToLeft ? inc : -inc;
  s.range_min_m = 0.0;
  s.range_max_m = o.maxRange;
  s.ranges_m.resize(n);
  for (size_t i = 0; i < n; ++i)
    s.ranges_m[i] = o.getScanRangeValidity(i) ? o.getScanRange(i)
                                              : std::numeric_limits<float>::infinity();
  return s;
}

Pose2 mount_of(const CObservation2DRangeScan& o) {
  return {o.sensorPose.x(), o.sensorPose.y(), o.sensorPose.yaw()};
}

}  // namespace

Rawlog read_rawlog(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw ConfigError(path, "", "no such rawlog file");
  if (fs::is_directory(path)) throw ConfigError(path, "", "is a directory, not a rawlog");
  mrpt::io::CFileGZInputStream in;
  if (!in.open(path)) throw ConfigError(path, "", "cannot open the rawlog");
  auto arch = mrpt::serialization::archiveFrom(in);

  Rawlog out;
  out.path = path;
  Pose2 odom;                // cumulative, from actions or odometry observations
  bool have_mount = false, have_time = false;
  std::size_t objects = 0;
  auto add_scan = [&](const CObservation2DRangeScan& o) {
    const std::int64_t t =
        static_cast<std::int64_t>(mrpt::Clock::toDouble(o.timestamp) * 1e6);
    if (!have_time) {
      out.first_utime = t;
      have_time = true;
    }
    if (!have_mount) {
      out.X_RL = mount_of(o);
      have_mount = true;
    }
    RawlogStep st;
    st.scan = to_scan(o);
    st.scan.utime = t - out.first_utime;
    st.odom.utime = st.scan.utime;
    st.odom.X_OR = odom;
    out.steps.push_back(std::move(st));
  };

  for (;;) {
    mrpt::serialization::CSerializable::Ptr obj;
    const auto before = in.getPosition();
    try {
      arch >> obj;
    } catch (const std::exception& e) {
      // The end of the file between two objects is the normal end; anywhere else the file
      // was cut or damaged. (checkEOF() does not know before a read is tried.)
      if (in.getPosition() == before && objects > 0) break;
      if (objects == 0)
        throw ConfigError(path, "", "not a rawlog (cannot read an MRPT object from it)");
      std::string what = e.what();
      const auto nl = what.find("Message:");
      if (nl != std::string::npos) what = what.substr(nl + 9);
      what = what.substr(0, what.find('\n'));
      throw ConfigError(path, "object " + std::to_string(objects),
                        "truncated or corrupt rawlog (" + what + ")");
    }
    ++objects;
    if (auto acts = std::dynamic_pointer_cast<mrpt::obs::CActionCollection>(obj)) {
      out.format = "actions-observations";
      if (auto mv = acts->getBestMovementEstimation()) {
        const mrpt::poses::CPose2D d = mv->poseChange->getMeanVal();
        odom = odom * Pose2{d.x(), d.y(), d.phi()};
      }
    } else if (auto sf = std::dynamic_pointer_cast<mrpt::obs::CSensoryFrame>(obj)) {
      if (auto scan = sf->getObservationByClass<CObservation2DRangeScan>()) add_scan(*scan);
    } else if (auto od = std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(obj)) {
      out.format = "observations-only";
      odom = {od->odometry.x(), od->odometry.y(), od->odometry.phi()};
    } else if (auto sc = std::dynamic_pointer_cast<CObservation2DRangeScan>(obj)) {
      if (out.format.empty()) out.format = "observations-only";
      add_scan(*sc);
    }
  }
  if (objects == 0) throw ConfigError(path, "", "empty file: not a rawlog");
  if (out.steps.empty()) throw ConfigError(path, "", "the rawlog holds no 2D laser scans");
  return out;
}

std::vector<std::pair<double, Pose2>> read_ground_truth_txt(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", "cannot open the ground-truth file");
  std::vector<std::pair<double, Pose2>> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#' || line[0] == '%') continue;
    std::istringstream ss(line);
    double t, x, y, yaw;
    if (!(ss >> t >> x >> y >> yaw) || !std::isfinite(t + x + y + yaw))
      throw ConfigError(path + ":" + std::to_string(n), "",
                        "expected 'timestamp x y yaw', got '" + line.substr(0, 60) + "'");
    out.push_back({t, {x, y, yaw}});
  }
  if (out.empty()) throw ConfigError(path, "", "no ground-truth poses");
  return out;
}

}  // namespace activeslam::slam
