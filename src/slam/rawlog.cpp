#include "activeslam/slam/rawlog.hpp"

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/system/datetime.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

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
  // MRPT reads the flag as a raw byte: from a corrupt file it may hold neither 0 nor 1, and
  // loading such a bool is undefined. Its byte is read instead, nonzero meaning true.
  unsigned char right_to_left_byte;
  static_assert(sizeof o.rightToLeft == 1);
  std::memcpy(&right_to_left_byte, &o.rightToLeft, 1);
  const bool right_to_left = right_to_left_byte != 0;
  s.angle_min_rad = right_to_left ? -o.aperture / 2 : o.aperture / 2;
  s.angle_increment_rad = right_to_left ? inc : -inc;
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

// MRPT's timestamps count 100 ns ticks; converting through double seconds (Clock::toDouble)
// loses about a microsecond at today's dates, so times go through integer µs here.
const mrpt::Clock::time_point kUnixEpoch = mrpt::Clock::fromDouble(0.0);

std::int64_t to_utime(mrpt::Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::microseconds>(t - kUnixEpoch).count();
}

mrpt::Clock::time_point from_utime(std::int64_t utime) {
  return kUnixEpoch + std::chrono::microseconds(utime);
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
    const std::string where = "object " + std::to_string(objects - 1) + ": CObservation2DRangeScan.";
    if (!(std::isfinite(o.aperture) && o.aperture >= 0.0f))
      throw ConfigError(path, where + "aperture", "expected a finite angle >= 0, got " + std::to_string(o.aperture));
    if (!(std::isfinite(o.maxRange) && o.maxRange > 0.0f))
      throw ConfigError(path, where + "maxRange", "expected a finite range > 0, got " + std::to_string(o.maxRange));
    const mrpt::poses::CPose3D& m = o.sensorPose;
    if (!std::isfinite(m.x() + m.y() + m.z() + m.yaw() + m.pitch() + m.roll()))
      throw ConfigError(path, where + "sensorPose", "expected finite numbers, got " + m.asString());
    const std::int64_t t = to_utime(o.timestamp);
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
    std::string extra;
    if (!(ss >> t >> x >> y >> yaw) || (ss >> extra) || !std::isfinite(t + x + y + yaw))
      throw ConfigError(path + ":" + std::to_string(n), "",
                        "expected the 4 numbers 'timestamp x y yaw', got '" + line.substr(0, 60) +
                            "'");
    out.push_back({t, {x, y, yaw}});
  }
  if (out.empty()) throw ConfigError(path, "", "no ground-truth poses");
  return out;
}

void check_ground_truth_covers(const Rawlog& log, const std::vector<std::pair<double, Pose2>>& gt,
                               const std::string& gt_path, double max_gap_s) {
  if (gt.empty()) throw ConfigError(gt_path, "", "no ground-truth poses");
  std::vector<double> stamps;
  stamps.reserve(gt.size());
  for (const auto& g : gt) stamps.push_back(g.first);
  std::sort(stamps.begin(), stamps.end());
  auto fmt = [](double t) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6f", t);
    return std::string(b);
  };
  for (std::size_t k = 0; k < log.steps.size(); ++k) {
    const double t = (log.first_utime + log.steps[k].scan.utime) * 1e-6;
    const auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
    double gap = std::numeric_limits<double>::infinity();
    if (it != stamps.end()) gap = *it - t;
    if (it != stamps.begin()) gap = std::min(gap, t - *std::prev(it));
    if (gap > max_gap_s)
      throw ConfigError(gt_path, "",
                        "does not cover the rawlog " + log.path + ": its poses span " +
                            fmt(stamps.front()) + " to " + fmt(stamps.back()) + " s, but scan " +
                            std::to_string(k) + " of " + std::to_string(log.steps.size()) +
                            " at " + fmt(t) + " s has none within " + fmt(max_gap_s) + " s");
  }
}

int probe_rawlog(const std::string& path, std::size_t headroom_bytes, int out_fd) {
  long pages = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld", &pages) != 1) pages = 0;
    std::fclose(f);
  }
  const auto limit = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + headroom_bytes;
  const rlimit rl{limit, limit};
  setrlimit(RLIMIT_AS, &rl);
  int code = 0;
  std::string msg;
  try {
    read_rawlog(path);
  } catch (const ConfigError& e) {
    code = 2;
    const std::string what = e.what();
    const std::size_t head = e.file().size() + 2 + (e.field().empty() ? 0 : e.field().size() + 2);
    msg = e.file() + '\0' + e.field() + '\0' + (head <= what.size() ? what.substr(head) : what);
  } catch (const std::bad_alloc&) {
    code = 3;
  } catch (const std::length_error&) {
    code = 3;
  } catch (const std::exception& e) {
    code = 4;
    msg = e.what();
  }
  for (std::size_t off = 0; off < msg.size();) {
    const ssize_t n = write(out_fd, msg.data() + off, msg.size() - off);
    if (n <= 0) break;
    off += static_cast<std::size_t>(n);
  }
  return code;
}

