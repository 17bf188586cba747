#include "activeslam/bus/messages.hpp"

#include <cmath>
#include <initializer_list>

namespace activeslam::bus {

namespace {

std::string non_finite(std::initializer_list<std::pair<const char*, double>> fields) {
  for (const auto& [name, v] : fields)
    if (!std::isfinite(v)) return std::string(name) + " is " + std::to_string(v);
  return "";
}

std::string check_utime(std::int64_t utime) {
  return utime < 0 ? "utime is negative (" + std::to_string(utime) + ")" : "";
}

template <class V>
std::string check_count(const char* name, std::int32_t count, const V& array) {
  if (count < 0 || static_cast<std::size_t>(count) != array.size())
    return std::string(name) + " is " + std::to_string(count) + " but the array holds " +
           std::to_string(array.size());
  return "";
}

#define RETURN_IF(expr)          \
  do {                           \
    std::string why_ = (expr);   \
    if (!why_.empty()) return why_; \
  } while (0)

}  // namespace

std::string check_message(const activeslam::laser_scan_t& m) {
  RETURN_IF(check_utime(m.utime));
  RETURN_IF(check_count("num_ranges", m.num_ranges, m.ranges_m));
  if (m.num_ranges < 1) return "num_ranges is 0: a scan needs a beam";
  RETURN_IF(non_finite({{"angle_min_rad", m.angle_min_rad},
                        {"angle_increment_rad", m.angle_increment_rad},
                        {"time_increment_s", m.time_increment_s},
                        {"scan_time_s", m.scan_time_s},
                        {"range_min_m", m.range_min_m},
                        {"range_max_m", m.range_max_m}}));
  if (m.angle_increment_rad == 0.0 && m.num_ranges > 1) return "angle_increment_rad is 0";
  if (!(m.range_min_m >= 0.0 && m.range_min_m < m.range_max_m))
    return "range_min_m " + std::to_string(m.range_min_m) + " is not in [0, range_max_m " +
           std::to_string(m.range_max_m) + ")";
  // Ranges may be +-inf and NaN (REP-117); consumers skip NaN beams.
  return "";
}

std::string check_message(const activeslam::camera_image_t& m) {
  RETURN_IF(check_utime(m.utime));
  RETURN_IF(check_count("num_bytes", m.num_bytes, m.data));
  if (m.width_px < 2 || m.height_px < 2 || m.width_px > 4096 || m.height_px > 4096)
    return "width_px x height_px " + std::to_string(m.width_px) + "x" + std::to_string(m.height_px) +
           " is not within 2x2 and 4096x4096";
  if (static_cast<std::int64_t>(m.num_bytes) != std::int64_t{m.width_px} * m.height_px * 3)
    return "num_bytes " + std::to_string(m.num_bytes) + " is not width_px * height_px * 3 = " +
           std::to_string(std::int64_t{m.width_px} * m.height_px * 3);
  RETURN_IF(non_finite({{"fx_px", m.fx_px}, {"mount_height_m", m.mount_height_m}, {"mount_x_m", m.mount_x_m},
                        {"mount_y_m", m.mount_y_m}, {"mount_yaw_rad", m.mount_yaw_rad}}));
  if (!(m.fx_px > 0.0)) return "fx_px " + std::to_string(m.fx_px) + " is not positive";
  return "";
}

std::string check_message(const activeslam::odometry_t& m) {
  RETURN_IF(check_utime(m.utime));
  return non_finite({{"x_m", m.x_m},
                     {"y_m", m.y_m},
                     {"yaw_rad", m.yaw_rad},
                     {"v_mps", m.v_mps},
                     {"omega_radps", m.omega_radps}});
}

std::string check_message(const activeslam::velocity_command_t& m) {
  RETURN_IF(check_utime(m.utime));
  return non_finite({{"v_mps", m.v_mps}, {"omega_radps", m.omega_radps}});
}

std::string check_message(const activeslam::pose_estimate_t& m) {
  RETURN_IF(check_utime(m.utime));
  RETURN_IF(non_finite({{"x_m", m.x_m},
                        {"y_m", m.y_m},
                        {"yaw_rad", m.yaw_rad},
                        {"effective_sample_size", m.effective_sample_size}}));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!std::isfinite(m.covariance[i][j]))
        return "covariance[" + std::to_string(i) + "][" + std::to_string(j) + "] is " +
               std::to_string(m.covariance[i][j]);
  if (m.num_particles < 0) return "num_particles is negative";
  return "";
}

