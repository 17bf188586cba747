// The interop module: CDR and ROS 1 serialization (byte layouts checked by hand against the
// CDR rules), the MCAP writer and reader, and the bag import's pairing and errors.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "activeslam/bus/ros_import.hpp"
#include "activeslam/interop/bag.hpp"
#include "activeslam/interop/mcap.hpp"
#include "activeslam/interop/ros_serialize.hpp"

using namespace activeslam;
using namespace activeslam::interop;
namespace fs = std::filesystem;

namespace {

template <class T>
T at(const Bytes& b, std::size_t off) {
  T v;
  std::memcpy(&v, b.data() + off, sizeof(T));
  return v;
}

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("activeslam_interop_" + std::to_string(::getpid()) + "_" + name)).string();
}

LaserScan some_scan(std::int64_t utime) {
  LaserScan s;
  s.header = {time_from_utime(utime), "laser"};
  s.angle_min = -1.5f;
  s.angle_increment = 0.5f;
  s.angle_max = 1.5f;
  s.range_min = 0.1f;
  s.range_max = 5.0f;
  s.ranges = {1.0f, 2.0f, INFINITY, -INFINITY, NAN, 3.0f, 4.0f};
  return s;
}

Odometry some_odom(std::int64_t utime, double x, double y, double yaw) {
  Odometry o;
  o.header = {time_from_utime(utime), "odom"};
  o.child_frame_id = "base_link";
  o.pose.pose.position = {x, y, 0};
  o.pose.pose.orientation = quaternion_from_yaw(yaw);
  o.twist.twist.linear.x = 0.3;
  return o;
}

TransformStamped make_tf(const std::string& parent, const std::string& child, double x, double y,
                         double yaw) {
  TransformStamped t;
  t.header.stamp = time_from_utime(5);
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.translation.x = x;
  t.translation.y = y;
  t.rotation = quaternion_from_yaw(yaw);
  return t;
}

}  // namespace

TEST(Cdr, LaserScanLayout) {
  const Bytes b = encode_cdr(some_scan(1'500'000));
  ASSERT_GE(b.size(), 4u);
  EXPECT_EQ(b[0], 0x00);
  EXPECT_EQ(b[1], 0x01);  // little-endian plain CDR
  EXPECT_EQ(b[2], 0x00);
  EXPECT_EQ(b[3], 0x00);
  // Offsets from after the encapsulation header: stamp at 0 (sec 1, nanosec 5e8), the
  // frame's length (6, with its NUL) at 8, "laser\0" at 12, padded to 20 for the floats.
  EXPECT_EQ(at<std::int32_t>(b, 4 + 0), 1);
  EXPECT_EQ(at<std::uint32_t>(b, 4 + 4), 500'000'000u);
  EXPECT_EQ(at<std::uint32_t>(b, 4 + 8), 6u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data() + 4 + 12)), "laser");
  EXPECT_EQ(at<float>(b, 4 + 20), -1.5f);       // angle_min
  EXPECT_EQ(at<float>(b, 4 + 44), 5.0f);        // range_max
  EXPECT_EQ(at<std::uint32_t>(b, 4 + 48), 7u);  // ranges
  EXPECT_EQ(at<float>(b, 4 + 52), 1.0f);
  EXPECT_EQ(at<std::uint32_t>(b, 4 + 52 + 28), 0u);  // no intensities
  EXPECT_EQ(b.size(), 4u + 52 + 28 + 4);
}

TEST(Cdr, OdometryAlignsDoublesToEight) {
  const Bytes b = encode_cdr(some_odom(0, 1.25, -2.5, 0.0));
  // header: stamp 0..8, "odom\0" length at 8, chars 12..17; child "base_link\0" length at
  // 20 (4-aligned), chars 24..34; the first double (position.x) at 40 (8-aligned).
  EXPECT_EQ(at<std::uint32_t>(b, 4 + 8), 5u);
  EXPECT_EQ(at<std::uint32_t>(b, 4 + 20), 10u);
  EXPECT_EQ(at<double>(b, 4 + 40), 1.25);
  EXPECT_EQ(at<double>(b, 4 + 48), -2.5);
  // pose (7 doubles), its covariance (36), twist (6), its covariance (36).
  EXPECT_EQ(b.size(), 4u + 40 + 8 * (7 + 36 + 6 + 36));
}

