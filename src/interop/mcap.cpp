#include "activeslam/interop/mcap.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "compression.hpp"

namespace activeslam::interop {

namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05,
  kChunk = 0x06, kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B,
  kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};

// Little-endian record fields.
struct Buf {
  Bytes b;
  template <class T>
  void put(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
  }
  void str(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void raw(const Bytes& x) { b.insert(b.end(), x.begin(), x.end()); }
};

Bytes record(std::uint8_t op, const Bytes& content) {
  Buf r;
  r.put(op);
  r.put(static_cast<std::uint64_t>(content.size()));
  r.raw(content);
  return r.b;
}

std::uint32_t crc(const std::uint8_t* p, std::size_t n, std::uint32_t c = 0) {
  // zlib's crc32 takes uInt lengths: feed it in pieces.
  while (n > 0) {
    const uInt k = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    c = static_cast<std::uint32_t>(crc32(c, p, k));
    p += k;
    n -= k;
  }
  return c;
}

}  // namespace

struct McapWriter::Impl {
  std::string path;
  std::FILE* f = nullptr;
  std::size_t chunk_bytes = 0;
  std::uint64_t offset = 0;       // bytes written so far
  std::uint32_t data_crc = 0;     // of everything before DataEnd
  bool closed = false;
  struct ChannelInfo {
    std::uint16_t id, schema_id;
    std::string topic;
    RosType type;
    std::string qos;
  };
  std::map<RosType, std::uint16_t> schema_of;
  std::vector<ChannelInfo> channels;
  std::map<std::uint16_t, std::uint64_t> channel_counts;
  Bytes schema_records, channel_records;  // repeated in the summary
  // The open chunk.
  Bytes chunk;
  std::uint64_t chunk_start = 0, chunk_end = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> index;
  Bytes chunk_indexes;
  std::uint32_t chunk_count = 0;
  std::uint64_t first_time = 0, last_time = 0, count = 0;

  void emit(const Bytes& b, bool in_data = true) {
    if (std::fwrite(b.data(), 1, b.size(), f) != b.size())
      throw std::runtime_error("cannot write the MCAP file " + path);
    if (in_data) data_crc = crc(b.data(), b.size(), data_crc);
    offset += b.size();
  }

  void flush_chunk() {
    if (chunk.empty()) return;
    Buf c;
    c.put(chunk_start);
    c.put(chunk_end);
    c.put(static_cast<std::uint64_t>(chunk.size()));
    c.put(crc(chunk.data(), chunk.size()));
    c.str("");  // no compression
    c.put(static_cast<std::uint64_t>(chunk.size()));
    c.raw(chunk);
    const Bytes rec = record(kChunk, c.b);
    const std::uint64_t chunk_offset = offset;
    emit(rec);
    // Message indexes follow their chunk, one per channel.
    const std::uint64_t index_start = offset;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    for (const auto& [ch, entries] : index) {
      Buf m;
      m.put(ch);
      m.put(static_cast<std::uint32_t>(entries.size() * 16));
      for (const auto& [t, off] : entries) {
        m.put(t);
        m.put(off);
      }
      index_offsets[ch] = offset;
      emit(record(kMessageIndex, m.b));
    }
    Buf ci;
    ci.put(chunk_start);
    ci.put(chunk_end);
    ci.put(chunk_offset);
    ci.put(static_cast<std::uint64_t>(rec.size()));
    ci.put(static_cast<std::uint32_t>(index_offsets.size() * 10));
    for (const auto& [ch, off] : index_offsets) {
      ci.put(ch);
      ci.put(off);
    }
    ci.put(offset - index_start);
    ci.str("");
    ci.put(static_cast<std::uint64_t>(chunk.size()));  // compressed = uncompressed
    ci.put(static_cast<std::uint64_t>(chunk.size()));
    const Bytes cir = record(kChunkIndex, ci.b);
    chunk_indexes.insert(chunk_indexes.end(), cir.begin(), cir.end());
    ++chunk_count;
    chunk.clear();
    index.clear();
  }
};

McapWriter::McapWriter(const std::string& path, std::size_t chunk_bytes) : impl_(new Impl) {
  impl_->path = path;
  impl_->chunk_bytes = chunk_bytes;
  impl_->f = std::fopen(path.c_str(), "wb");
  if (!impl_->f) throw std::runtime_error("cannot create the MCAP file " + path);
  impl_->emit(Bytes(kMagic, kMagic + 8));
  Buf h;
  h.str("ros2");
  h.str("activeslam");
  impl_->emit(record(kHeader, h.b));
}

