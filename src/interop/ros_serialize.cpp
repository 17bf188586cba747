#include "activeslam/interop/ros_serialize.hpp"

#include <cstring>
#include <string>
#include <type_traits>

namespace activeslam::interop {

namespace {

// One writer for both encodings: CDR aligns each primitive to its size (from after the
// encapsulation header) and ends strings with a NUL it counts; ROS 1 does neither.
class Writer {
 public:
  explicit Writer(Encoding e) : e_(e) {
    if (e_ == Encoding::kCdr) out_ = {0x00, 0x01, 0x00, 0x00};
  }
  template <class T>
  void put(T v) {
    static_assert(std::is_arithmetic_v<T>);
    align(sizeof(T));
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    out_.insert(out_.end(), p, p + sizeof(T));
  }
  void put_string(const std::string& s) {
    if (e_ == Encoding::kCdr) {
      put(static_cast<std::uint32_t>(s.size() + 1));
      out_.insert(out_.end(), s.begin(), s.end());
      out_.push_back(0);
    } else {
      put(static_cast<std::uint32_t>(s.size()));
      out_.insert(out_.end(), s.begin(), s.end());
    }
  }
  template <class T>
  void put_seq(const std::vector<T>& v) {
    put(static_cast<std::uint32_t>(v.size()));
    for (const T& x : v) put(x);
  }
  void put_time(const Time& t) {
    put(t.sec);
    put(t.nanosec);
  }
  void put_header(const Header& h) {
    if (e_ == Encoding::kRos1) put(std::uint32_t{0});  // seq
    put_time(h.stamp);
    put_string(h.frame_id);
  }
  void put_vec(const Vector3& v) {
    put(v.x);
    put(v.y);
    put(v.z);
  }
  void put_quat(const Quaternion& q) {
    put(q.x);
    put(q.y);
    put(q.z);
    put(q.w);
  }
  void put_pose(const Pose& p) {
    put_vec(p.position);
    put_quat(p.orientation);
  }
  void put_cov(const std::array<double, 36>& c) {
    for (double x : c) put(x);
  }
  Bytes take() { return std::move(out_); }

