#include "activeslam/bus/ros_import.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace activeslam::bus {

namespace ros = interop;

namespace {

std::string topic_list(const ros::Bag& bag) {
  std::string s;
  for (const auto& t : bag.topics) s += (s.empty() ? "" : ", ") + t.name + " [" + t.type + "]";
  return s.empty() ? "no topics" : s;
}

// The topic, checked for its type and encoding; nullptr when optional and absent.
const ros::BagTopic* topic_of(const ros::Bag& bag, const std::string& name, ros::RosType type,
                              bool required, const char* option) {
  const ros::BagTopic* t = bag.find(name);
  if (!t) {
    if (!required) return nullptr;
    throw std::runtime_error(bag.path + ": no topic '" + name + "' (" + option + "); the bag has " +
                             topic_list(bag));
  }
  if (!ros::is_type(t->type, type))
    throw std::runtime_error(bag.path + ": topic '" + name + "' is of type '" + t->type + "', not " +
                             ros::ros1_name(type));
  if (t->encoding_name != "cdr" && t->encoding_name != "ros1")
    throw std::runtime_error(bag.path + ": topic '" + name + "' is encoded as '" + t->encoding_name +
                             "', not cdr (ROS 2) or ros1");
  if (required && t->messages == 0) throw std::runtime_error(bag.path + ": topic '" + name + "' has no messages");
  return t;
}

template <class T>
std::vector<std::pair<std::int64_t, T>> messages_of(const ros::Bag& bag, const ros::BagTopic* t) {
  std::vector<std::pair<std::int64_t, T>> out;
  if (!t) return out;
  const std::size_t ti = static_cast<std::size_t>(t - bag.topics.data());
  for (const auto& m : bag.messages)
    if (m.topic == ti) out.push_back({m.log_time_ns, ros::decode_message<T>(bag, m, out.size())});
  return out;
}

std::string strip_slash(std::string f) {
  while (!f.empty() && f.front() == '/') f.erase(f.begin());
  return f;
}

[[noreturn]] void bad_value(const ros::Bag& bag, const std::string& topic, std::size_t i,
                            const std::string& field, double value, const std::string& why) {
  std::ostringstream s;
  s << bag.path << ": " << topic << " message " << i << ": " << field << " = " << value << " " << why;
  throw std::runtime_error(s.str());
}

// µs of a header stamp; drivers that leave stamps at zero get the log time instead.
template <class T>
std::vector<std::int64_t> stamps_us(const std::vector<std::pair<std::int64_t, T>>& msgs) {
  bool all_zero = true;
  for (const auto& [t, m] : msgs)
    if (m.header.stamp.sec != 0 || m.header.stamp.nanosec != 0) all_zero = false;
  std::vector<std::int64_t> us;
  for (const auto& [t, m] : msgs) us.push_back(all_zero ? t / 1000 : ros::utime_of(m.header.stamp));
  return us;
}

Pose2 planar(const ros::Pose& p) { return {p.position.x, p.position.y, wrap_angle(ros::yaw_of(p.orientation))}; }
Pose2 planar(const ros::TransformStamped& t) {
  return {t.translation.x, t.translation.y, wrap_angle(ros::yaw_of(t.rotation))};
}

}  // namespace

