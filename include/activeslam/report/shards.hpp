#pragma once
// One evaluation split into shards that run anywhere (other processes, other machines, Ray
// workers) and merge into the result of the unsplit run. Shard K of N holds the tasks t with
// t % N == K, so each shard sees every world; a task's seed depends on t alone, so the merged
// rows are the rows one process computes.
//
// A shard file is JSON: {"format": "activeslam shard", "tool", "shard": {"index", "count"},
// "tasks", "header", "rows": [{"task": t, ...}, ...]}. The header carries what the merge needs
// to write the result (settings, worlds); every shard of a run must carry the same one.

#include <nlohmann/json.hpp>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace activeslam::report {

struct ShardSpec {
  int index = 0;  ///< K in "K/N", 0 <= K < N
  int count = 1;  ///< N
  bool contains(int task) const { return task % count == index; }
  /// Tasks of [0, tasks) in this shard.
  int size_of(int tasks) const { return tasks > index ? (tasks - index + count - 1) / count : 0; }
};

/// "K/N" with 0 <= K < N <= 100000; throws std::invalid_argument naming the text otherwise.
ShardSpec parse_shard(const std::string& text);

class ShardError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The shard file of `rows` (each with a "task" field) for shard `s` of a run of `tasks`.
nlohmann::json make_shard(const std::string& tool, const ShardSpec& s, int tasks,
                          const nlohmann::json& header, std::vector<nlohmann::json> rows);

/// Writes make_shard(...) to `path` whole: into path + ".part", renamed once complete, so a
/// lost worker leaves no half shard. Throws ShardError naming the file it could not write.
void write_shard(const std::string& path, const std::string& tool, const ShardSpec& s, int tasks,
                 const nlohmann::json& header, std::vector<nlohmann::json> rows);


struct MergedShards {
  nlohmann::json header;
  int tasks = 0;
  std::vector<nlohmann::json> rows;  ///< rows[t] is task t's, its "task" field removed
};

/// Reads the shard files of one run of `tool`; throws ShardError naming the file, the field
/// and the value when one is unreadable, of another tool or run (count, tasks, header), given
/// twice, incomplete, or when a shard is missing.
MergedShards merge_shards(const std::string& tool, const std::vector<std::string>& files);

}  // namespace activeslam::report