 private:
  void align(std::size_t n) {
    if (e_ != Encoding::kCdr) return;
    while ((out_.size() - 4) % n) out_.push_back(0);
  }
  Encoding e_;
  Bytes out_;
};

class Reader {
 public:
  Reader(const std::uint8_t* d, std::size_t n, Encoding e) : d_(d), n_(n), e_(e) {
    if (e_ == Encoding::kCdr) {
      if (n_ < 4) throw DecodeError("too short for the CDR encapsulation header (" + std::to_string(n_) + " bytes)");
      if (d_[0] != 0x00 || d_[1] != 0x01)
        throw DecodeError("CDR encapsulation " + std::to_string(d_[0]) + " " + std::to_string(d_[1]) +
                          " is not little-endian plain CDR (00 01)");
      pos_ = 4;
    }
  }
  template <class T>
  T get() {
    align(sizeof(T));
    need(sizeof(T), "a number");
    T v;
    std::memcpy(&v, d_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string get_string() {
    const std::uint32_t len = get<std::uint32_t>();
    need(len, "a string of " + std::to_string(len) + " bytes");
    std::string s(reinterpret_cast<const char*>(d_ + pos_), len);
    pos_ += len;
    if (e_ == Encoding::kCdr) {
      if (len == 0 || s.back() != '\0') throw DecodeError("a CDR string without its NUL at byte " + std::to_string(pos_));
      s.pop_back();
    }
    return s;
  }
  template <class T>
  std::vector<T> get_seq() {
    const std::uint32_t count = get<std::uint32_t>();
    if (count > 0) align(sizeof(T));
    need(static_cast<std::size_t>(count) * sizeof(T), std::to_string(count) + " array elements");
    std::vector<T> v(count);
    for (auto& x : v) x = get<T>();
    return v;
  }
  std::uint32_t get_count(std::size_t min_element_bytes) {
    const std::uint32_t count = get<std::uint32_t>();
    need(static_cast<std::size_t>(count) * min_element_bytes, std::to_string(count) + " array elements");
    return count;
  }
  Time get_time() {
    Time t;
    t.sec = get<std::int32_t>();
    t.nanosec = get<std::uint32_t>();
    return t;
  }
  Header get_header() {
    if (e_ == Encoding::kRos1) (void)get<std::uint32_t>();  // seq
    Header h;
    h.stamp = get_time();
    h.frame_id = get_string();
    return h;
  }
  Vector3 get_vec() {
    Vector3 v;
    v.x = get<double>();
    v.y = get<double>();
    v.z = get<double>();
    return v;
  }
  Quaternion get_quat() {
    Quaternion q;
    q.x = get<double>();
    q.y = get<double>();
    q.z = get<double>();
    q.w = get<double>();
    return q;
  }
  Pose get_pose() {
    Pose p;
    p.position = get_vec();
    p.orientation = get_quat();
    return p;
  }
  void get_cov(std::array<double, 36>& c) {
    for (double& x : c) x = get<double>();
  }
  // CDR pads a message to a multiple of 4 at most; anything else left over is another type.
  void finish() const {
    const std::size_t left = n_ - pos_;
    if (left > (e_ == Encoding::kCdr ? 3u : 0u))
      throw DecodeError(std::to_string(left) + " bytes left over after the message (another type?)");
  }

 private:
  void align(std::size_t n) {
    if (e_ != Encoding::kCdr) return;
    while ((pos_ - 4) % n) ++pos_;
  }
  void need(std::size_t k, const std::string& what) const {
    if (pos_ > n_ || k > n_ - pos_)
      throw DecodeError("truncated: " + what + " at byte " + std::to_string(pos_) + " of " +
                        std::to_string(n_));
  }
  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t pos_ = 0;
  Encoding e_;
};

void put(Writer& w, const LaserScan& m) {
  w.put_header(m.header);
  w.put(m.angle_min);
  w.put(m.angle_max);
  w.put(m.angle_increment);
  w.put(m.time_increment);
  w.put(m.scan_time);
  w.put(m.range_min);
  w.put(m.range_max);
  w.put_seq(m.ranges);
  w.put_seq(m.intensities);
}

void put(Writer& w, const Odometry& m) {
  w.put_header(m.header);
  w.put_string(m.child_frame_id);
  w.put_pose(m.pose.pose);
  w.put_cov(m.pose.covariance);
  w.put_vec(m.twist.twist.linear);
  w.put_vec(m.twist.twist.angular);
  w.put_cov(m.twist.covariance);
}

}  // namespace

Bytes encode_cdr(const LaserScan& m) {
  Writer w(Encoding::kCdr);
  put(w, m);
  return w.take();
}

Bytes encode_ros1(const LaserScan& m) {
  Writer w(Encoding::kRos1);
  put(w, m);
  return w.take();
}

Bytes encode_cdr(const Odometry& m) {
  Writer w(Encoding::kCdr);
  put(w, m);
  return w.take();
}

Bytes encode_ros1(const Odometry& m) {
  Writer w(Encoding::kRos1);
  put(w, m);
  return w.take();
}

Bytes encode_cdr(const PoseWithCovarianceStamped& m) {
  Writer w(Encoding::kCdr);
  w.put_header(m.header);
  w.put_pose(m.pose.pose);
  w.put_cov(m.pose.covariance);
  return w.take();
}

Bytes encode_cdr(const OccupancyGrid& m) {
  Writer w(Encoding::kCdr);
  w.put_header(m.header);
  w.put_time(m.map_load_time);
  w.put(m.resolution);
  w.put(m.width);
  w.put(m.height);
  w.put_pose(m.origin);
  w.put_seq(m.data);
  return w.take();
}

Bytes encode_cdr(const TFMessage& m) {
  Writer w(Encoding::kCdr);
  w.put(static_cast<std::uint32_t>(m.transforms.size()));
  for (const auto& t : m.transforms) {
    w.put_header(t.header);
    w.put_string(t.child_frame_id);
    w.put_vec(t.translation);
    w.put_quat(t.rotation);
  }
  return w.take();
}

Bytes encode_cdr(const Twist& m) {
  Writer w(Encoding::kCdr);
  w.put_vec(m.linear);
  w.put_vec(m.angular);
  return w.take();
}

Bytes encode_cdr(const PoseStamped& m) {
  Writer w(Encoding::kCdr);
  w.put_header(m.header);
  w.put_pose(m.pose);
  return w.take();
}

Bytes encode_cdr(const Image& m) {
  Writer w(Encoding::kCdr);
  w.put_header(m.header);
  w.put(m.height);
  w.put(m.width);
  w.put_string(m.encoding);
  w.put(m.is_bigendian);
  w.put(m.step);
  w.put_seq(m.data);
  return w.take();
}

void decode(const std::uint8_t* data, std::size_t size, Encoding e, PoseStamped& m) {
  Reader r(data, size, e);
  m = PoseStamped{};
  m.header = r.get_header();
  m.pose = r.get_pose();
  r.finish();
}

void decode(const std::uint8_t* data, std::size_t size, Encoding e, Image& m) {
  Reader r(data, size, e);
  m = Image{};
  m.header = r.get_header();
  m.height = r.get<std::uint32_t>();
  m.width = r.get<std::uint32_t>();
  m.encoding = r.get_string();
  m.is_bigendian = r.get<std::uint8_t>();
  m.step = r.get<std::uint32_t>();
  m.data = r.get_seq<std::uint8_t>();
  r.finish();
}

void decode(const std::uint8_t* data, std::size_t size, Encoding e, LaserScan& m) {
  Reader r(data, size, e);
  m = LaserScan{};
  m.header = r.get_header();
  m.angle_min = r.get<float>();
  m.angle_max = r.get<float>();
  m.angle_increment = r.get<float>();
  m.time_increment = r.get<float>();
  m.scan_time = r.get<float>();
  m.range_min = r.get<float>();
  m.range_max = r.get<float>();
  m.ranges = r.get_seq<float>();
  m.intensities = r.get_seq<float>();
  r.finish();
}

void decode(const std::uint8_t* data, std::size_t size, Encoding e, Odometry& m) {
  Reader r(data, size, e);
  m = Odometry{};
  m.header = r.get_header();
  m.child_frame_id = r.get_string();
  m.pose.pose = r.get_pose();
  r.get_cov(m.pose.covariance);
  m.twist.twist.linear = r.get_vec();
  m.twist.twist.angular = r.get_vec();
  r.get_cov(m.twist.covariance);
  r.finish();
}

void decode(const std::uint8_t* data, std::size_t size, Encoding e, PoseWithCovarianceStamped& m) {
  Reader r(data, size, e);
  m = PoseWithCovarianceStamped{};
  m.header = r.get_header();
  m.pose.pose = r.get_pose();
  r.get_cov(m.pose.covariance);
  r.finish();
}

void decode(const std::uint8_t* data, std::size_t size, Encoding e, OccupancyGrid& m) {
  Reader r(data, size, e);
  m = OccupancyGrid{};
  m.header = r.get_header();
  m.map_load_time = r.get_time();
  m.resolution = r.get<float>();
  m.width = r.get<std::uint32_t>();
  m.height = r.get<std::uint32_t>();
  m.origin = r.get_pose();
  m.data = r.get_seq<std::int8_t>();
  r.finish();
}

void decode(const std::uint8_t* data, std::size_t size, Encoding e, TFMessage& m) {
  Reader r(data, size, e);
  m = TFMessage{};
  // Each transform holds at least its stamp, two string lengths and seven doubles.
  const std::uint32_t n = r.get_count(8 + 8 + 7 * 8);
  for (std::uint32_t i = 0; i < n; ++i) {
    TransformStamped t;
    t.header = r.get_header();
    t.child_frame_id = r.get_string();
    t.translation = r.get_vec();
    t.rotation = r.get_quat();
    m.transforms.push_back(std::move(t));
  }
  r.finish();
}

void decode(const std::uint8_t* data, std::size_t size, Encoding e, Twist& m) {
  Reader r(data, size, e);
  m.linear = r.get_vec();
  m.angular = r.get_vec();
  r.finish();
}

}  // namespace activeslam::interop