McapWriter::~McapWriter() {
  if (!impl_->closed) {
    try {
      close();
    } catch (const std::exception&) {  // a destructor must not throw; close() reports
    }
  }
  if (impl_->f) std::fclose(impl_->f);
}

std::uint16_t McapWriter::add_channel(const std::string& topic, RosType t) {
  Impl& m = *impl_;
  auto it = m.schema_of.find(t);
  if (it == m.schema_of.end()) {
    const auto id = static_cast<std::uint16_t>(m.schema_of.size() + 1);  // 0: no schema
    Buf s;
    s.put(id);
    s.str(ros2_name(t));
    s.str("ros2msg");
    s.str(ros2msg_definition(t));
    const Bytes r = record(kSchema, s.b);
    m.emit(r);
    m.schema_records.insert(m.schema_records.end(), r.begin(), r.end());
    it = m.schema_of.emplace(t, id).first;
  }
  const auto id = static_cast<std::uint16_t>(m.channels.size());
  Buf c;
  c.put(id);
  c.put(it->second);
  c.str(topic);
  c.str("cdr");
  // rosbag2's metadata: the publisher's QoS, reliable and volatile (/map: transient local,
  // as map_server latches it), which ros2 bag play offers again.
  const bool latched = t == RosType::kOccupancyGrid;
  const std::string qos =
      std::string("- history: 3\n  depth: 0\n  reliability: 1\n  durability: ") +
      (latched ? "1" : "2") +
      "\n  deadline:\n    sec: 2147483647\n    nsec: 4294967295\n  lifespan:\n    sec: 2147483647\n"
      "    nsec: 4294967295\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 2147483647\n"
      "    nsec: 4294967295\n  avoid_ros_namespace_conventions: false\n";
  Buf meta;
  meta.str("offered_qos_profiles");
  meta.str(qos);
  c.put(static_cast<std::uint32_t>(meta.b.size()));
  c.raw(meta.b);
  const Bytes r = record(kChannel, c.b);
  m.emit(r);
  m.channel_records.insert(m.channel_records.end(), r.begin(), r.end());
  m.channels.push_back({id, it->second, topic, t, qos});
  m.channel_counts[id] = 0;
  return id;
}

void McapWriter::write(std::uint16_t channel, std::uint64_t log_time_ns, const Bytes& cdr) {
  Impl& m = *impl_;
  if (channel >= m.channels.size()) throw std::logic_error("McapWriter::write: no such channel");
  if (m.count > 0 && log_time_ns < m.last_time)
    throw std::logic_error("McapWriter::write: log time goes back on " + m.channels[channel].topic);
  if (m.chunk.empty()) m.chunk_start = log_time_ns;
  m.chunk_end = log_time_ns;
  m.index[channel].push_back({log_time_ns, m.chunk.size()});
  Buf msg;
  msg.put(channel);
  msg.put(static_cast<std::uint32_t>(m.channel_counts[channel]));  // sequence
  msg.put(log_time_ns);
  msg.put(log_time_ns);  // publish time
  msg.raw(cdr);
  const Bytes r = record(kMessage, msg.b);
  m.chunk.insert(m.chunk.end(), r.begin(), r.end());
  if (m.count == 0) m.first_time = log_time_ns;
  m.last_time = log_time_ns;
  ++m.count;
  ++m.channel_counts[channel];
  ++message_count_;
  if (m.chunk.size() >= m.chunk_bytes) m.flush_chunk();
}

void McapWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;
  m.flush_chunk();
  Buf de;
  de.put(m.data_crc);
  m.emit(record(kDataEnd, de.b), false);

  // Summary: schemas, channels, statistics, chunk indexes, then the offsets of each group.
  const std::uint64_t summary_start = m.offset;
  std::uint32_t summary_crc = 0;
  auto emit_summary = [&](const Bytes& b) {
    summary_crc = crc(b.data(), b.size(), summary_crc);
    m.emit(b, false);
  };
  std::vector<std::pair<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>>> groups;
  auto group = [&](std::uint8_t op, const Bytes& b) {
    if (b.empty()) return;
    groups.push_back({op, {m.offset, b.size()}});
    emit_summary(b);
  };
  group(kSchema, m.schema_records);
  group(kChannel, m.channel_records);
  Buf st;
  st.put(m.count);
  st.put(static_cast<std::uint16_t>(m.schema_of.size()));
  st.put(static_cast<std::uint32_t>(m.channels.size()));
  st.put(std::uint32_t{0});  // attachments
  st.put(std::uint32_t{0});  // metadata
  st.put(m.chunk_count);
  st.put(m.first_time);
  st.put(m.last_time);
  st.put(static_cast<std::uint32_t>(m.channel_counts.size() * 10));
  for (const auto& [ch, n] : m.channel_counts) {
    st.put(ch);
    st.put(n);
  }
  group(kStatistics, record(kStatistics, st.b));
  group(kChunkIndex, m.chunk_indexes);
  const std::uint64_t summary_offset_start = m.offset;
  for (const auto& [op, where] : groups) {
    Buf so;
    so.put(op);
    so.put(where.first);
    so.put(where.second);
    emit_summary(record(kSummaryOffset, so.b));
  }
  Buf ft;
  ft.put(kFooter);
  ft.put(std::uint64_t{20});
  ft.put(summary_start);
  ft.put(summary_offset_start);
  summary_crc = crc(ft.b.data(), ft.b.size(), summary_crc);
  ft.put(summary_crc);
  ft.raw(Bytes(kMagic, kMagic + 8));
  m.emit(ft.b, false);
  if (std::fflush(m.f) != 0 || std::ferror(m.f))
    throw std::runtime_error("cannot write the MCAP file " + m.path);
}

