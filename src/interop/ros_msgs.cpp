#include "activeslam/interop/ros_msgs.hpp"

#include <cmath>
#include <stdexcept>

namespace activeslam::interop {

Time time_from_utime(std::int64_t utime) {
  std::int64_t sec = utime / 1'000'000;
  std::int64_t us = utime % 1'000'000;
  if (us < 0) {
    us += 1'000'000;
    --sec;
  }
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(us * 1000)};
}

std::int64_t utime_of(const Time& t) {
  return static_cast<std::int64_t>(t.sec) * 1'000'000 + t.nanosec / 1000;
}

Quaternion quaternion_from_yaw(double yaw_rad) {
  return {0.0, 0.0, std::sin(yaw_rad / 2), std::cos(yaw_rad / 2)};
}

double yaw_of(const Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

namespace {

struct TypeInfo {
  const char* pkg;
  const char* name;
};

TypeInfo info(RosType t) {
  switch (t) {
    case RosType::kLaserScan: return {"sensor_msgs", "LaserScan"};
    case RosType::kOdometry: return {"nav_msgs", "Odometry"};
    case RosType::kPoseWithCovarianceStamped: return {"geometry_msgs", "PoseWithCovarianceStamped"};
    case RosType::kOccupancyGrid: return {"nav_msgs", "OccupancyGrid"};
    case RosType::kTFMessage: return {"tf2_msgs", "TFMessage"};
    case RosType::kTwist: return {"geometry_msgs", "Twist"};
    case RosType::kPoseStamped: return {"geometry_msgs", "PoseStamped"};
    case RosType::kImage: return {"sensor_msgs", "Image"};
  }
  throw std::logic_error("interop: a RosType without a name");
}

// The .msg texts (ROS 2 Humble, comments left out), and the types each uses, in the
// depth-first order of first use that rosbag2 writes them in.
const char* kSep = "================================================================================\n";
const char* kTime = "int32 sec\nuint32 nanosec\n";
const char* kHeader = "builtin_interfaces/Time stamp\nstring frame_id\n";
const char* kPoint = "float64 x\nfloat64 y\nfloat64 z\n";
const char* kVector3 = "float64 x\nfloat64 y\nfloat64 z\n";
const char* kQuaternion = "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n";
const char* kPose = "Point position\nQuaternion orientation\n";
const char* kTwist = "Vector3  linear\nVector3  angular\n";
const char* kPoseCov = "Pose pose\nfloat64[36] covariance\n";
const char* kTwistCov = "Twist twist\nfloat64[36] covariance\n";
const char* kTransform = "Vector3 translation\nQuaternion rotation\n";

std::string section(const char* type, const char* text) {
  return std::string(kSep) + "MSG: " + type + "\n" + text;
}

std::string build(RosType t) {
  switch (t) {
    case RosType::kLaserScan:
      return std::string(
                 "std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\n"
                 "float32 angle_increment\nfloat32 time_increment\nfloat32 scan_time\n"
                 "float32 range_min\nfloat32 range_max\nfloat32[] ranges\nfloat32[] intensities\n") +
             section("std_msgs/Header", kHeader) + section("builtin_interfaces/Time", kTime);
    case RosType::kOdometry:
      return std::string(
                 "std_msgs/Header header\nstring child_frame_id\n"
                 "geometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n") +
             section("std_msgs/Header", kHeader) + section("builtin_interfaces/Time", kTime) +
             section("geometry_msgs/PoseWithCovariance", kPoseCov) +
             section("geometry_msgs/Pose", kPose) + section("geometry_msgs/Point", kPoint) +
             section("geometry_msgs/Quaternion", kQuaternion) +
             section("geometry_msgs/TwistWithCovariance", kTwistCov) +
             section("geometry_msgs/Twist", kTwist) + section("geometry_msgs/Vector3", kVector3);
    case RosType::kPoseWithCovarianceStamped:
      return std::string("std_msgs/Header header\ngeometry_msgs/PoseWithCovariance pose\n") +
             section("std_msgs/Header", kHeader) + section("builtin_interfaces/Time", kTime) +
             section("geometry_msgs/PoseWithCovariance", kPoseCov) +
             section("geometry_msgs/Pose", kPose) + section("geometry_msgs/Point", kPoint) +
             section("geometry_msgs/Quaternion", kQuaternion);
    case RosType::kOccupancyGrid:
      return std::string("std_msgs/Header header\nMapMetaData info\nint8[] data\n") +
             section("std_msgs/Header", kHeader) + section("builtin_interfaces/Time", kTime) +
             section("nav_msgs/MapMetaData",
                     "builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\n"
                     "uint32 height\ngeometry_msgs/Pose origin\n") +
             section("geometry_msgs/Pose", kPose) + section("geometry_msgs/Point", kPoint) +
             section("geometry_msgs/Quaternion", kQuaternion);
    case RosType::kTFMessage:
      return std::string("geometry_msgs/TransformStamped[] transforms\n") +
             section("geometry_msgs/TransformStamped",
                     "std_msgs/Header header\nstring child_frame_id\nTransform transform\n") +
             section("std_msgs/Header", kHeader) + section("builtin_interfaces/Time", kTime) +
             section("geometry_msgs/Transform", kTransform) +
             section("geometry_msgs/Vector3", kVector3) +
             section("geometry_msgs/Quaternion", kQuaternion);
    case RosType::kTwist:
      return std::string(kTwist) + section("geometry_msgs/Vector3", kVector3);
    case RosType::kPoseStamped:
      return std::string("std_msgs/Header header\nPose pose\n") + section("std_msgs/Header", kHeader) +
             section("builtin_interfaces/Time", kTime) + section("geometry_msgs/Pose", kPose) +
             section("geometry_msgs/Point", kPoint) + section("geometry_msgs/Quaternion", kQuaternion);
    case RosType::kImage:
      return std::string(
                 "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\n"
                 "uint8 is_bigendian\nuint32 step\nuint8[] data\n") +
             section("std_msgs/Header", kHeader) + section("builtin_interfaces/Time", kTime);
  }
  throw std::logic_error("interop: a RosType without a definition");
}

}  // namespace

std::string ros2_name(RosType t) {
  const TypeInfo i = info(t);
  return std::string(i.pkg) + "/msg/" + i.name;
}

std::string ros1_name(RosType t) {
  const TypeInfo i = info(t);
  return std::string(i.pkg) + "/" + i.name;
}

bool is_type(const std::string& name, RosType t) { return name == ros2_name(t) || name == ros1_name(t); }

const std::string& ros2msg_definition(RosType t) {
  static const std::string defs[] = {build(RosType::kLaserScan), build(RosType::kOdometry),
                                     build(RosType::kPoseWithCovarianceStamped),
                                     build(RosType::kOccupancyGrid), build(RosType::kTFMessage),
                                     build(RosType::kTwist), build(RosType::kPoseStamped),
                                     build(RosType::kImage)};
  return defs[static_cast<int>(t)];
}

}  // namespace activeslam::interop