Rawlog read_rawlog_guarded(const std::string& path, std::size_t headroom_bytes,
                           std::string probe_program) {
  std::error_code ec;
  const auto file_bytes = std::filesystem::file_size(path, ec);
  if (ec) return read_rawlog(path);  // missing or unreadable: the reader's own error
  if (headroom_bytes == 0) headroom_bytes = std::max<std::size_t>(std::size_t{2} << 30, 100 * file_bytes);
  if (probe_program.empty())
    probe_program = (std::filesystem::read_symlink("/proc/self/exe", ec).parent_path() /
                     kRawlogProbeProgram).string();
  if (access(probe_program.c_str(), X_OK) != 0)
    throw ConfigError(path, "",
                      "cannot check it before reading: " + probe_program +
                          ", which reads it in a process of its own, is missing (bash tools/build.sh builds it)");

  // The probe is a program of its own, run afresh (not a fork: a fork of a process with
  // threads can inherit a lock one of them held). Its refusal comes back through a pipe as
  // file, field and problem, so this process throws the same ConfigError without reading
  // (and allocating for) the file again.
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return read_rawlog(path);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // The verdict on a descriptor of its own: MRPT may print to stdout while it reads.
  posix_spawn_file_actions_adddup2(&actions, fds[1], kRawlogProbeVerdictFd);
  std::string headroom = std::to_string(headroom_bytes);
  std::string program = probe_program, file = path;
  char* argv[] = {program.data(), file.data(), headroom.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (spawned != 0) {
    close(fds[0]);
    throw ConfigError(path, "", "cannot check it before reading: cannot run " + program + ": " +
                                    std::strerror(spawned));
  }
  std::string msg;
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR);)
    if (n > 0) msg.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw ConfigError(path, "",
                      std::string("MRPT's reader crashed on it (") + strsignal(WTERMSIG(status)) +
                          "): a corrupt rawlog");
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 4;
  if (code == 0) return read_rawlog(path);
  if (code == 2) {
    const std::size_t a = msg.find('\0'), b = a == std::string::npos ? a : msg.find('\0', a + 1);
    if (b != std::string::npos) throw ConfigError(msg.substr(0, a), msg.substr(a + 1, b - a - 1), msg.substr(b + 1));
  }
  if (code == 3)
    throw ConfigError(path, "",
                      "reading it would take more than " + std::to_string(headroom_bytes >> 20) +
                          " MiB: a count in the file is corrupt");
  throw ConfigError(path, "", "MRPT's reader failed on it: " + (msg.empty() ? std::string("no reason given") : msg));
}

namespace {

void write_steps(mrpt::io::CFileGZOutputStream& out, const Rawlog& log,
                 const RawlogWriteParams& params, const std::string& path) {
  using namespace mrpt::obs;
  auto arch = mrpt::serialization::archiveFrom(out);
  CActionRobotMovement2D::TMotionModelOptions motion;  // MRPT's default Gaussian model
  Pose2 prev_odom;
  for (std::size_t k = 0; k < log.steps.size(); ++k) {
    const RawlogStep& st = log.steps[k];
    const sensors::LaserScan& s = st.scan;
    const std::size_t n = s.ranges_m.size();
    if (n < 2 || !(std::fabs(s.angle_increment_rad) > 0.0))
      throw ConfigError(path, "steps[" + std::to_string(k) + "]",
                        "a scan needs two beams or more and an angle increment, got " +
                            std::to_string(n) + " beams");
    const auto stamp = from_utime(log.first_utime + s.utime);

    const Pose2 d = k == 0 ? Pose2{} : prev_odom.inverse() * st.odom.X_OR;
    prev_odom = st.odom.X_OR;
    CActionRobotMovement2D move;
    move.computeFromOdometry(mrpt::poses::CPose2D(d.x, d.y, d.yaw), motion);
    move.timestamp = stamp;
    CActionCollection acts;
    acts.insert(move);
    arch << acts;

    auto o = CObservation2DRangeScan::Create();
    o->sensorLabel = params.sensor_label;
    o->timestamp = stamp;
    const double inc = std::fabs(s.angle_increment_rad);
    o->aperture = static_cast<float>((n - 1) * inc);
    o->rightToLeft = s.angle_increment_rad > 0;
    o->maxRange = static_cast<float>(s.range_max_m);
    o->stdError = static_cast<float>(params.range_std_m);
    o->beamAperture = static_cast<float>(inc);
    const double middle = s.angle_min_rad + 0.5 * (n - 1) * s.angle_increment_rad;
    o->sensorPose = mrpt::poses::CPose3D(log.X_RL.x, log.X_RL.y, 0.0,
                                         wrap_angle(log.X_RL.yaw + middle), 0.0, 0.0);
    o->resizeScan(n);
    for (std::size_t i = 0; i < n; ++i) {
      const float r = s.ranges_m[i];
      const bool valid = std::isfinite(r);
      o->setScanRange(i, valid ? r : o->maxRange);
      o->setScanRangeValidity(i, valid);
    }
    CSensoryFrame sf;
    sf.insert(o);
    arch << sf;
  }
}

}  // namespace

void write_rawlog(const std::string& path, const Rawlog& log, const RawlogWriteParams& params) {
  if (log.first_utime <= 0)
    throw ConfigError(path, "first_utime",
                      "must be > 0 (MRPT reads a zero timestamp as none), got " +
                          std::to_string(log.first_utime));
  mrpt::io::CFileGZOutputStream out;
  if (!out.open(path)) throw ConfigError(path, "", "cannot write the rawlog");
  try {
    write_steps(out, log, params, path);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    std::string what = e.what();
    throw ConfigError(path, "", "cannot write the rawlog (" + what.substr(0, what.find('\n')) + ")");
  }
  out.close();
}

void write_ground_truth_txt(const std::string& path,
                            const std::vector<std::pair<std::int64_t, Pose2>>& poses) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw ConfigError(path, "", "cannot write the ground-truth file");
  for (const auto& [utime, p] : poses)
    std::fprintf(f, "%" PRId64 ".%06" PRId64 " %.6f %.6f %.6f\n", utime / 1000000,
                 utime % 1000000, p.x, p.y, p.yaw);
  if (std::fclose(f) != 0) throw ConfigError(path, "", "cannot write the ground-truth file");
}

}  // namespace activeslam::slam