TEST(Cdr, RoundTripsEveryType) {
  const LaserScan s = some_scan(42);
  LaserScan s2;
  const Bytes bs = encode_cdr(s);
  decode(bs.data(), bs.size(), Encoding::kCdr, s2);
  EXPECT_EQ(s2.header.frame_id, "laser");
  EXPECT_EQ(utime_of(s2.header.stamp), 42);
  ASSERT_EQ(s2.ranges.size(), s.ranges.size());
  EXPECT_TRUE(std::isnan(s2.ranges[4]));
  EXPECT_EQ(s2.ranges[2], INFINITY);

  const Odometry o = some_odom(7, 1, 2, 0.5);
  Odometry o2;
  const Bytes bo = encode_cdr(o);
  decode(bo.data(), bo.size(), Encoding::kCdr, o2);
  EXPECT_EQ(o2.child_frame_id, "base_link");
  EXPECT_NEAR(yaw_of(o2.pose.pose.orientation), 0.5, 1e-15);
  EXPECT_EQ(o2.twist.twist.linear.x, 0.3);

  OccupancyGrid g;
  g.header.frame_id = "map";
  g.resolution = 0.05f;
  g.width = 3;
  g.height = 2;
  g.origin.position = {-1, -2, 0};
  g.data = {-1, 0, 100, 50, 0, -1};
  OccupancyGrid g2;
  const Bytes bg = encode_cdr(g);
  decode(bg.data(), bg.size(), Encoding::kCdr, g2);
  EXPECT_EQ(g2.data, g.data);
  EXPECT_EQ(g2.width, 3u);
  EXPECT_EQ(g2.origin.position.y, -2.0);

  TFMessage tf;
  tf.transforms.push_back(make_tf("odom", "base_link", 1, 2, 1.0));
  tf.transforms.push_back(make_tf("base_link", "laser", 0.1, 0, 0));
  TFMessage tf2;
  const Bytes bt = encode_cdr(tf);
  decode(bt.data(), bt.size(), Encoding::kCdr, tf2);
  ASSERT_EQ(tf2.transforms.size(), 2u);
  EXPECT_EQ(tf2.transforms[1].child_frame_id, "laser");
  EXPECT_EQ(tf2.transforms[0].translation.y, 2.0);

  PoseWithCovarianceStamped p;
  p.header.frame_id = "map";
  p.pose.covariance[35] = 0.25;
  PoseWithCovarianceStamped p2;
  const Bytes bp = encode_cdr(p);
  decode(bp.data(), bp.size(), Encoding::kCdr, p2);
  EXPECT_EQ(p2.pose.covariance[35], 0.25);

  PoseStamped ps;
  ps.header.frame_id = "map";
  ps.pose.position.x = 3.5;
  PoseStamped ps2;
  const Bytes bgp = encode_cdr(ps);
  decode(bgp.data(), bgp.size(), Encoding::kCdr, ps2);
  EXPECT_EQ(ps2.pose.position.x, 3.5);
  EXPECT_EQ(ps2.pose.orientation.w, 1.0);

  Image im;
  im.header.frame_id = "camera";
  im.width = 2;
  im.height = 1;
  im.encoding = "rgb8";
  im.step = 6;
  im.data = {1, 2, 3, 4, 5, 6};
  Image im2;
  const Bytes bim = encode_cdr(im);
  decode(bim.data(), bim.size(), Encoding::kCdr, im2);
  EXPECT_EQ(im2.encoding, "rgb8");
  EXPECT_EQ(im2.step, 6u);
  EXPECT_EQ(im2.data, im.data);

  Twist t{{0.4, 0, 0}, {0, 0, -0.7}};
  Twist t2;
  const Bytes btw = encode_cdr(t);
  EXPECT_EQ(btw.size(), 4u + 48);
  decode(btw.data(), btw.size(), Encoding::kCdr, t2);
  EXPECT_EQ(t2.angular.z, -0.7);
}

