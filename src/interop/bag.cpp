#include "activeslam/interop/bag.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "activeslam/interop/mcap.hpp"
#include "compression.hpp"

namespace fs = std::filesystem;

namespace activeslam::interop {

const BagTopic* Bag::find(const std::string& name) const {
  for (const auto& t : topics)
    if (t.name == name) return &t;
  return nullptr;
}

namespace {

void set_encoding(BagTopic& t, const std::string& name) {
  t.encoding_name = name;
  t.encoding = name == "ros1" ? Encoding::kRos1 : Encoding::kCdr;
}

void sort_by_time(Bag& bag) {
  std::stable_sort(bag.messages.begin(), bag.messages.end(),
                   [](const BagMessage& a, const BagMessage& b) { return a.log_time_ns < b.log_time_ns; });
  for (auto& t : bag.topics) t.messages = 0;
  for (const auto& m : bag.messages) ++bag.topics[m.topic].messages;
}

// One topic per (name, type, encoding): a recording may hold several publishers of a topic.
std::size_t topic_index(Bag& bag, std::map<std::string, std::size_t>& seen, const std::string& name,
                        const std::string& type, const std::string& encoding) {
  const std::string key = name + '\n' + type + '\n' + encoding;
  auto it = seen.find(key);
  if (it != seen.end()) return it->second;
  BagTopic t;
  t.name = name;
  t.type = type;
  set_encoding(t, encoding);
  bag.topics.push_back(t);
  return seen[key] = bag.topics.size() - 1;
}

Bag from_mcap(const std::string& path, McapContents&& mc, Bag bag) {
  std::map<std::string, std::size_t> seen;
  std::map<std::uint16_t, std::size_t> of_channel;
  for (const auto& [id, ch] : mc.channels) {
    const auto s = mc.schemas.find(ch.schema_id);
    const std::string type = s == mc.schemas.end() ? "" : s->second.name;
    of_channel[id] = topic_index(bag, seen, ch.topic, type, ch.message_encoding);
  }
  for (auto& m : mc.messages)
    bag.messages.push_back({of_channel.at(m.channel), static_cast<std::int64_t>(m.log_time_ns),
                            std::move(m.data)});
  (void)path;
  return bag;
}

void read_sqlite3(const std::string& path, Bag& bag) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string why = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error("cannot open the rosbag2 database " + path + ": " + why);
  }
  auto fail = [&](const std::string& what) {
    const std::string why = sqlite3_errmsg(db);
    sqlite3_close(db);
    throw std::runtime_error(path + ": " + what + ": " + why);
  };
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db, "SELECT id, name, type, serialization_format FROM topics", -1, &st, nullptr) != SQLITE_OK)
    fail("not a rosbag2 database (no topics table)");
  std::map<std::string, std::size_t> seen;
  std::map<std::int64_t, std::size_t> of_id;
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    auto text = [&](int col) {
      const auto* t = sqlite3_column_text(st, col);
      return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
    };
    of_id[sqlite3_column_int64(st, 0)] = topic_index(bag, seen, text(1), text(2), text(3));
  }
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE) fail("cannot read its topics");
  if (sqlite3_prepare_v2(db, "SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp", -1, &st, nullptr) != SQLITE_OK)
    fail("not a rosbag2 database (no messages table)");
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    const auto it = of_id.find(sqlite3_column_int64(st, 0));
    if (it == of_id.end()) continue;
    const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(st, 2));
    const int n = sqlite3_column_bytes(st, 2);
    bag.messages.push_back({it->second, sqlite3_column_int64(st, 1), p ? Bytes(p, p + n) : Bytes()});
  }
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE) fail("cannot read its messages (corrupt or truncated?)");
  sqlite3_close(db);
}

}  // namespace

Bag read_bag(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::runtime_error("cannot open " + path + ": no such file or folder");
  if (fs::is_directory(path, ec)) {
    if (!fs::exists(fs::path(path) / "metadata.yaml"))
      throw std::runtime_error(path + ": a folder without metadata.yaml is not a rosbag2 bag");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(path))
      if (e.path().extension() == ".mcap" || e.path().extension() == ".db3") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw std::runtime_error(path + ": a rosbag2 folder without .mcap or .db3 files");
    Bag bag;
    bag.path = path;
    for (const auto& f : files) {
      Bag part;
      if (f.extension() == ".mcap") {
        part.format = "mcap";
        part = from_mcap(f.string(), read_mcap(f.string()), part);
      } else {
        part.format = "rosbag2-sqlite3";
        read_sqlite3(f.string(), part);
      }
      bag.format = part.format;
      // Merge: topics by name, type and encoding.
      std::map<std::string, std::size_t> seen;
      for (std::size_t i = 0; i < bag.topics.size(); ++i)
        seen[bag.topics[i].name + '\n' + bag.topics[i].type + '\n' + bag.topics[i].encoding_name] = i;
      std::vector<std::size_t> remap;
      for (const auto& t : part.topics) remap.push_back(topic_index(bag, seen, t.name, t.type, t.encoding_name));
      for (auto& m : part.messages) bag.messages.push_back({remap[m.topic], m.log_time_ns, std::move(m.data)});
    }
    sort_by_time(bag);
    return bag;
  }
  char head[16] = {};
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open " + path);
    in.read(head, sizeof head);
  }
  Bag bag;
  bag.path = path;
  if (std::memcmp(head, "#ROSBAG V", 9) == 0) {
    bag = read_ros1_bag(path);
  } else if (std::memcmp(head, "\x89MCAP0\r\n", 8) == 0) {
    bag.format = "mcap";
    bag = from_mcap(path, read_mcap(path), bag);
  } else if (std::memcmp(head, "SQLite format 3", 15) == 0) {
    bag.format = "rosbag2-sqlite3";
    read_sqlite3(path, bag);
  } else {
    throw std::runtime_error(path + ": neither a ROS 1 bag, an MCAP file nor a rosbag2 database "
                                    "(its first bytes are none of their magics)");
  }
  sort_by_time(bag);
  return bag;
}

}  // namespace activeslam::interop