std::string check_message(const activeslam::occupancy_grid_t& m) {
  RETURN_IF(check_utime(m.utime));
  RETURN_IF(check_count("num_cells", m.num_cells, m.cells));
  if (m.width < 0 || m.height < 0 ||
      static_cast<std::int64_t>(m.width) * m.height != m.num_cells)
    return "width * height (" + std::to_string(m.width) + " * " + std::to_string(m.height) +
           ") is not num_cells (" + std::to_string(m.num_cells) + ")";
  RETURN_IF(non_finite({{"resolution_m", m.resolution_m},
                        {"origin_x_m", m.origin_x_m},
                        {"origin_y_m", m.origin_y_m},
                        {"origin_yaw_rad", m.origin_yaw_rad}}));
  if (!(m.resolution_m > 0.0)) return "resolution_m is not positive";
  for (std::size_t i = 0; i < m.cells.size(); ++i)
    if (m.cells[i] < -1 || m.cells[i] > 100)
      return "cells[" + std::to_string(i) + "] is " + std::to_string(m.cells[i]) +
             " (allowed: -1 unknown, 0..100)";
  return "";
}

std::string check_message(const activeslam::goal_t& m) {
  RETURN_IF(check_utime(m.utime));
  RETURN_IF(non_finite({{"x_m", m.x_m}, {"y_m", m.y_m}, {"tolerance_m", m.tolerance_m}}));
  if (!(m.tolerance_m > 0.0)) return "tolerance_m is not positive";
  return "";
}

std::string check_message(const activeslam::ground_truth_t& m) {
  RETURN_IF(check_utime(m.utime));
  RETURN_IF(check_count("num_obstacles", m.num_obstacles, m.obstacles));
  RETURN_IF(non_finite({{"x_m", m.x_m},
                        {"y_m", m.y_m},
                        {"yaw_rad", m.yaw_rad},
                        {"v_mps", m.v_mps},
                        {"omega_radps", m.omega_radps}}));
  for (const auto& o : m.obstacles) {
    RETURN_IF(non_finite({{"obstacles[].x_m", o.x_m},
                          {"obstacles[].y_m", o.y_m},
                          {"obstacles[].yaw_rad", o.yaw_rad}}));
    if (o.type < activeslam::obstacle_state_t::CYLINDER ||
        o.type > activeslam::obstacle_state_t::PERSON)
      return "obstacles[].type " + std::to_string(o.type) + " is not a known type";
  }
  return "";
}

std::string check_message(const activeslam::policy_decision_t& m) {
  RETURN_IF(check_utime(m.utime));
  RETURN_IF(check_count("num_q", m.num_q, m.q_values));
  RETURN_IF(non_finite({{"v_mps", m.v_mps}, {"omega_radps", m.omega_radps}}));
  for (std::size_t i = 0; i < m.q_values.size(); ++i)
    if (!std::isfinite(m.q_values[i]))
      return "q_values[" + std::to_string(i) + "] is " + std::to_string(m.q_values[i]);
  if (m.action < -1 || (m.num_q > 0 && m.action >= m.num_q))
    return "action " + std::to_string(m.action) + " is out of range";
  return "";
}

std::string check_message(const activeslam::episode_event_t& m) {
  RETURN_IF(check_utime(m.utime));
  if (m.type < activeslam::episode_event_t::START || m.type > activeslam::episode_event_t::SLAM_RECOVERED)
    return "type " + std::to_string(m.type) + " is not a known event";
  if (m.step < 0) return "step is negative";
  return "";
}

#undef RETURN_IF

namespace {
using F = WireField;
WireField fixed(int bytes) { return {F::kFixed, bytes, 0}; }
WireField count(int slot) { return {F::kCount, 4, slot}; }
WireField array(int slot, int elem_bytes) { return {F::kArray, elem_bytes, slot}; }
WireField str() { return {F::kString, 0, 0}; }
}  // namespace

