#include "activeslam/policy/q_policy.hpp"

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "../common/onnx_model.hpp"
#include "../common/yaml_reader.hpp"
#include "activeslam/common/hash.hpp"

namespace activeslam::policy {

namespace fs = std::filesystem;

using common::read_bytes;

std::string card_path_for(const std::string& model_path) { return common::card_path_for(model_path); }

ModelCard load_model_card(const std::string& card_path) {
  const std::string text = read_bytes(card_path, "model card (a YAML file beside the .onnx)");
  const YAML::Node root = common::parse_yaml(text, card_path);
  if (!root || !root.IsMap()) throw ConfigError(card_path, "", "a model card must be a YAML map");
  common::MapReader r(root, "", card_path);
  r.expect_keys({"format", "name", "onnx", "onnx_fnv1a64", "algo", "reward", "reward_params",
                 "observation", "actions", "outputs", "training", "export", "evaluation"});
  ModelCard c;
  c.card_path = card_path;
  const std::string format = r.string("format");
  if (format != "activeslam-policy-1")
    r.fail("format", "expected activeslam-policy-1", r.get("format"));
  c.name = r.string("name");
  c.algo = r.string("algo");
  if (c.algo != "dqn" && c.algo != "ddqn" && c.algo != "d3qn")
    r.fail("algo", "expected dqn, ddqn or d3qn", r.get("algo"));
  const std::string reward = r.string("reward");
  if (reward == "paper") c.reward = RewardKind::kPaper;
  else if (reward == "goal") c.reward = RewardKind::kGoal;
  else r.fail("reward", "expected paper or goal", r.get("reward"));
  const std::string onnx = r.string("onnx");
  c.onnx_path = (fs::path(card_path).parent_path() / onnx).string();
  c.onnx_fnv1a64 = common::hash_field(r, "onnx_fnv1a64");

  common::MapReader o = r.map("observation");
  o.expect_keys({"size", "sectors", "clip_range_m", "stack", "frame_offsets", "with_goal",
                 "goal_distance_max_m", "motion_compensated", "sensor", "layout"});
  c.observation_size = o.integer("size", 0, 1, 100000);
  if (!o.has("size")) o.fail_missing("size");
  for (const char* k : {"sectors", "stack", "with_goal", "clip_range_m", "goal_distance_max_m"})
    if (!o.has(k)) o.fail_missing(k);
  c.observation.sectors = o.integer("sectors", 0, 1, 4096);
  c.observation.stack = o.integer("stack", 0, 1, 64);
  c.observation.with_goal = o.boolean("with_goal", true);
  c.observation.clip_range_m = o.positive("clip_range_m");
  c.observation.goal_distance_max_m = o.positive("goal_distance_max_m");
  c.observation.motion_compensated = o.boolean("motion_compensated", false);  // older cards: off
  if (o.has("frame_offsets")) {  // older cards: consecutive frames
    const auto v = o.numbers(o.get("frame_offsets"), o.field("frame_offsets"),
                             static_cast<size_t>(c.observation.stack));
    bool ok = true;
    for (double x : v) {
      ok = ok && x == std::floor(x) && x >= 0 && x <= 1000;  // checked before the cast
      if (ok) c.observation.frame_offsets.push_back(static_cast<int>(x));
    }
    try {
      if (ok) ObservationBuilder check(c.observation);
    } catch (const std::invalid_argument&) {
      ok = false;
    }
    if (!ok)
      o.fail(o.field("frame_offsets"),
             "expected stack increasing whole steps from 0 (at most 1000)", o.get("frame_offsets"));
  }
  try {
    c.sensor = sensors::parse_sensor_kind(o.string("sensor", "lidar"));  // no key: the lidar
  } catch (const std::invalid_argument&) {
    o.fail(o.field("sensor"), "expected " + common::enum_choices(sensors::kSensorKindNames), o.get("sensor"));
  }
  const int expected = ObservationBuilder(c.observation).size();
  if (expected != c.observation_size)
    o.fail(o.field("size"),
           "does not match sectors * stack (+ 2 with the goal) = " + std::to_string(expected),
           o.get("size"));

  YAML::Node acts = r.get("actions");
  if (!acts.IsSequence() || acts.size() != static_cast<size_t>(kNumActions))
    r.fail("actions", "expected the " + std::to_string(kNumActions) + " [v_mps, omega_radps] pairs",
           acts);
  for (size_t i = 0; i < acts.size(); ++i) {
    const std::string f = "actions[" + std::to_string(i) + "]";
    const auto v = r.numbers(acts[i], f, 2);
    const Action& mine = kActions[i];
    // A network trained on another action table would pick the right index for the wrong
    // motion: refuse it.
    if (std::abs(v[0] - mine.v_mps) > 1e-6 || std::abs(v[1] - mine.omega_radps) > 1e-6)
      r.fail(f, "differs from this build's action table (" + std::to_string(mine.v_mps) + ", " +
                    std::to_string(mine.omega_radps) + ")",
             acts[i]);
    c.actions.push_back({v[0], v[1]});
  }
  if (r.integer("outputs", -1, 1, 1000) != kNumActions) {
    if (!r.has("outputs")) r.fail_missing("outputs");
    r.fail("outputs", "expected " + std::to_string(kNumActions), r.get("outputs"));
  }
  // Informational sections: free-form, but they must be maps if present.
  for (const char* k : {"reward_params", "training", "export", "evaluation"})
    if (r.has(k) && !r.get(k).IsMap()) r.fail(k, "expected a map", r.get(k));
  return c;
}

struct QPolicy::Impl {
  ModelCard card;
  cv::dnn::Net net;
  cv::Mat input;
};

QPolicy::QPolicy(const std::string& model_path) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.card = load_model_card(card_path_for(model_path));
  m.net = common::read_onnx(m.card.onnx_path, m.card.onnx_fnv1a64, m.card.card_path);
  m.input = cv::Mat(1, m.card.observation_size, CV_32F, cv::Scalar(0.5f));
  // The card's shapes against the network's: one trial forward of an input of the card's size.
  cv::Mat out;
  try {
    m.net.setInput(m.input);
    out = m.net.forward();
  } catch (const cv::Exception& e) {
    throw ConfigError(m.card.onnx_path, "observation.size",
                      "the network rejects an input of the card's size " +
                          std::to_string(m.card.observation_size) + ": " + e.what());
  }
  if (out.total() != static_cast<size_t>(kNumActions))
    throw ConfigError(m.card.onnx_path, "outputs",
                      "the network gives " + std::to_string(out.total()) +
                          " outputs for one observation, the card and this build " +
                          std::to_string(kNumActions));
  for (size_t i = 0; i < out.total(); ++i)
    if (!std::isfinite(out.ptr<float>()[i]))
      throw ConfigError(m.card.onnx_path, "", "the network returns non-finite Q-values "
                        "(an ONNX opset OpenCV 4.6 runs incorrectly? export with opset 13-17)");
}

