#include "activeslam/policy/q_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "activeslam/common/config_error.hpp"
#include "activeslam/common/hash.hpp"
#include "../common/model_files.hpp"

namespace activeslam::policy {
namespace {

namespace fs = std::filesystem;
const fs::path kModels = ACTIVESLAM_MODELS_DIR;
// Tiny networks on the wait table whose greedy action is always 10, stop (tests/data/models/make.py).
const fs::path kTestModels = fs::path(ACTIVESLAM_TEST_DATA_DIR) / "models";

using activeslam::testing::slurp;
using activeslam::testing::spit;

// Every shipped model against PyTorch's Q-values for the same inputs (written at export).
TEST(QPolicy, OpenCvReproducesPyTorchsQValuesForEveryShippedModel) {
  int models = 0;
  for (const char* required : {"d3qn_goal", "d3qn_paper", "d3qn_avoid"})
    EXPECT_TRUE(fs::exists(kModels / (std::string(required) + ".yaml"))) << required;
  for (const auto& e : fs::directory_iterator(kModels)) {
    if (e.path().extension() != ".yaml") continue;
    if (slurp(e.path()).find("format: activeslam-policy-1") == std::string::npos) continue;  // e.g. the depth network
    ++models;
    QPolicy q(e.path().string());
    const ReferenceCheck c = check_reference(q, reference_path_for(q.card()));
    EXPECT_GE(c.rows, 32) << e.path();
    EXPECT_LE(c.max_abs_error, 1e-4) << e.path();
    std::cout << e.path().filename().string() << ": " << c.rows << " rows, max |dQ| "
              << c.max_abs_error << '\n';
  }
  EXPECT_GE(models, 2);
}

TEST(QPolicy, AReferenceThatDisagreesIsCaught) {
  // The check itself must be able to fail: one Q-value in a copy of the reference, moved.
  QPolicy q((kModels / "d3qn_goal.onnx").string());
  const fs::path copy = fs::temp_directory_path() / "activeslam_bad_reference.csv";
  std::ifstream in(reference_path_for(q.card()));
  std::ofstream out(copy);
  std::string line;
  bool changed = false;
  while (std::getline(in, line)) {
    if (!changed && !line.empty() && line[0] != '#') {
      line = line.substr(0, line.rfind(',')) + ",1234.5";
      changed = true;
    }
    out << line << '\n';
  }
  out.close();
  EXPECT_GT(check_reference(q, copy.string()).max_abs_error, 1.0);
  fs::remove(copy);
}

TEST(QPolicy, ActIsTheArgmaxAndBadObservationsThrow) {
  QPolicy q((kModels / "d3qn_goal.onnx").string());
  EXPECT_EQ(q.card().name, "d3qn_goal");
  EXPECT_EQ(q.card().algo, "d3qn");
  EXPECT_EQ(q.card().reward, RewardKind::kGoal);
  std::vector<float> obs(static_cast<size_t>(q.card().observation_size), 0.8f);
  const auto qv = q.q_values(obs);
  const int a = q.act(obs);
  for (float v : qv) EXPECT_LE(v, qv[static_cast<size_t>(a)]);
  obs[3] = std::nanf("");
  EXPECT_THROW(q.q_values(obs), std::invalid_argument);
  obs.pop_back();
  EXPECT_THROW(q.q_values(obs), std::invalid_argument);
}

TEST(QPolicy, EveryShippedModelIsOnThePapersTable) {
  for (const char* m : {"d3qn_goal", "d3qn_paper", "d3qn_avoid", "d3qn_camera"}) {
    const ModelCard c = load_model_card((kModels / (std::string(m) + ".yaml")).string());
    EXPECT_EQ(c.action_set, ActionSet::kPaper) << m;
    EXPECT_EQ(c.actions.size(), 10u) << m;
  }
}

TEST(QPolicy, AWaitCardLoadsWithItsThirteenActions) {
  QPolicy q((kTestModels / "wait_stop_goal.onnx").string());
  EXPECT_EQ(q.card().action_set, ActionSet::kWait);
  ASSERT_EQ(q.card().actions.size(), 13u);
  EXPECT_EQ(q.card().action(10).v_mps, 0.0);
  EXPECT_EQ(q.card().action(10).omega_radps, 0.0);
  EXPECT_DOUBLE_EQ(q.card().action(11).omega_radps, kPi / 4);
  EXPECT_THROW(q.card().action(13), std::out_of_range);
  const std::vector<float> obs(static_cast<size_t>(q.card().observation_size), 0.5f);
  EXPECT_EQ(q.q_values(obs).size(), 13u);
  EXPECT_EQ(q.act(obs), 10);
  // The reference CSV has the card's 13 Q-values per row.
  const ReferenceCheck c = check_reference(q, reference_path_for(q.card()));
  EXPECT_GE(c.rows, 8);
  EXPECT_LE(c.max_abs_error, 1e-4);
}

TEST(QPolicy, GreedyActionOfAnyLength) {
  EXPECT_EQ(greedy_action({0.f, 2.f, 2.f}), 1);
  EXPECT_EQ(greedy_action(std::vector<float>(13, 0.f)), 0);
  std::vector<float> q(13, 0.f);
  q[12] = 1.f;
  EXPECT_EQ(greedy_action(q), 12);
  EXPECT_THROW(greedy_action({}), std::invalid_argument);
}

TEST(QPolicy, CardPathForModelNames) {
  EXPECT_EQ(card_path_for("x/m.onnx"), "x/m.yaml");
  EXPECT_EQ(card_path_for("x/m.yaml"), "x/m.yaml");
  EXPECT_EQ(card_path_for("d3qn_goal"), (kModels / "d3qn_goal.yaml").string());
}

// Bad models: a copy of the shipped one in a temporary folder, broken one way at a time.
class BadModel : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("activeslam_bad_model_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    onnx_ = slurp(kModels / "d3qn_goal.onnx");
    card_ = slurp(kModels / "d3qn_goal.yaml");
    spit(dir_ / "m.onnx", onnx_);
    card_ = replace(card_, "onnx: d3qn_goal.onnx", "onnx: m.onnx");
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string replace(const std::string& s, const std::string& from, const std::string& to) {
    return activeslam::testing::replace_once(s, from, to);
  }
  // Loads dir_/m.yaml with `card`; returns the error message (empty if it loaded).
  std::string load(const std::string& card) {
    return activeslam::testing::load_error<QPolicy>(dir_ / "m.yaml", card, dir_ / "m.onnx");
  }
  fs::path dir_;
  std::string onnx_, card_;
};

TEST_F(BadModel, TheUnbrokenCopyLoads) { EXPECT_EQ(load(card_), ""); }

TEST_F(BadModel, MissingCardOrNetwork) {
  try {
    QPolicy q((dir_ / "none.onnx").string());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("none.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("model card"), std::string::npos) << e.what();
  }
  fs::remove(dir_ / "m.onnx");
  const std::string m = load(card_);
  EXPECT_NE(m.find("m.onnx"), std::string::npos) << m;
  EXPECT_NE(m.find("cannot open"), std::string::npos) << m;
}

TEST_F(BadModel, ANetworkFromAnotherExportIsRefusedByItsHash) {
  std::string other = onnx_;
  other[other.size() / 2] ^= 0x01;  // one flipped bit in a weight
  spit(dir_ / "m.onnx", other);
  const std::string m = load(card_);
  EXPECT_NE(m.find("onnx_fnv1a64"), std::string::npos) << m;
  EXPECT_NE(m.find("differs from its card"), std::string::npos) << m;
}

TEST_F(BadModel, ACorruptNetworkIsAClearError) {
  const std::string garbage = "this is not an ONNX protobuf \x01\x02\x03 at all";
  spit(dir_ / "m.onnx", garbage);
  const std::string h = hex64(fnv1a(garbage.data(), garbage.size()));
  const auto at = card_.find("onnx_fnv1a64: \"");
  const std::string card = card_.substr(0, at) + "onnx_fnv1a64: \"" + h + "\"" +
                           card_.substr(card_.find('\n', at));
  const std::string m = load(card);
  EXPECT_NE(m.find("not a well-formed ONNX file"), std::string::npos) << m;
}

TEST_F(BadModel, ACardWhoseInputSizeTheNetworkRejects) {
  // Half the sectors: the card is self-consistent (sectors * stack + 2) but the network wants
  // the shipped size.
  const ModelCard shipped = load_model_card((kModels / "d3qn_goal.yaml").string());
  const int sectors = shipped.observation.sectors / 2;
  const int size = sectors * shipped.observation.stack + 2;
  std::string card = replace(card_, "  sectors: " + std::to_string(shipped.observation.sectors),
                             "  sectors: " + std::to_string(sectors));
  card = replace(card, "  size: " + std::to_string(shipped.observation_size), "  size: " + std::to_string(size));
  const std::string m = load(card);
  EXPECT_NE(m.find("observation.size"), std::string::npos) << m;
  EXPECT_NE(m.find("rejects an input of the card's size " + std::to_string(size)), std::string::npos) << m;
}

TEST_F(BadModel, ACardThatContradictsItself) {
  const int n = load_model_card((kModels / "d3qn_goal.yaml").string()).observation_size;
  const std::string m = load(replace(card_, "  size: " + std::to_string(n), "  size: " + std::to_string(n + 1)));
  EXPECT_NE(m.find("observation.size"), std::string::npos) << m;
  EXPECT_NE(m.find(std::to_string(n)), std::string::npos) << m;
}

TEST_F(BadModel, AnotherActionTable) {
  const std::string m = load(replace(card_, "  - [0.4, 0.5235987755982988]", "  - [0.3, 0.5235987755982988]"));
  EXPECT_NE(m.find("actions[0]"), std::string::npos) << m;
  EXPECT_NE(m.find("action table"), std::string::npos) << m;
}

// The wait table's three extra actions, as a card lists them.
const char* const kWaitExtra =
    "  - [0.0, 0.0]\n  - [0.0, 0.7853981633974483]\n  - [0.0, -0.7853981633974483]\n";
const char* const kLastPaperAction = "  - [0.2, -0.5235987755982988]\n";

TEST_F(BadModel, ATableOfNoActionSet) {
  // One action more than the paper's: no set has 11.
  std::string m = load(replace(card_, kLastPaperAction, std::string(kLastPaperAction) + "  - [0.0, 0.0]\n"));
  EXPECT_NE(m.find("m.yaml"), std::string::npos) << m;
  EXPECT_NE(m.find("actions: a table of 11 actions matches no action table"), std::string::npos) << m;
  EXPECT_NE(m.find("paper 10, wait 13"), std::string::npos) << m;
  // Thirteen, but turning in place at another rate: the first entry that is not wait's.
  std::string other = replace(kWaitExtra, "  - [0.0, -0.7853981633974483]", "  - [0.0, -0.5]");
  m = load(replace(card_, kLastPaperAction, std::string(kLastPaperAction) + other));
  EXPECT_NE(m.find("actions[12]"), std::string::npos) << m;
  EXPECT_NE(m.find("differs from the action table 'wait'"), std::string::npos) << m;
  EXPECT_NE(m.find("-0.5"), std::string::npos) << m;
  // The tolerance is 1e-9: 1e-8 off is another table, 1e-12 off is the same one.
  m = load(replace(card_, "  - [0.4, 0.5235987755982988]", "  - [0.4, 0.5235987855982988]"));
  EXPECT_NE(m.find("actions[0]"), std::string::npos) << m;
  EXPECT_EQ(load(replace(card_, "  - [0.4, 0.5235987755982988]", "  - [0.4, 0.523598775599]")), "");
}

TEST_F(BadModel, OutputsThatDisagreeWithTheTableOrTheNetwork) {
  // The paper's table with 13 outputs.
  std::string m = load(replace(card_, "outputs: 10", "outputs: 13"));
  EXPECT_NE(m.find("m.yaml"), std::string::npos) << m;
  EXPECT_NE(m.find("outputs: expected 10, the size of the card's action table ('paper'), got '13'"),
            std::string::npos) << m;
  // The wait table and 13 outputs, on a network of 10.
  const std::string wait_card =
      replace(replace(card_, kLastPaperAction, std::string(kLastPaperAction) + kWaitExtra), "outputs: 10",
              "outputs: 13");
  m = load(wait_card);
  EXPECT_NE(m.find("m.onnx: outputs: the network gives 10 outputs for one observation"), std::string::npos) << m;
  EXPECT_NE(m.find("m.yaml says 13 (the action table 'wait')"), std::string::npos) << m;
  // The wait table with the paper's 10 outputs.
  m = load(replace(card_, kLastPaperAction, std::string(kLastPaperAction) + kWaitExtra));
  EXPECT_NE(m.find("outputs: expected 13, the size of the card's action table ('wait'), got '10'"),
            std::string::npos) << m;
  m = load(replace(card_, "outputs: 10\n", ""));
  EXPECT_NE(m.find("missing required key 'outputs'"), std::string::npos) << m;
}

TEST(QPolicy, AThirteenOutputNetworkUnderAPaperCardIsRefused) {
  const fs::path dir = fs::temp_directory_path() / "activeslam_wait_under_paper";
  fs::create_directories(dir);
  spit(dir / "w.onnx", slurp(kTestModels / "wait_stop_goal.onnx"));
  std::string card = slurp(kTestModels / "wait_stop_goal.yaml");
  card = activeslam::testing::replace_once(card, "onnx: wait_stop_goal.onnx", "onnx: w.onnx");
  card = activeslam::testing::replace_once(card, kWaitExtra, "");
  card = activeslam::testing::replace_once(card, "outputs: 13", "outputs: 10");
  const std::string m = activeslam::testing::load_error<QPolicy>(dir / "w.yaml", card, dir / "w.onnx");
  EXPECT_NE(m.find("the network gives 13 outputs for one observation"), std::string::npos) << m;
  EXPECT_NE(m.find("says 10 (the action table 'paper')"), std::string::npos) << m;
  fs::remove_all(dir);
}

TEST_F(BadModel, UnknownKeysWrongOutputsAndMalformedYaml) {
  std::string m = load(card_ + "temperature: 3\n");
  EXPECT_NE(m.find("unknown key 'temperature'"), std::string::npos) << m;
  m = load(replace(card_, "outputs: 10", "outputs: 9"));
  EXPECT_NE(m.find("outputs"), std::string::npos) << m;
  m = load(replace(card_, "format: activeslam-policy-1", "format: [unclosed"));
  EXPECT_NE(m.find("malformed YAML"), std::string::npos) << m;
  m = load(replace(card_, "  motion_compensated: true", "  motion_compensated: true\n  sensor: sonar"));
  EXPECT_NE(m.find("observation.sensor"), std::string::npos) << m;
  EXPECT_NE(m.find("sonar"), std::string::npos) << m;
  m = load(replace(card_, "algo: d3qn", "algo: ppo"));
  EXPECT_NE(m.find("algo"), std::string::npos) << m;
  EXPECT_NE(m.find("ppo"), std::string::npos) << m;
}

TEST_F(BadModel, BadFrameOffsets) {
  const int stack = load_model_card((kModels / "d3qn_goal.yaml").string()).observation.stack;
  const std::string at = "  motion_compensated: true";
  // Without the shipped card's own frame_offsets, if it has them.
  std::string card = card_;
  if (const auto k = card.find("\n  frame_offsets:"); k != std::string::npos)
    card.erase(k, card.find('\n', k + 1) - k);
  // The right count, but not increasing from 0; then a count that is not the stack's.
  std::string offsets = "[0";
  for (int k = 1; k < stack; ++k) offsets += ", 0";
  std::string m = load(replace(card, at, at + "\n  frame_offsets: " + offsets + "]"));
  EXPECT_NE(m.find("observation.frame_offsets"), std::string::npos) << m;
  EXPECT_NE(m.find("increasing"), std::string::npos) << m;
  m = load(replace(card, at, at + "\n  frame_offsets: [0, 1.5]"));
  EXPECT_NE(m.find("observation.frame_offsets"), std::string::npos) << m;
  // Consecutive offsets are what a card without the key means: it loads.
  std::string consecutive = "[0";
  for (int k = 1; k < stack; ++k) consecutive += ", " + std::to_string(k);
  EXPECT_EQ(load(replace(card, at, at + "\n  frame_offsets: " + consecutive + "]")), "");
}

}  // namespace
}  // namespace activeslam::policy
