// ROS 1 bags, format 2.0 (wiki.ros.org/Bags/Format/2.0): read front to back, so an
// unindexed bag (a recording that was killed) reads as far as its last whole record.

#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>

#include "activeslam/interop/bag.hpp"
#include "compression.hpp"

namespace activeslam::interop {

namespace {

enum Op : std::uint8_t { kMsgData = 0x02, kBagHeader = 0x03, kIndex = 0x04, kChunk = 0x05,
                         kChunkInfo = 0x06, kConnection = 0x07 };

using Fields = std::map<std::string, std::string>;

class Ros1Reader {
 public:
  Ros1Reader(const std::string& path, Bag& bag) : path_(path), bag_(bag) {}

  // Records of [p, p + n); `base` is where p lies in the file (or the chunk's offset).
  void records(const std::uint8_t* p, std::size_t n, std::uint64_t base, bool in_chunk) {
    std::size_t pos = 0;
    while (pos < n) {
      const std::uint64_t at = base + pos;
      const std::string where = in_chunk ? " in the chunk at byte " + std::to_string(base) : "";
      const std::uint32_t hlen = u32(p, n, pos, at, where);
      if (hlen > n - pos) truncated("a record header of " + std::to_string(hlen) + " bytes", at, where);
      const Fields h = fields(p + pos, hlen, at);
      pos += hlen;
      const std::uint32_t dlen = u32(p, n, pos, at, where);
      if (dlen > n - pos) truncated("record data of " + std::to_string(dlen) + " bytes", at, where);
      const std::uint8_t* data = p + pos;
      pos += dlen;
      const auto op = field(h, "op", at);
      if (op.size() != 1) bad("an op field of " + std::to_string(op.size()) + " bytes", at);
      switch (static_cast<std::uint8_t>(op[0])) {
        case kConnection: connection(h, data, dlen, at); break;
        case kMsgData: message(h, data, dlen, at); break;
        case kChunk: {
          if (in_chunk) bad("a chunk inside a chunk", at);
          const std::string how = field(h, "compression", at);
          const std::uint32_t size = as_u32(field(h, "size", at), "size", at);
          Bytes raw;
          try {
            if (how == "none") {
              if (size != dlen) bad("an uncompressed chunk of " + std::to_string(dlen) + " bytes that says " + std::to_string(size), at);
              raw.assign(data, data + dlen);
            } else if (how == "bz2") {
              raw = detail::bz2_decompress(data, dlen, size);
            } else if (how == "lz4") {
              raw = detail::lz4_frame_decompress(data, dlen, size);
            } else {
              bad("chunk compression '" + how + "' is not supported (none, bz2 and lz4 are)", at);
            }
          } catch (const std::runtime_error& e) {
            if (std::string(e.what()).rfind(path_, 0) == 0) throw;
            bad(std::string("the chunk does not decompress: ") + e.what(), at);
          }
          records(raw.data(), raw.size(), at, true);
          break;
        }
        case kBagHeader:
        case kIndex:
        case kChunkInfo:
          break;
        default:
          bad("an unknown record op " + std::to_string(static_cast<int>(op[0])), at);
      }
    }
  }