std::vector<McapWriter::Topic> McapWriter::topics() const {
  std::vector<Topic> out;
  for (const auto& c : impl_->channels)
    out.push_back({c.topic, ros2_name(c.type), c.qos, impl_->channel_counts.at(c.id)});
  return out;
}
std::uint64_t McapWriter::first_time_ns() const { return impl_->count ? impl_->first_time : 0; }
std::uint64_t McapWriter::last_time_ns() const { return impl_->count ? impl_->last_time : 0; }

namespace {
// A YAML double-quoted scalar.
std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '\n') q += "\\n";
    else if (c == '"' || c == '\\') q += std::string("\\") + c;
    else q += c;
  }
  return q + "\"";
}
}  // namespace

void write_rosbag2_metadata(const std::string& folder, const std::string& mcap_name,
                            const McapWriter& w) {
  const std::string path = folder + "/metadata.yaml";
  std::ofstream y(path);
  const std::uint64_t start = w.first_time_ns(), duration = w.last_time_ns() - w.first_time_ns();
  y << "rosbag2_bagfile_information:\n"
    << "  version: 5\n"
    << "  storage_identifier: mcap\n"
    << "  duration:\n    nanoseconds: " << duration << "\n"
    << "  starting_time:\n    nanoseconds_since_epoch: " << start << "\n"
    << "  message_count: " << w.messages() << "\n"
    << "  topics_with_message_count:\n";
  for (const auto& t : w.topics())
    y << "    - topic_metadata:\n"
      << "        name: " << t.name << "\n"
      << "        type: " << t.type << "\n"
      << "        serialization_format: cdr\n"
      << "        offered_qos_profiles: " << quoted(t.offered_qos_profiles) << "\n"
      << "      message_count: " << t.messages << "\n";
  y << "  compression_format: \"\"\n"
    << "  compression_mode: \"\"\n"
    << "  relative_file_paths:\n    - " << mcap_name << "\n"
    << "  files:\n    - path: " << mcap_name << "\n"
    << "      starting_time:\n        nanoseconds_since_epoch: " << start << "\n"
    << "      duration:\n        nanoseconds: " << duration << "\n"
    << "      message_count: " << w.messages() << "\n";
  if (!y.flush()) throw std::runtime_error("cannot write " + path);
}

// --- reading -----------------------------------------------------------------------------

namespace {

class Cursor {
 public:
  Cursor(const std::uint8_t* d, std::size_t n, std::string where, std::uint64_t base)
      : d_(d), n_(n), where_(std::move(where)), base_(base) {}
  bool done() const { return pos_ >= n_; }
  std::size_t pos() const { return pos_; }
  std::size_t left() const { return n_ - pos_; }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, d_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string str() {
    const auto len = get<std::uint32_t>();
    need(len);
    std::string s(reinterpret_cast<const char*>(d_ + pos_), len);
    pos_ += len;
    return s;
  }
  const std::uint8_t* take(std::size_t k) {
    need(k);
    const std::uint8_t* p = d_ + pos_;
    pos_ += k;
    return p;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(where_ + ": " + what + " at byte " + std::to_string(base_ + pos_));
  }