// One line per type, in the field order of lcmtypes/*.lcm (a test walks encoded samples of
// every type through these and requires that they account for every byte).
template <>
const WireLayout& wire_layout<activeslam::laser_scan_t>() {
  static const WireLayout l{fixed(8), count(0), fixed(6 * 8), array(0, 4), str()};
  return l;
}
template <>
const WireLayout& wire_layout<activeslam::odometry_t>() {
  static const WireLayout l{fixed(8 + 5 * 8), str(), str()};
  return l;
}
template <>
const WireLayout& wire_layout<activeslam::velocity_command_t>() {
  static const WireLayout l{fixed(8 + 2 * 8)};
  return l;
}
template <>
const WireLayout& wire_layout<activeslam::pose_estimate_t>() {
  static const WireLayout l{fixed(8 + 4 + 3 * 8 + 9 * 8 + 8), str(), str()};
  return l;
}
template <>
const WireLayout& wire_layout<activeslam::occupancy_grid_t>() {
  static const WireLayout l{fixed(8 + 4 + 4), count(0), fixed(4 * 8), array(0, 1), str()};
  return l;
}
template <>
const WireLayout& wire_layout<activeslam::goal_t>() {
  static const WireLayout l{fixed(8 + 3 * 8), str()};
  return l;
}
template <>
const WireLayout& wire_layout<activeslam::ground_truth_t>() {
  static const WireLayout l{fixed(8), count(0), fixed(5 * 8), array(0, 4 + 1 + 3 * 8), str()};
  return l;
}
template <>
const WireLayout& wire_layout<activeslam::policy_decision_t>() {
  static const WireLayout l{fixed(8), count(0), fixed(4 + 2 * 8), array(0, 4), str()};
  return l;
}
template <>
const WireLayout& wire_layout<activeslam::camera_image_t>() {
  static const WireLayout l{fixed(8), count(0), fixed(4 + 4 + 5 * 8), array(0, 1), str()};
  return l;
}
template <>
const WireLayout& wire_layout<activeslam::episode_event_t>() {
  static const WireLayout l{fixed(8 + 4 + 1 + 8), str(), str()};
  return l;
}

std::string check_wire(const WireLayout& layout, const void* data, std::size_t size) {
  const auto* b = static_cast<const unsigned char*>(data);
  auto read_i32 = [b](std::size_t at) {
    return static_cast<std::int32_t>((std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
                                     (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]});
  };
  std::int64_t counts[4] = {0, 0, 0, 0};
  std::size_t pos = 8;  // the type hash, checked by decode()
  if (size < pos) return "truncated: " + std::to_string(size) + " bytes";
  for (const WireField& f : layout) {
    const std::size_t left = size - pos;
    switch (f.kind) {
      case WireField::kFixed:
        if (left < static_cast<std::size_t>(f.bytes)) return "truncated at byte " + std::to_string(pos);
        pos += f.bytes;
        break;
      case WireField::kCount: {
        if (left < 4) return "truncated at byte " + std::to_string(pos);
        const std::int32_t c = read_i32(pos);
        if (c < 0) return "negative array count " + std::to_string(c);
        counts[f.slot] = c;
        pos += 4;
        break;
      }
      case WireField::kArray: {
        const std::uint64_t need = static_cast<std::uint64_t>(counts[f.slot]) * f.bytes;
        if (need > left)
          return "array count " + std::to_string(counts[f.slot]) + " needs " + std::to_string(need) +
                 " bytes, " + std::to_string(left) + " left";
        pos += static_cast<std::size_t>(need);
        break;
      }
      case WireField::kString: {
        if (left < 4) return "truncated at byte " + std::to_string(pos);
        const std::int32_t len = read_i32(pos);
        pos += 4;
        if (len < 1 || static_cast<std::size_t>(len) > left - 4)
          return "string length " + std::to_string(len) + " does not fit the " +
                 std::to_string(left - 4) + " bytes left";
        if (b[pos + len - 1] != 0) return "string is not NUL-terminated";
        pos += len;
        break;
      }
    }
  }
  if (pos != size) return std::to_string(size - pos) + " bytes after the end of the message";
  return "";
}

activeslam::laser_scan_t to_lcm(const sensors::LaserScan& s, double scan_time_s,
                                const std::string& frame_id) {
  activeslam::laser_scan_t m;
  m.utime = s.utime;
  m.num_ranges = static_cast<std::int32_t>(s.ranges_m.size());
  m.angle_min_rad = s.angle_min_rad;
  m.angle_increment_rad = s.angle_increment_rad;
  m.time_increment_s = 0.0;  // the simulated lidar takes every beam at once
  m.scan_time_s = scan_time_s;
  m.range_min_m = s.range_min_m;
  m.range_max_m = s.range_max_m;
  m.ranges_m = s.ranges_m;
  m.frame_id = frame_id;
  return m;
}

activeslam::occupancy_grid_t to_lcm(const slam::OccupancyGrid& g, std::int64_t utime) {
  activeslam::occupancy_grid_t m;
  m.utime = utime;
  m.width = g.width;
  m.height = g.height;
  m.num_cells = static_cast<std::int32_t>(g.cells.size());
  m.resolution_m = g.resolution_m;
  m.origin_x_m = g.origin_x_m;
  m.origin_y_m = g.origin_y_m;
  m.origin_yaw_rad = 0.0;
  m.cells = g.cells;
  m.frame_id = "map";
  return m;
}

