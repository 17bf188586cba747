#include "activeslam/bus/ros_export.hpp"

#include <algorithm>
#include <filesystem>
#include <optional>

#include "activeslam/bus/channels.hpp"
#include "activeslam/bus/messages.hpp"
#include "activeslam/interop/mcap.hpp"

namespace activeslam::bus {

namespace ch = channel;
namespace fs = std::filesystem;
namespace ros = interop;

namespace {

ros::Header header(std::int64_t utime, const std::string& frame) { return {ros::time_from_utime(utime), frame}; }

ros::Pose ros_pose(const Pose2& p) {
  ros::Pose r;
  r.position = {p.x, p.y, 0.0};
  r.orientation = ros::quaternion_from_yaw(p.yaw);
  return r;
}

ros::TransformStamped transform(std::int64_t utime, const std::string& parent, const std::string& child,
                                const Pose2& X_PC) {
  ros::TransformStamped t;
  t.header = header(utime, parent);
  t.child_frame_id = child;
  t.translation = {X_PC.x, X_PC.y, 0.0};
  t.rotation = ros::quaternion_from_yaw(X_PC.yaw);
  return t;
}

// (x, y, yaw) covariance into ROS's 6x6 over (x, y, z, roll, pitch, yaw).
std::array<double, 36> covariance_6x6(const double c[3][3]) {
  std::array<double, 36> r{};
  const int idx[3] = {0, 1, 5};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[6 * idx[i] + idx[j]] = c[i][j];
  return r;
}

ros::PoseWithCovarianceStamped pose_msg(const activeslam::pose_estimate_t& m) {
  ros::PoseWithCovarianceStamped p;
  p.header = header(m.utime, m.frame_id);
  p.pose.pose = ros_pose(bus::pose_of(m));
  p.pose.covariance = covariance_6x6(m.covariance);
  return p;
}

}  // namespace

RosExportReport export_mcap(const LogContents& log, const std::string& mcap_path,
                            const RosExportParams& params) {
  RosExportReport report;
  // A path without ".mcap" is a rosbag2 folder: FOLDER/FOLDER_0.mcap and metadata.yaml.
  const bool folder = fs::path(mcap_path).extension() != ".mcap";
  std::string file = mcap_path, file_name;
  if (folder) {
    std::error_code ec;
    if (fs::exists(mcap_path, ec) && !(fs::is_directory(mcap_path, ec) && fs::is_empty(mcap_path, ec)))
      throw std::runtime_error("cannot write the rosbag2 folder " + mcap_path +
                               ": it exists and is not an empty folder");
    fs::create_directories(mcap_path, ec);
    if (ec) throw std::runtime_error("cannot create the rosbag2 folder " + mcap_path + ": " + ec.message());
    file_name = fs::path(mcap_path).lexically_normal().filename().string();
    if (file_name.empty()) file_name = fs::path(mcap_path).lexically_normal().parent_path().filename().string();
    file_name += "_0.mcap";
    file = (fs::path(mcap_path) / file_name).string();
  }
  ros::McapWriter w(file, params.chunk_bytes);
  std::map<std::string, std::uint16_t> channel;
  auto out = [&](const std::string& topic, ros::RosType type, std::uint64_t t_ns, const ros::Bytes& b) {
    auto it = channel.find(topic);
    if (it == channel.end()) it = channel.emplace(topic, w.add_channel(topic, type)).first;
    w.write(it->second, t_ns, b);
    ++report.messages[topic];
  };
  auto check = [&](const LoggedEvent& ev, auto& msg) {
    const std::string why = decode_checked(ev.data.data(), ev.data.size(), msg);
    if (!why.empty()) ++report.invalid[ev.channel];
    return why.empty();
  };
  std::optional<activeslam::odometry_t> odom;  // the latest, for map -> odom
  std::optional<std::int64_t> initial_pose_utime;
  std::optional<activeslam::goal_t> goal;  // the latest, to drop latched repeats
  std::string laser_frame = "laser";  // the scans' frame, once one has come
  std::uint64_t last_ns = 0;
  for (const auto& ev : log.events) {
    // Log time may not go back in an MCAP file that rosbag2 plays; a wall clock that steps
    // back a little is held at its last value.
    const std::uint64_t t_ns = std::max<std::uint64_t>(last_ns, static_cast<std::uint64_t>(std::max<std::int64_t>(0, ev.timestamp_utime)) * 1000);
    last_ns = t_ns;
    if (ev.channel == ch::kScan) {
      activeslam::laser_scan_t m;
      if (!check(ev, m)) continue;
      ros::LaserScan s;
      s.header = header(m.utime, m.frame_id);
      laser_frame = m.frame_id;
      s.angle_min = static_cast<float>(m.angle_min_rad);
      s.angle_increment = static_cast<float>(m.angle_increment_rad);
      s.angle_max = static_cast<float>(m.angle_min_rad + (m.num_ranges - 1) * m.angle_increment_rad);
      s.time_increment = static_cast<float>(m.time_increment_s);
      s.scan_time = static_cast<float>(m.scan_time_s);
      s.range_min = static_cast<float>(m.range_min_m);
      s.range_max = static_cast<float>(m.range_max_m);
      s.ranges = m.ranges_m;
      out("/scan", ros::RosType::kLaserScan, t_ns, ros::encode_cdr(s));
    } else if (ev.channel == ch::kOdom) {
      activeslam::odometry_t m;
      if (!check(ev, m)) continue;
      ros::Odometry o;
      o.header = header(m.utime, m.frame_id);
      o.child_frame_id = m.child_frame_id;
      o.pose.pose = ros_pose({m.x_m, m.y_m, m.yaw_rad});
      o.twist.twist.linear.x = m.v_mps;
      o.twist.twist.angular.z = m.omega_radps;
      out("/odom", ros::RosType::kOdometry, t_ns, ros::encode_cdr(o));
      ros::TFMessage tf;
      tf.transforms.push_back(transform(m.utime, m.frame_id, m.child_frame_id, {m.x_m, m.y_m, m.yaw_rad}));
      tf.transforms.push_back(transform(m.utime, m.child_frame_id, laser_frame, params.X_RL));
      out("/tf", ros::RosType::kTFMessage, t_ns, ros::encode_cdr(tf));
      odom = m;
    } else if (ev.channel == ch::kPose) {
      activeslam::pose_estimate_t m;
      if (!check(ev, m)) continue;
      out("/pose", ros::RosType::kPoseWithCovarianceStamped, t_ns, ros::encode_cdr(pose_msg(m)));
      if (odom) {
        // map -> odom is what makes map -> base_link the estimate: X_MO = X_MR * X_OR^-1.
        const Pose2 X_MO = bus::pose_of(m) * Pose2{odom->x_m, odom->y_m, odom->yaw_rad}.inverse();
        ros::TFMessage tf;
        tf.transforms.push_back(transform(m.utime, m.frame_id, odom->frame_id, X_MO));
        out("/tf", ros::RosType::kTFMessage, t_ns, ros::encode_cdr(tf));
      }
    } else if (ev.channel == ch::kInitialPose) {
      activeslam::pose_estimate_t m;
      if (!check(ev, m)) continue;
      if (initial_pose_utime == m.utime) continue;  // latched: repeats change nothing
      initial_pose_utime = m.utime;
      out("/initialpose", ros::RosType::kPoseWithCovarianceStamped, t_ns, ros::encode_cdr(pose_msg(m)));
    } else if (ev.channel == ch::kMap) {
      activeslam::occupancy_grid_t m;
      if (!check(ev, m)) continue;
      ros::OccupancyGrid g;
      g.header = header(m.utime, m.frame_id);
      g.map_load_time = g.header.stamp;
      g.resolution = static_cast<float>(m.resolution_m);
      g.width = static_cast<std::uint32_t>(m.width);
      g.height = static_cast<std::uint32_t>(m.height);
      g.origin = ros_pose({m.origin_x_m, m.origin_y_m, m.origin_yaw_rad});
      g.data = m.cells;
      out("/map", ros::RosType::kOccupancyGrid, t_ns, ros::encode_cdr(g));
    } else if (ev.channel == ch::kCmdVel) {
      activeslam::velocity_command_t m;
      if (!check(ev, m)) continue;
      ros::Twist t;
      t.linear.x = m.v_mps;
      t.angular.z = m.omega_radps;
      out("/cmd_vel", ros::RosType::kTwist, t_ns, ros::encode_cdr(t));
    } else if (ev.channel == ch::kGroundTruth) {
      activeslam::ground_truth_t m;
      if (!check(ev, m)) continue;
      // The simulator's world frame is the map frame: SLAM starts at the true start pose.
      ros::Odometry o;
      o.header = header(m.utime, "map");
      o.child_frame_id = "base_link_true";
      o.pose.pose = ros_pose({m.x_m, m.y_m, m.yaw_rad});
      o.twist.twist.linear.x = m.v_mps;
      o.twist.twist.angular.z = m.omega_radps;
      out("/ground_truth", ros::RosType::kOdometry, t_ns, ros::encode_cdr(o));
    } else if (ev.channel == ch::kGoal) {
      activeslam::goal_t m;
      if (!check(ev, m)) continue;
      if (goal && goal->utime == m.utime && goal->x_m == m.x_m && goal->y_m == m.y_m) continue;
      goal = m;
      ros::PoseStamped g;  // as RViz's and Foxglove's goal tools publish it
      g.header = header(m.utime, m.frame_id);
      g.pose = ros_pose({m.x_m, m.y_m, 0.0});
      out("/goal_pose", ros::RosType::kPoseStamped, t_ns, ros::encode_cdr(g));
    } else if (ev.channel == ch::kCamera) {
      activeslam::camera_image_t m;
      if (!check(ev, m)) continue;
      ros::Image im;
      im.header = header(m.utime, m.frame_id);
      im.height = static_cast<std::uint32_t>(m.height_px);
      im.width = static_cast<std::uint32_t>(m.width_px);
      im.encoding = "rgb8";
      im.step = im.width * 3;
      im.data = m.data;
      out("/camera/image_raw", ros::RosType::kImage, t_ns, ros::encode_cdr(im));
    } else {
      ++report.skipped[ev.channel];
    }
  }
  w.close();
  if (folder) ros::write_rosbag2_metadata(mcap_path, file_name, w);
  return report;
}

}  // namespace activeslam::bus