QPolicy::~QPolicy() = default;
QPolicy::QPolicy(QPolicy&&) noexcept = default;
QPolicy& QPolicy::operator=(QPolicy&&) noexcept = default;

const ModelCard& QPolicy::card() const { return impl_->card; }

std::array<float, kNumActions> QPolicy::q_values(const std::vector<float>& obs) {
  Impl& m = *impl_;
  if (obs.size() != static_cast<size_t>(m.card.observation_size))
    throw std::invalid_argument("QPolicy: observation of size " + std::to_string(obs.size()) +
                                ", the model " + m.card.name + " expects " +
                                std::to_string(m.card.observation_size));
  float* in = m.input.ptr<float>();
  for (size_t i = 0; i < obs.size(); ++i) {
    if (!std::isfinite(obs[i]))
      throw std::invalid_argument("QPolicy: observation[" + std::to_string(i) + "] is " +
                                  std::to_string(obs[i]));
    in[i] = obs[i];
  }
  m.net.setInput(m.input);
  const cv::Mat out = m.net.forward();
  std::array<float, kNumActions> q{};
  for (int i = 0; i < kNumActions; ++i) q[static_cast<size_t>(i)] = out.ptr<float>()[i];
  return q;
}

int greedy_action(const std::array<float, kNumActions>& q) {
  int best = 0;
  for (int i = 1; i < kNumActions; ++i)
    if (q[static_cast<size_t>(i)] > q[static_cast<size_t>(best)]) best = i;
  return best;
}

int QPolicy::act(const std::vector<float>& obs) { return greedy_action(q_values(obs)); }

std::string reference_path_for(const ModelCard& card) {
  fs::path p(card.card_path);
  return (p.parent_path() / (p.stem().string() + ".reference.csv")).string();
}

ReferenceCheck check_reference(QPolicy& policy, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", "cannot open the reference file");
  const int n = policy.card().observation_size;
  ReferenceCheck c;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<float> v;
    std::stringstream ss(line);
    try {
      for (std::string tok; std::getline(ss, tok, ',');) {
        size_t used = 0;
        v.push_back(std::stof(tok, &used));
        if (used != tok.size()) throw std::invalid_argument(tok);
      }
    } catch (const std::exception&) {
      throw ConfigError(path + ":" + std::to_string(line_no), "", "expected comma-separated numbers");
    }
    if (v.size() != static_cast<size_t>(n + kNumActions))
      throw ConfigError(path + ":" + std::to_string(line_no), "",
                        "expected " + std::to_string(n + kNumActions) + " numbers, got " +
                            std::to_string(v.size()));
    const auto q = policy.q_values(std::vector<float>(v.begin(), v.begin() + n));
    for (int a = 0; a < kNumActions; ++a)
      c.max_abs_error = std::max(c.max_abs_error, static_cast<double>(std::abs(
                                                      q[static_cast<size_t>(a)] - v[static_cast<size_t>(n + a)])));
    ++c.rows;
  }
  return c;
}

}  // namespace activeslam::policy