RosImport import_bag(const ros::Bag& bag, const RosImportParams& p) {
  RosImport out;
  const auto* scan_t = topic_of(bag, p.scan_topic, ros::RosType::kLaserScan, true, "--scan-topic");
  const auto* odom_t = topic_of(bag, p.odom_topic, ros::RosType::kOdometry, true, "--odom-topic");
  const auto scans = messages_of<ros::LaserScan>(bag, scan_t);
  const auto odoms = messages_of<ros::Odometry>(bag, odom_t);
  const auto scan_us = stamps_us(scans);
  const auto odom_us = stamps_us(odoms);
  out.scans = scans.size();

  // Odometry in stamp order, checked.
  std::vector<std::size_t> order(odoms.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return odom_us[a] < odom_us[b]; });
  std::vector<sensors::OdometryReading> odom;
  for (std::size_t i : order) {
    const ros::Odometry& o = odoms[i].second;
    const auto& pp = o.pose.pose;
    const double vals[] = {pp.position.x, pp.position.y, pp.orientation.x, pp.orientation.y,
                           pp.orientation.z, pp.orientation.w, o.twist.twist.linear.x, o.twist.twist.angular.z};
    const char* names[] = {"pose.pose.position.x", "pose.pose.position.y", "pose.pose.orientation.x",
                           "pose.pose.orientation.y", "pose.pose.orientation.z", "pose.pose.orientation.w",
                           "twist.twist.linear.x", "twist.twist.angular.z"};
    for (int k = 0; k < 8; ++k)
      if (!std::isfinite(vals[k])) bad_value(bag, p.odom_topic, i, names[k], vals[k], "is not finite");
    const auto& q = pp.orientation;
    const double qn = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    if (std::fabs(qn - 1.0) > 1e-3) bad_value(bag, p.odom_topic, i, "|pose.pose.orientation|", qn, "is not 1");
    sensors::OdometryReading r;
    r.utime = odom_us[i];
    r.X_OR = planar(pp);
    r.v_mps = o.twist.twist.linear.x;
    r.omega_radps = o.twist.twist.angular.z;
    odom.push_back(r);
  }
  if (out.base_frame.empty()) out.base_frame = strip_slash(odoms.front().second.child_frame_id);

  // Scans paired with the odometry at their stamps.
  const std::int64_t max_gap_us = static_cast<std::int64_t>(p.max_odom_gap_s * 1e6);
  // In stamp order: a bag is in the order messages arrived, which drivers' stamps need not be.
  std::vector<std::size_t> scan_order(scans.size());
  for (std::size_t i = 0; i < scan_order.size(); ++i) scan_order[i] = i;
  std::stable_sort(scan_order.begin(), scan_order.end(),
                   [&](std::size_t a, std::size_t b) { return scan_us[a] < scan_us[b]; });
  for (std::size_t i : scan_order) {
    const ros::LaserScan& m = scans[i].second;
    if (m.ranges.empty()) bad_value(bag, p.scan_topic, i, "ranges.size()", 0, "(a scan needs beams)");
    if (!std::isfinite(m.angle_min)) bad_value(bag, p.scan_topic, i, "angle_min", m.angle_min, "is not finite");
    if (!std::isfinite(m.angle_increment) || m.angle_increment == 0.0f)
      bad_value(bag, p.scan_topic, i, "angle_increment", m.angle_increment, "must be finite and non-zero");
    if (!(m.range_max > 0.0f) || !std::isfinite(m.range_max))
      bad_value(bag, p.scan_topic, i, "range_max", m.range_max, "must be positive and finite");
    if (!(m.range_min >= 0.0f) || !(m.range_min < m.range_max))
      bad_value(bag, p.scan_topic, i, "range_min", m.range_min, "must be in [0, range_max)");
    if (out.laser_frame.empty()) out.laser_frame = strip_slash(m.header.frame_id);
    const std::int64_t t = scan_us[i];
    const auto hi = std::lower_bound(odom.begin(), odom.end(), t,
                                     [](const sensors::OdometryReading& o, std::int64_t u) { return o.utime < u; });
    sensors::OdometryReading r;
    if (hi != odom.end() && hi->utime == t) {
      r = *hi;
    } else if (hi == odom.begin() || hi == odom.end() || hi->utime - (hi - 1)->utime > max_gap_us) {
      ++out.scans_unpaired;
      continue;
    } else {
      const auto& a = *(hi - 1);
      const auto& b = *hi;
      const double f = static_cast<double>(t - a.utime) / static_cast<double>(b.utime - a.utime);
      r.utime = t;
      r.X_OR = {a.X_OR.x + f * (b.X_OR.x - a.X_OR.x), a.X_OR.y + f * (b.X_OR.y - a.X_OR.y),
                wrap_angle(a.X_OR.yaw + f * wrap_angle(b.X_OR.yaw - a.X_OR.yaw))};
      r.v_mps = a.v_mps + f * (b.v_mps - a.v_mps);
      r.omega_radps = a.omega_radps + f * (b.omega_radps - a.omega_radps);
    }
    sensors::LaserScan s;
    s.utime = t;
    s.angle_min_rad = m.angle_min;
    s.angle_increment_rad = m.angle_increment;
    s.range_min_m = m.range_min;
    s.range_max_m = m.range_max;
    s.ranges_m = m.ranges;
    // REP-117's ±inf and NaN stay; a finite value outside [range_min, range_max] is a
    // reading ROS says to discard.
    for (float& x : s.ranges_m)
      if (std::isfinite(x)) {
        if (x < m.range_min) x = std::numeric_limits<float>::quiet_NaN();
        else if (x > m.range_max) x = std::numeric_limits<float>::infinity();
      }
    out.log.steps.push_back({s, r});
  }
  if (out.log.steps.empty())
    throw std::runtime_error(bag.path + ": no " + p.scan_topic + " message has " + p.odom_topic +
                             " readings around its stamp (within " + std::to_string(p.max_odom_gap_s) +
                             " s): are the two topics from the same clock?");

  // The laser's mount: a chain of transforms from the scans' frame up to the odometry's
  // child frame (the first transform seen for each child).
  std::map<std::string, std::pair<std::string, Pose2>> parent_of;
  for (const auto& name : p.tf_topics) {
    const auto* t = topic_of(bag, name, ros::RosType::kTFMessage, false, "");
    for (const auto& [time, tf] : messages_of<ros::TFMessage>(bag, t))
      for (const auto& x : tf.transforms)
        parent_of.emplace(strip_slash(x.child_frame_id), std::make_pair(strip_slash(x.header.frame_id), planar(x)));
  }
  Pose2 X_RL{};
  bool found = out.laser_frame == out.base_frame;
  std::string f = out.laser_frame;
  for (int depth = 0; !found && depth < 32; ++depth) {
    const auto it = parent_of.find(f);
    if (it == parent_of.end()) break;
    X_RL = it->second.second * X_RL;
    f = it->second.first;
    found = f == out.base_frame;
  }
  if (found) {
    out.mount_from_tf = true;
    out.log.X_RL = X_RL;
  } else if (p.lidar_mount) {
    out.log.X_RL = *p.lidar_mount;
  } else {
    throw std::runtime_error(bag.path + ": no transform from '" + out.base_frame + "' (the child frame of " +
                             p.odom_topic + ") to '" + out.laser_frame + "' (the frame of " + p.scan_topic +
                             ") on " + (p.tf_topics.empty() ? std::string("no tf topic") : p.tf_topics.front()) +
                             (p.tf_topics.size() > 1 ? " or " + p.tf_topics[1] : "") +
                             "; give the laser's mount with --lidar-mount X,Y,YAW");
  }

  if (const auto* t = topic_of(bag, p.initial_pose_topic, ros::RosType::kPoseWithCovarianceStamped, false, "")) {
    const auto msgs = messages_of<ros::PoseWithCovarianceStamped>(bag, t);
    if (!msgs.empty()) out.X_MR_start = planar(msgs.front().second.pose.pose);
  }
  if (const auto* t = topic_of(bag, p.ground_truth_topic, ros::RosType::kOdometry, false, "")) {
    const auto msgs = messages_of<ros::Odometry>(bag, t);
    const auto us = stamps_us(msgs);
    for (std::size_t i = 0; i < msgs.size(); ++i) out.ground_truth.push_back({us[i] * 1e-6, planar(msgs[i].second.pose.pose)});
    std::stable_sort(out.ground_truth.begin(), out.ground_truth.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  out.log.path = bag.path;
  out.log.format = bag.format;
  out.log.first_utime = 0;
  return out;
}

}  // namespace activeslam::bus