slam::OccupancyGrid from_lcm(const activeslam::occupancy_grid_t& m) {
  slam::OccupancyGrid g;
  g.width = m.width;
  g.height = m.height;
  g.resolution_m = m.resolution_m;
  g.origin_x_m = m.origin_x_m;
  g.origin_y_m = m.origin_y_m;
  g.cells = m.cells;
  return g;
}

activeslam::camera_image_t to_lcm(const sensors::CameraFrame& f, const sensors::Camera& camera) {
  activeslam::camera_image_t m;
  m.utime = f.utime;
  m.width_px = f.width_px;
  m.height_px = f.height_px;
  m.num_bytes = static_cast<std::int32_t>(f.rgb.size());
  m.fx_px = camera.fx_px();
  m.mount_height_m = camera.params().mount_height_m;
  m.mount_x_m = camera.params().X_RC.x;
  m.mount_y_m = camera.params().X_RC.y;
  m.mount_yaw_rad = camera.params().X_RC.yaw;
  m.data = f.rgb;
  m.frame_id = "camera";
  return m;
}

sensors::CameraFrame from_lcm(const activeslam::camera_image_t& m) {
  sensors::CameraFrame f;
  f.utime = m.utime;
  f.width_px = m.width_px;
  f.height_px = m.height_px;
  f.rgb = m.data;
  return f;
}

sensors::CameraParams camera_params_of(const activeslam::camera_image_t& m) {
  sensors::CameraParams p;
  p.width_px = m.width_px;
  p.height_px = m.height_px;
  p.hfov_rad = 2.0 * std::atan(0.5 * m.width_px / m.fx_px);
  p.mount_height_m = m.mount_height_m;
  p.X_RC = {m.mount_x_m, m.mount_y_m, m.mount_yaw_rad};
  return p;
}

sensors::LaserScan from_lcm(const activeslam::laser_scan_t& m) {
  sensors::LaserScan s;
  s.utime = m.utime;
  s.angle_min_rad = m.angle_min_rad;
  s.angle_increment_rad = m.angle_increment_rad;
  s.range_min_m = m.range_min_m;
  s.range_max_m = m.range_max_m;
  s.ranges_m = m.ranges_m;
  return s;
}

activeslam::odometry_t to_lcm(const sensors::OdometryReading& o) {
  activeslam::odometry_t m;
  m.utime = o.utime;
  m.x_m = o.X_OR.x;
  m.y_m = o.X_OR.y;
  m.yaw_rad = o.X_OR.yaw;
  m.v_mps = o.v_mps;
  m.omega_radps = o.omega_radps;
  m.frame_id = "odom";
  m.child_frame_id = "base_link";
  return m;
}

sensors::OdometryReading from_lcm(const activeslam::odometry_t& m) {
  sensors::OdometryReading o;
  o.utime = m.utime;
  o.X_OR = {m.x_m, m.y_m, m.yaw_rad};
  o.v_mps = m.v_mps;
  o.omega_radps = m.omega_radps;
  return o;
}

activeslam::ground_truth_t to_lcm(const sim::GroundTruth& gt) {
  activeslam::ground_truth_t m;
  m.utime = gt.utime;
  m.x_m = gt.X_WR.x;
  m.y_m = gt.X_WR.y;
  m.yaw_rad = gt.X_WR.yaw;
  m.v_mps = gt.v_mps;
  m.omega_radps = gt.omega_radps;
  for (const auto& o : gt.obstacles) {
    activeslam::obstacle_state_t s;
    s.index = o.index;
    s.type = static_cast<std::int8_t>(o.type);  // same order as ObstacleType
    s.x_m = o.X_WO.x;
    s.y_m = o.X_WO.y;
    s.yaw_rad = o.X_WO.yaw;
    m.obstacles.push_back(s);
  }
  m.num_obstacles = static_cast<std::int32_t>(m.obstacles.size());
  m.frame_id = "world";
  return m;
}

activeslam::pose_estimate_t make_pose(std::int64_t utime, const Pose2& X_MR,
                                      const std::array<double, 9>& cov, int num_particles,
                                      double ess) {
  activeslam::pose_estimate_t m;
  m.utime = utime;
  m.num_particles = num_particles;
  m.x_m = X_MR.x;
  m.y_m = X_MR.y;
  m.yaw_rad = X_MR.yaw;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.covariance[i][j] = cov[3 * i + j];
  m.effective_sample_size = ess;
  m.frame_id = "map";
  m.child_frame_id = "base_link";
  return m;
}

}  // namespace activeslam::bus