 private:
  void need(std::size_t k) const {
    if (k > n_ - pos_)
      throw std::runtime_error(where_ + ": truncated: a field of " + std::to_string(k) +
                               " bytes runs past the end at byte " + std::to_string(base_ + pos_));
  }
  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t pos_ = 0;
  std::string where_;
  std::uint64_t base_;
};

Bytes decompress(const std::string& how, const std::uint8_t* p, std::size_t n,
                 std::uint64_t size, const std::string& where) {
  try {
    if (how.empty()) {
      if (n != size) throw std::runtime_error("an uncompressed chunk whose two sizes differ");
      return Bytes(p, p + n);
    }
    if (how == "zstd") return detail::zstd_decompress(p, n, size);
    if (how == "lz4") return detail::lz4_frame_decompress(p, n, size);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
  throw std::runtime_error(where + ": chunk compression '" + how +
                           "' is not supported (none, zstd and lz4 are)");
}

void read_records(Cursor& c, McapContents& out, bool in_chunk, const std::string& path,
                  bool& ended) {
  while (!c.done()) {
    if (!in_chunk && c.left() >= 8 && std::memcmp(c.take(0), kMagic, 8) == 0) {
      ended = true;  // the closing magic right after the data section: no summary
      return;
    }
    const auto op = c.get<std::uint8_t>();
    const auto len = c.get<std::uint64_t>();
    if (len > c.left())
      c.fail("truncated: a record (opcode " + std::to_string(op) + ") of " +
             std::to_string(len) + " bytes runs past the end of the " +
             (in_chunk ? "chunk" : "file"));
    const std::uint64_t start = c.pos();
    Cursor r(c.take(len), len, path, start);
    switch (op) {
      case kHeader: out.profile = r.str(); break;
      case kSchema: {
        McapSchema s;
        s.id = r.get<std::uint16_t>();
        s.name = r.str();
        s.encoding = r.str();
        s.data = r.str();
        out.schemas[s.id] = s;
        break;
      }
      case kChannel: {
        McapChannel ch;
        ch.id = r.get<std::uint16_t>();
        ch.schema_id = r.get<std::uint16_t>();
        ch.topic = r.str();
        ch.message_encoding = r.str();
        const auto map_len = r.get<std::uint32_t>();
        Cursor m(r.take(map_len), map_len, path, start);
        while (!m.done()) {
          std::string k = m.str();
          ch.metadata[k] = m.str();
        }
        out.channels[ch.id] = ch;
        break;
      }
      case kMessage: {
        McapMessage msg;
        msg.channel = r.get<std::uint16_t>();
        (void)r.get<std::uint32_t>();
        msg.log_time_ns = r.get<std::uint64_t>();
        msg.publish_time_ns = r.get<std::uint64_t>();
        const std::uint8_t* p = r.take(r.left());
        msg.data.assign(p, p + (len - 22));
        if (!out.channels.count(msg.channel))
          r.fail("a message on channel " + std::to_string(msg.channel) + ", which no Channel record defines");
        out.messages.push_back(std::move(msg));
        break;
      }
      case kChunk: {
        if (in_chunk) r.fail("a chunk inside a chunk");
        (void)r.get<std::uint64_t>();
        (void)r.get<std::uint64_t>();
        const auto size = r.get<std::uint64_t>();
        const auto want_crc = r.get<std::uint32_t>();
        const std::string how = r.str();
        const auto n = r.get<std::uint64_t>();
        const std::uint8_t* p = r.take(n);
        const Bytes data = decompress(how, p, n, size, path + " (chunk at byte " + std::to_string(start - 9) + ")");
        if (want_crc != 0 && crc(data.data(), data.size()) != want_crc)
          r.fail("a chunk whose CRC does not match its records");
        Cursor inner(data.data(), data.size(), path + " (chunk at byte " + std::to_string(start - 9) + ")", 0);
        bool unused = false;
        read_records(inner, out, true, path, unused);
        break;
      }
      case kDataEnd:
      case kFooter:
        if (in_chunk) r.fail("a DataEnd or Footer inside a chunk");
        ended = true;
        return;
      default: break;  // indexes, attachments, metadata: the messages are all we need
    }
  }
}

}  // namespace

McapContents read_mcap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  const Bytes file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (file.size() < 8 || std::memcmp(file.data(), kMagic, 8) != 0)
    throw std::runtime_error(path + ": not an MCAP file (no MCAP magic at the start)");
  McapContents out;
  Cursor c(file.data() + 8, file.size() - 8, path, 8);
  bool ended = false;
  read_records(c, out, false, path, ended);
  if (!ended)
    throw std::runtime_error(path + ": truncated: the file ends (byte " + std::to_string(file.size()) +
                             ") before its DataEnd record and footer");
  if (file.size() < 16 || std::memcmp(file.data() + file.size() - 8, kMagic, 8) != 0)
    throw std::runtime_error(path + ": truncated: no MCAP magic at the end of the file");
  std::stable_sort(out.messages.begin(), out.messages.end(),
                   [](const McapMessage& a, const McapMessage& b) { return a.log_time_ns < b.log_time_ns; });
  return out;
}

}  // namespace activeslam::interop
