#include "activeslam/report/shards.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace activeslam::report {

ShardSpec parse_shard(const std::string& text) {
  const auto bad = [&] {
    return std::invalid_argument("shard '" + text + "': expected K/N with 0 <= K < N <= 100000");
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) throw bad();
  const auto number = [&](const std::string& s) {
    if (s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) throw bad();
    return std::stoi(s);
  };
  ShardSpec s{number(text.substr(0, slash)), number(text.substr(slash + 1))};
  if (s.count < 1 || s.count > 100000 || s.index >= s.count) throw bad();
  return s;
}

nlohmann::json make_shard(const std::string& tool, const ShardSpec& s, int tasks,
                          const nlohmann::json& header, std::vector<nlohmann::json> rows) {
  return {{"format", "activeslam shard"},
          {"tool", tool},
          {"shard", {{"index", s.index}, {"count", s.count}}},
          {"tasks", tasks},
          {"header", header},
          {"rows", std::move(rows)}};
}

void write_shard(const std::string& path, const std::string& tool, const ShardSpec& s, int tasks,
                 const nlohmann::json& header, std::vector<nlohmann::json> rows) {
  const std::string part = path + ".part";
  std::ofstream f(part);
  f << make_shard(tool, s, tasks, header, std::move(rows)).dump() << '\n';
  f.close();
  if (!f) throw ShardError("cannot write " + part);
  if (std::rename(part.c_str(), path.c_str()) != 0) throw ShardError("cannot rename " + part + " to " + path);
}

namespace {

// The first key path at which two headers differ, e.g. "header.settings.seed".
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b, const std::string& at) {
  if (a.is_object() && b.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (!b.contains(k)) return at + "." + k;
      if (v != b[k]) return first_difference(v, b[k], at + "." + k);
    }
    for (const auto& [k, v] : b.items())
      if (!a.contains(k)) return at + "." + k;
  }
  if (a.is_array() && b.is_array() && a.size() == b.size())
    for (size_t i = 0; i < a.size(); ++i)
      if (a[i] != b[i]) return first_difference(a[i], b[i], at + "[" + std::to_string(i) + "]");
  return at;
}

template <class T>
T field(const nlohmann::json& j, const std::string& file, const std::string& name) {
  try {
    return j.at(name).get<T>();
  } catch (const nlohmann::json::exception&) {
    const std::string value = j.contains(name) ? j[name].dump() : "missing";
    throw ShardError(file + ": " + name + ": " + (value.size() > 80 ? value.substr(0, 80) + "..." : value) +
                     " is not a valid value");
  }
}

}  // namespace

MergedShards merge_shards(const std::string& tool, const std::vector<std::string>& files) {
  if (files.empty()) throw ShardError("no shard files given");
  MergedShards m;
  std::string first_file;
  int count = 0;
  std::map<int, std::string> seen;  // shard index -> its file
  std::vector<bool> have;
  for (const auto& file : files) {
    std::ifstream in(file);
    if (!in) throw ShardError(file + ": cannot open");
    nlohmann::json j;
    try {
      in >> j;
    } catch (const nlohmann::json::exception& e) {
      throw ShardError(file + ": not JSON: " + e.what());
    }
    if (!j.is_object() || j.value("format", "") != "activeslam shard")
      throw ShardError(file + ": format: not an activeslam shard file");
    const auto t = field<std::string>(j, file, "tool");
    if (t != tool) throw ShardError(file + ": tool: '" + t + "', expected '" + tool + "'");
    if (!j.contains("shard") || !j["shard"].is_object()) throw ShardError(file + ": shard: missing");
    const int index = field<int>(j["shard"], file, "index");
    const int n = field<int>(j["shard"], file, "count");
    const int tasks = field<int>(j, file, "tasks");
    if (n < 1 || index < 0 || index >= n)
      throw ShardError(file + ": shard: " + std::to_string(index) + "/" + std::to_string(n) + " is not K/N with 0 <= K < N");
    if (tasks < 0) throw ShardError(file + ": tasks: " + std::to_string(tasks) + " is negative");
    if (!j.contains("header")) throw ShardError(file + ": header: missing");
    if (first_file.empty()) {
      first_file = file;
      count = n;
      m.tasks = tasks;
      m.header = j["header"];
      m.rows.resize(static_cast<size_t>(tasks));
      have.assign(static_cast<size_t>(tasks), false);
    } else {
      if (n != count)
        throw ShardError(file + ": shard.count: " + std::to_string(n) + ", but " + first_file + " has " + std::to_string(count));
      if (tasks != m.tasks)
        throw ShardError(file + ": tasks: " + std::to_string(tasks) + ", but " + first_file + " has " + std::to_string(m.tasks));
      if (j["header"] != m.header)
        throw ShardError(file + ": " + first_difference(j["header"], m.header, "header") +
                         " differs from " + first_file + "'s: the shards are of different runs");
    }
    if (const auto it = seen.find(index); it != seen.end())
      throw ShardError(file + ": shard " + std::to_string(index) + "/" + std::to_string(n) + " is also " + it->second);
    seen[index] = file;
    const ShardSpec spec{index, n};
    if (!j.contains("rows") || !j["rows"].is_array()) throw ShardError(file + ": rows: missing");
    int rows_here = 0;
    for (auto& row : j["rows"]) {
      if (!row.is_object()) throw ShardError(file + ": rows: an entry is not an object");
      const int task = field<int>(row, file, "task");
      if (task < 0 || task >= tasks || !spec.contains(task))
        throw ShardError(file + ": rows: task " + std::to_string(task) + " is not in shard " +
                         std::to_string(index) + "/" + std::to_string(n) + " of " + std::to_string(tasks) + " tasks");
      if (have[static_cast<size_t>(task)]) throw ShardError(file + ": rows: task " + std::to_string(task) + " twice");
      have[static_cast<size_t>(task)] = true;
      row.erase("task");
      m.rows[static_cast<size_t>(task)] = std::move(row);
      ++rows_here;
    }
    if (rows_here != spec.size_of(tasks))
      throw ShardError(file + ": rows: " + std::to_string(rows_here) + " tasks, shard " + std::to_string(index) + "/" +
                       std::to_string(n) + " has " + std::to_string(spec.size_of(tasks)) + " (an unfinished shard)");
  }
  if (static_cast<int>(seen.size()) != count) {
    std::ostringstream missing;
    for (int k = 0, listed = 0; k < count && listed < 10; ++k)
      if (!seen.count(k)) missing << (listed++ ? ", " : "") << k << "/" << count;
    throw ShardError("shards missing: " + missing.str() + " (" + std::to_string(seen.size()) + " of " +
                     std::to_string(count) + " given)");
  }
  return m;
}

}  // namespace activeslam::report