 private:
  [[noreturn]] void truncated(const std::string& what, std::uint64_t at, const std::string& where) const {
    throw std::runtime_error(path_ + ": truncated: " + what + " runs past the end" + where +
                             " (record at byte " + std::to_string(at) + ")");
  }
  [[noreturn]] void bad(const std::string& what, std::uint64_t at) const {
    throw std::runtime_error(path_ + ": " + what + " (record at byte " + std::to_string(at) + ")");
  }
  std::uint32_t u32(const std::uint8_t* p, std::size_t n, std::size_t& pos, std::uint64_t at,
                    const std::string& where) const {
    if (n - pos < 4) truncated("a length field", at, where);
    std::uint32_t v;
    std::memcpy(&v, p + pos, 4);
    pos += 4;
    return v;
  }
  Fields fields(const std::uint8_t* p, std::size_t n, std::uint64_t at) const {
    Fields f;
    std::size_t pos = 0;
    while (pos < n) {
      if (n - pos < 4) bad("a header field length past its header", at);
      std::uint32_t len;
      std::memcpy(&len, p + pos, 4);
      pos += 4;
      if (len > n - pos) bad("a header field of " + std::to_string(len) + " bytes past its header", at);
      const std::string kv(reinterpret_cast<const char*>(p + pos), len);
      pos += len;
      const auto eq = kv.find('=');
      if (eq == std::string::npos) bad("a header field without '='", at);
      f[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    return f;
  }
  std::string field(const Fields& f, const std::string& name, std::uint64_t at) const {
    const auto it = f.find(name);
    if (it == f.end()) bad("a record without its '" + name + "' field", at);
    return it->second;
  }
  std::uint32_t as_u32(const std::string& v, const std::string& name, std::uint64_t at) const {
    if (v.size() != 4) bad("a '" + name + "' field of " + std::to_string(v.size()) + " bytes", at);
    std::uint32_t x;
    std::memcpy(&x, v.data(), 4);
    return x;
  }
  void connection(const Fields& h, const std::uint8_t* data, std::size_t n, std::uint64_t at) {
    const std::uint32_t conn = as_u32(field(h, "conn", at), "conn", at);
    if (conn_topic_.count(conn)) return;  // repeated in the index section
    const Fields c = fields(data, n, at);
    BagTopic t;
    t.name = field(h, "topic", at);
    t.type = field(c, "type", at);
    t.encoding = Encoding::kRos1;
    t.encoding_name = "ros1";
    std::size_t index = bag_.topics.size();
    for (std::size_t i = 0; i < bag_.topics.size(); ++i)
      if (bag_.topics[i].name == t.name && bag_.topics[i].type == t.type) index = i;
    if (index == bag_.topics.size()) bag_.topics.push_back(t);
    conn_topic_[conn] = index;
  }
  void message(const Fields& h, const std::uint8_t* data, std::size_t n, std::uint64_t at) {
    const std::uint32_t conn = as_u32(field(h, "conn", at), "conn", at);
    const std::string time = field(h, "time", at);
    if (time.size() != 8) bad("a 'time' field of " + std::to_string(time.size()) + " bytes", at);
    std::uint32_t sec, nsec;
    std::memcpy(&sec, time.data(), 4);
    std::memcpy(&nsec, time.data() + 4, 4);
    const auto it = conn_topic_.find(conn);
    if (it == conn_topic_.end()) bad("a message on connection " + std::to_string(conn) + " before its connection record", at);
    bag_.messages.push_back({it->second, static_cast<std::int64_t>(sec) * 1'000'000'000 + nsec,
                             Bytes(data, data + n)});
  }

  std::string path_;
  Bag& bag_;
  std::map<std::uint32_t, std::size_t> conn_topic_;
};

}  // namespace

Bag read_ros1_bag(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  const Bytes file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const char kMagic[] = "#ROSBAG V2.0\n";
  if (file.size() < 13 || std::memcmp(file.data(), kMagic, 13) != 0) {
    if (file.size() >= 9 && std::memcmp(file.data(), "#ROSBAG V", 9) == 0)
      throw std::runtime_error(path + ": a ROS 1 bag of a format other than 2.0 (" +
                               std::string(file.begin() + 8, file.begin() + std::min<std::size_t>(file.size(), 12)) +
                               "), which is not supported");
    throw std::runtime_error(path + ": not a ROS 1 bag (no '#ROSBAG V2.0' at the start)");
  }
  Bag bag;
  bag.path = path;
  bag.format = "rosbag1";
  Ros1Reader r(path, bag);
  r.records(file.data() + 13, file.size() - 13, 13, false);
  return bag;
}

}  // namespace activeslam::interop
