#include "activeslam/report/shards.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace activeslam::report;

namespace {

class ShardsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("shards_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Shard K of N of a run of `tasks` whose row t is {"task": t, "value": t * 10}.
  std::string write(const ShardSpec& s, int tasks, const nlohmann::json& header = {{"seed", 1}},
                    int skip_task = -1) {
    std::vector<nlohmann::json> rows;
    for (int t = 0; t < tasks; ++t)
      if (s.contains(t) && t != skip_task) rows.push_back({{"task", t}, {"value", t * 10}});
    const auto file = dir_ / ("s" + std::to_string(s.index) + "of" + std::to_string(s.count) + "_" +
                              std::to_string(n_++) + ".json");
    std::ofstream(file) << make_shard("tool", s, tasks, header, rows).dump();
    return file.string();
  }
  std::string error_of(const std::vector<std::string>& files) {
    try {
      merge_shards("tool", files);
    } catch (const ShardError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
  int n_ = 0;
};

}  // namespace

TEST(ShardSpec, ParsesKOverNAndRefusesTheRest) {
  const ShardSpec s = parse_shard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  EXPECT_TRUE(s.contains(7));
  EXPECT_FALSE(s.contains(8));
  EXPECT_EQ(s.size_of(12), 2);  // 2 and 7
  EXPECT_EQ(s.size_of(2), 0);
  for (const char* bad : {"", "1", "/2", "2/", "2/2", "-1/2", "1/0", "a/b", "1/2/3", "0/100001"})
    EXPECT_THROW(parse_shard(bad), std::invalid_argument) << bad;
}

TEST_F(ShardsTest, MergedRowsAreTheUnsplitRunsInTaskOrderWhateverTheFileOrder) {
  const auto m = merge_shards("tool", {write({2, 3}, 10), write({0, 3}, 10), write({1, 3}, 10)});
  ASSERT_EQ(m.tasks, 10);
  ASSERT_EQ(m.rows.size(), 10u);
  for (int t = 0; t < 10; ++t) {
    EXPECT_EQ(m.rows[static_cast<size_t>(t)], (nlohmann::json{{"value", t * 10}})) << t;
  }
  EXPECT_EQ(m.header, (nlohmann::json{{"seed", 1}}));
}

TEST_F(ShardsTest, ShardsOfAnotherRunAMissingOneOrAnUnfinishedOneAreRefusedByName) {
  const auto a = write({0, 2}, 6), b = write({1, 2}, 6);
  EXPECT_NE(error_of({a}).find("shards missing: 1/2"), std::string::npos) << error_of({a});
  EXPECT_NE(error_of({a, a}).find("is also " + a), std::string::npos) << error_of({a, a});
  const auto other_seed = write({1, 2}, 6, {{"seed", 2}});
  EXPECT_NE(error_of({a, other_seed}).find(other_seed + ": header.seed differs"), std::string::npos)
      << error_of({a, other_seed});
  const auto other_count = write({1, 3}, 6);
  EXPECT_NE(error_of({a, other_count}).find("shard.count: 3"), std::string::npos);
  const auto other_tasks = write({1, 2}, 8);
  EXPECT_NE(error_of({a, other_tasks}).find("tasks: 8"), std::string::npos);
  const auto unfinished = write({1, 2}, 6, {{"seed", 1}}, /*skip_task=*/3);
  EXPECT_NE(error_of({a, unfinished}).find("unfinished shard"), std::string::npos) << error_of({a, unfinished});
  EXPECT_EQ(error_of({a, b}), "");
  const auto missing = (dir_ / "none.json").string();
  EXPECT_NE(error_of({missing}).find(missing + ": cannot open"), std::string::npos);
  const auto garbage = (dir_ / "garbage.json").string();
  std::ofstream(garbage) << "{\"format\": \"activeslam shard\", \"tool\": ";
  EXPECT_NE(error_of({garbage}).find(garbage + ": not JSON"), std::string::npos) << error_of({garbage});
  std::ofstream(garbage) << R"({"format": "activeslam shard", "tool": "other"})";
  EXPECT_NE(error_of({garbage}).find("tool: 'other'"), std::string::npos);
  std::ofstream(garbage) << R"({"format": "activeslam shard", "tool": "tool", "shard": {"index": "x", "count": 2}})";
  EXPECT_NE(error_of({garbage}).find("index: \"x\""), std::string::npos) << error_of({garbage});
}