TEST(Ros1, PackedLayoutRoundTrips) {
  const Bytes b = encode_ros1(some_odom(3'000'001, 1, 2, 0.25));
  // seq, stamp, "odom" (4, no NUL), "base_link" (9): the first double right after, at 33.
  EXPECT_EQ(at<std::uint32_t>(b, 12), 4u);
  EXPECT_EQ(at<std::uint32_t>(b, 20), 9u);
  EXPECT_EQ(at<double>(b, 33), 1.0);
  Odometry o;
  decode(b.data(), b.size(), Encoding::kRos1, o);
  EXPECT_EQ(utime_of(o.header.stamp), 3'000'001);
  EXPECT_EQ(o.header.frame_id, "odom");
  EXPECT_EQ(o.pose.pose.position.y, 2.0);
}

TEST(Cdr, BadBytesAreDecodeErrors) {
  Bytes b = encode_cdr(some_scan(0));
  LaserScan s;
  Bytes cut(b.begin(), b.begin() + 30);
  try {
    decode(cut.data(), cut.size(), Encoding::kCdr, s);
    FAIL() << "a truncated scan decoded";
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  // A count far beyond the bytes: refused before anything is allocated.
  Bytes huge = b;
  const std::uint32_t n = 0x7fffffff;
  std::memcpy(huge.data() + 4 + 48, &n, 4);
  EXPECT_THROW(decode(huge.data(), huge.size(), Encoding::kCdr, s), DecodeError);
  Bytes big_endian = b;
  big_endian[1] = 0x00;
  EXPECT_THROW(decode(big_endian.data(), big_endian.size(), Encoding::kCdr, s), DecodeError);
  // An Odometry read as a Twist leaves bytes over.
  const Bytes o = encode_cdr(some_odom(0, 0, 0, 0));
  Twist t;
  EXPECT_THROW(decode(o.data(), o.size(), Encoding::kCdr, t), DecodeError);
}

TEST(Mcap, WritesWhatItReads) {
  const std::string path = temp_path("rt.mcap");
  {
    McapWriter w(path, /*chunk_bytes=*/200);  // several chunks
    const auto scan = w.add_channel("/scan", RosType::kLaserScan);
    const auto odom = w.add_channel("/odom", RosType::kOdometry);
    for (int i = 0; i < 10; ++i) {
      w.write(scan, i * 100'000'000ull, encode_cdr(some_scan(i * 100'000)));
      w.write(odom, i * 100'000'000ull, encode_cdr(some_odom(i * 100'000, i, 0, 0)));
    }
    w.close();
    EXPECT_EQ(w.messages(), 20u);
  }
  const McapContents c = read_mcap(path);
  EXPECT_EQ(c.profile, "ros2");
  ASSERT_EQ(c.channels.size(), 2u);
  ASSERT_EQ(c.messages.size(), 20u);
  EXPECT_EQ(c.channels.at(0).topic, "/scan");
  EXPECT_EQ(c.schemas.at(c.channels.at(1).schema_id).name, "nav_msgs/msg/Odometry");
  EXPECT_EQ(c.schemas.at(c.channels.at(1).schema_id).encoding, "ros2msg");
  Odometry o;
  decode(c.messages[19].data.data(), c.messages[19].data.size(), Encoding::kCdr, o);
  EXPECT_EQ(o.pose.pose.position.x, 9.0);

  const Bag bag = read_bag(path);
  EXPECT_EQ(bag.format, "mcap");
  ASSERT_NE(bag.find("/odom"), nullptr);
  EXPECT_EQ(bag.find("/odom")->messages, 10u);
  fs::remove(path);
}

TEST(Mcap, TruncatedAndCorruptFilesNameTheFile) {
  const std::string path = temp_path("bad.mcap");
  {
    McapWriter w(path, 1 << 20);
    const auto scan = w.add_channel("/scan", RosType::kLaserScan);
    for (int i = 0; i < 5; ++i) w.write(scan, i, encode_cdr(some_scan(i)));
  }  // the destructor closes it
  std::ifstream in(path, std::ios::binary);
  const std::string full((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_NO_THROW(read_mcap(path));
  auto write = [&](const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; };
  for (std::size_t keep : {full.size() - 1, full.size() / 2, std::size_t{20}}) {
    write(full.substr(0, keep));
    try {
      read_mcap(path);
      FAIL() << "read a file cut to " << keep << " bytes";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    }
  }
  // One byte of a message changed: the chunk's CRC says so.
  std::string flipped = full;
  flipped[full.find("laser") + 2] ^= 0x20;
  write(flipped);
  try {
    read_mcap(path);
    FAIL() << "read a chunk with a wrong CRC";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
  }
  write("not an mcap file at all");
  EXPECT_THROW(read_bag(path), std::runtime_error);
  fs::remove(path);
  EXPECT_THROW(read_bag(path), std::runtime_error);  // missing
}

namespace {

// A bag in memory: /scan at 5 Hz between /odom at 20 Hz, offset by 30 ms.
Bag synthetic_bag(bool with_tf) {
  Bag bag;
  bag.path = "synthetic.mcap";
  bag.format = "mcap";
  bag.topics = {{"/scan", "sensor_msgs/msg/LaserScan", Encoding::kCdr, "cdr", 0},
                {"/odom", "nav_msgs/msg/Odometry", Encoding::kCdr, "cdr", 0},
                {"/tf_static", "tf2_msgs/msg/TFMessage", Encoding::kCdr, "cdr", 0}};
  for (int i = 0; i <= 40; ++i) {
    const std::int64_t t = i * 50'000;
    bag.messages.push_back({1, t * 1000, encode_cdr(some_odom(t, 0.5 * t * 1e-6, 0, 0.1 * t * 1e-6))});
  }
  for (int i = 0; i < 10; ++i) {
    const std::int64_t t = 30'000 + i * 200'000;
    bag.messages.push_back({0, t * 1000, encode_cdr(some_scan(t))});
  }
  if (with_tf) {
    // base_link -> plate -> laser, the way a Turtlebot's URDF chains its frames.
    TFMessage tf;
    tf.transforms.push_back(make_tf("base_link", "plate", 0.1, 0, kPi / 2));
    tf.transforms.push_back(make_tf("plate", "laser", 0.2, 0, 0));
    bag.messages.push_back({2, 0, encode_cdr(tf)});
  }
  for (auto& t : bag.topics) t.messages = 0;
  for (const auto& m : bag.messages) ++bag.topics[m.topic].messages;
  return bag;
}

std::string error_of(const Bag& bag, const bus::RosImportParams& p) {
  try {
    bus::import_bag(bag, p);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RosImport, InterpolatesOdometryAtScanStampsAndChainsTf) {
  const auto r = bus::import_bag(synthetic_bag(true), {});
  ASSERT_EQ(r.log.steps.size(), 10u);
  EXPECT_EQ(r.scans_unpaired, 0u);
  for (const auto& st : r.log.steps) {
    const double t = st.scan.utime * 1e-6;
    EXPECT_EQ(st.odom.utime, st.scan.utime);
    EXPECT_NEAR(st.odom.X_OR.x, 0.5 * t, 1e-12);
    EXPECT_NEAR(st.odom.X_OR.yaw, 0.1 * t, 1e-9);
  }
  EXPECT_TRUE(r.mount_from_tf);
  // laser at (0.2, 0) in plate, plate at (0.1, 0) turned 90 degrees: (0.1, 0.2) in base_link.
  EXPECT_NEAR(r.log.X_RL.x, 0.1, 1e-12);
  EXPECT_NEAR(r.log.X_RL.y, 0.2, 1e-12);
  EXPECT_NEAR(r.log.X_RL.yaw, kPi / 2, 1e-12);
  // REP-117 values kept.
  EXPECT_EQ(r.log.steps[0].scan.ranges_m[2], INFINITY);
  EXPECT_EQ(r.log.steps[0].scan.ranges_m[3], -INFINITY);
}

TEST(RosImport, TakesScansAndOdometryInStampOrder) {
  Bag bag = synthetic_bag(true);
  std::reverse(bag.messages.begin(), bag.messages.end());  // arrived in the opposite order
  const auto r = bus::import_bag(bag, {});
  ASSERT_EQ(r.log.steps.size(), 10u);
  for (std::size_t k = 1; k < r.log.steps.size(); ++k)
    EXPECT_GT(r.log.steps[k].scan.utime, r.log.steps[k - 1].scan.utime);
  EXPECT_NEAR(r.log.steps[3].odom.X_OR.x, 0.5 * r.log.steps[3].scan.utime * 1e-6, 1e-12);
}

TEST(RosImport, ErrorsNameTheTopic) {
  const Bag bag = synthetic_bag(true);
  bus::RosImportParams p;
  p.scan_topic = "/base_scan";
  std::string e = error_of(bag, p);
  EXPECT_NE(e.find("no topic '/base_scan'"), std::string::npos) << e;
  EXPECT_NE(e.find("/scan [sensor_msgs/msg/LaserScan]"), std::string::npos) << e;
  p = {};
  p.odom_topic = "/scan";
  e = error_of(bag, p);
  EXPECT_NE(e.find("topic '/scan' is of type 'sensor_msgs/msg/LaserScan', not nav_msgs/Odometry"), std::string::npos) << e;
  e = error_of(synthetic_bag(false), {});
  EXPECT_NE(e.find("no transform from 'base_link'"), std::string::npos) << e;
  EXPECT_NE(e.find("--lidar-mount"), std::string::npos) << e;
  p = {};
  p.lidar_mount = Pose2{0.05, 0, 0};
  EXPECT_EQ(bus::import_bag(synthetic_bag(false), p).log.X_RL.x, 0.05);

  Bag cut = bag;
  for (auto& m : cut.messages)
    if (m.topic == 0) m.data.resize(m.data.size() / 2);
  e = error_of(cut, {});
  EXPECT_NE(e.find("/scan message 0"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;

  Bag zero = bag;
  LaserScan s = some_scan(30'000);
  s.angle_increment = 0;
  for (auto& m : zero.messages)
    if (m.topic == 0) m.data = encode_cdr(s);
  e = error_of(zero, {});
  EXPECT_NE(e.find("angle_increment = 0"), std::string::npos) << e;
}

namespace {

// A ROS 1 bag (format 2.0) by the rules of wiki.ros.org/Bags/Format/2.0: the bag header
// record, one uncompressed chunk holding the connections and messages, no index (as a
// recording that was killed leaves it).
struct Ros1BagBuilder {
  std::string out = "#ROSBAG V2.0\n";
  static std::string field(const std::string& name, const std::string& value) {
    std::string f = name + "=" + value;
    const auto n = static_cast<std::uint32_t>(f.size());
    return std::string(reinterpret_cast<const char*>(&n), 4) + f;
  }
  template <class T>
  static std::string bin(T v) {
    return std::string(reinterpret_cast<const char*>(&v), sizeof v);
  }
  static std::string record(const std::string& header, const std::string& data) {
    return bin(static_cast<std::uint32_t>(header.size())) + header +
           bin(static_cast<std::uint32_t>(data.size())) + data;
  }
  std::string chunk;
  void connection(std::uint32_t id, const std::string& topic, const std::string& type) {
    chunk += record(field("op", std::string(1, '\x07')) + field("conn", bin(id)) + field("topic", topic),
                    field("topic", topic) + field("type", type) + field("md5sum", "*"));
  }
  void message(std::uint32_t conn, std::int64_t utime, const Bytes& data) {
    const auto t = time_from_utime(utime);
    chunk += record(field("op", std::string(1, '\x02')) + field("conn", bin(conn)) +
                        field("time", bin(static_cast<std::uint32_t>(t.sec)) + bin(t.nanosec)),
                    std::string(data.begin(), data.end()));
  }
  std::string finish() {
    out += record(field("op", std::string(1, '\x03')) + field("index_pos", bin(std::uint64_t{0})) +
                      field("conn_count", bin(std::uint32_t{2})) + field("chunk_count", bin(std::uint32_t{1})),
                  std::string(64, ' '));
    out += record(field("op", std::string(1, '\x05')) + field("compression", "none") +
                      field("size", bin(static_cast<std::uint32_t>(chunk.size()))),
                  chunk);
    return out;
  }
};

std::string file_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Every prefix, and seeded single-byte changes: an error or a bag, never a crash (ASan).
void read_damaged(const std::string& path, const std::string& good, unsigned flips) {
  auto put = [&](const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; };
  std::size_t refused = 0;
  for (std::size_t keep = 0; keep < good.size(); keep += 13) {
    put(good.substr(0, keep));
    try {
      read_bag(path);
    } catch (const std::runtime_error& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(refused, good.size() / 13 / 2);
  std::uint32_t s = 12345;
  for (unsigned i = 0; i < flips; ++i) {
    std::string bad = good;
    s = s * 1664525u + 1013904223u;
    bad[s % bad.size()] = static_cast<char>(s >> 24);
    put(bad);
    try {
      const Bag b = read_bag(path);
      for (std::size_t k = 0; k < b.messages.size(); ++k) {
        if (!is_type(b.topics[b.messages[k].topic].type, RosType::kLaserScan)) continue;
        try {
          decode_message<LaserScan>(b, b.messages[k], k);
        } catch (const std::runtime_error&) {
        }
      }
    } catch (const std::runtime_error&) {
    }
  }
}

}  // namespace

TEST(Ros1Bag, ReadsAnUnindexedBagAndItsMessages) {
  Ros1BagBuilder b;
  b.connection(0, "/scan", "sensor_msgs/LaserScan");
  b.connection(1, "/odom", "nav_msgs/Odometry");
  for (int i = 0; i < 3; ++i) {
    b.message(1, i * 100'000, encode_ros1(some_odom(i * 100'000, i, 0, 0)));
    b.message(0, i * 100'000 + 10, encode_ros1(some_scan(i * 100'000 + 10)));
  }
  b.message(1, 300'000, encode_ros1(some_odom(300'000, 3, 0, 0)));
  const std::string path = temp_path("unindexed.bag");
  std::ofstream(path, std::ios::binary) << b.finish();
  const Bag bag = read_bag(path);
  EXPECT_EQ(bag.format, "rosbag1");
  ASSERT_NE(bag.find("/scan"), nullptr);
  EXPECT_EQ(bag.find("/scan")->messages, 3u);
  EXPECT_EQ(bag.find("/scan")->encoding, Encoding::kRos1);
  const auto r = bus::import_bag(bag, [] {
    bus::RosImportParams p;
    p.lidar_mount = Pose2{};
    return p;
  }());
  ASSERT_EQ(r.log.steps.size(), 3u);
  EXPECT_NEAR(r.log.steps[2].odom.X_OR.x, 2.0, 1e-3);  // 10 µs past the third reading
  EXPECT_EQ(r.log.steps[1].scan.ranges_m[5], 3.0f);
  fs::remove(path);
}

TEST(Robustness, DamagedFilesAreErrorsNotCrashes) {
  const std::string mcap = temp_path("damaged.mcap");
  {
    McapWriter w(mcap, 300);
    const auto scan = w.add_channel("/scan", RosType::kLaserScan);
    for (int i = 0; i < 4; ++i) w.write(scan, i, encode_cdr(some_scan(i)));
  }
  read_damaged(mcap, file_of(mcap), 250);
  fs::remove(mcap);

  Ros1BagBuilder b;
  b.connection(0, "/scan", "sensor_msgs/LaserScan");
  for (int i = 0; i < 4; ++i) b.message(0, i, encode_ros1(some_scan(i)));
  const std::string bag = temp_path("damaged.bag");
  read_damaged(bag, b.finish(), 250);
  fs::remove(bag);
}
