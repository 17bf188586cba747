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
  return parse_model_card(read_bytes(card_path, "model card (a YAML file beside the .onnx)"),
                          card_path);
}

ModelCard parse_model_card(const std::string& text, const std::string& card_path) {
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

  // The table names one of this build's action sets by its content: a network trained on
  // another table would pick the right index for the wrong motion, so anything else is
  // refused.
  YAML::Node acts = r.get("actions");
  if (!acts.IsSequence() || acts.size() == 0)
    r.fail("actions", "expected a list of [v_mps, omega_radps] pairs (the action table of " +
                          common::enum_choices(kActionSetNames) + ")",
           acts);
  for (size_t i = 0; i < acts.size(); ++i) {
    const auto v = r.numbers(acts[i], "actions[" + std::to_string(i) + "]", 2);
    c.actions.push_back({v[0], v[1]});
  }
  auto same = [](const Action& a, const Action& b) {
    return std::abs(a.v_mps - b.v_mps) <= kActionTolerance &&
           std::abs(a.omega_radps - b.omega_radps) <= kActionTolerance;
  };
  bool matched = false;
  for (const auto& [set, name] : kActionSetNames) {
    const std::vector<Action>& t = actions_of(set);
    if (t.size() == c.actions.size() && std::equal(t.begin(), t.end(), c.actions.begin(), same)) {
      c.action_set = set;
      matched = true;
      break;
    }
  }
  if (!matched) {
    std::string sizes;
    for (const auto& [set, name] : kActionSetNames)
      sizes += (sizes.empty() ? "" : ", ") + std::string(name) + " " + std::to_string(actions_of(set).size());
    const std::string none = "matches no action table of this build (" + sizes + " actions)";
    // A set of the same length: name the first entry that differs from it.
    for (const auto& [set, name] : kActionSetNames) {
      const std::vector<Action>& t = actions_of(set);
      if (t.size() != c.actions.size()) continue;
      for (size_t i = 0; i < t.size(); ++i)
        if (!same(t[i], c.actions[i]))
          r.fail("actions[" + std::to_string(i) + "]",
                 "differs from the action table '" + std::string(name) + "' (" + std::to_string(t[i].v_mps) +
                     ", " + std::to_string(t[i].omega_radps) + "): the table " + none,
                 acts[i]);
    }
    r.fail("actions", "a table of " + std::to_string(c.actions.size()) + " actions " + none, acts);
  }
  const int outputs = r.integer("outputs", -1, 1, 1000);
  if (!r.has("outputs")) r.fail_missing("outputs");
  if (outputs != static_cast<int>(c.actions.size()))
    r.fail("outputs",
           "expected " + std::to_string(c.actions.size()) + ", the size of the card's action table ('" +
               to_string(c.action_set) + "')",
           r.get("outputs"));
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
  if (out.total() != m.card.actions.size())
    throw ConfigError(m.card.onnx_path, "outputs",
                      "the network gives " + std::to_string(out.total()) +
                          " outputs for one observation, its card " + m.card.card_path + " says " +
                          std::to_string(m.card.actions.size()) + " (the action table '" +
                          to_string(m.card.action_set) + "')");
  for (size_t i = 0; i < out.total(); ++i)
    if (!std::isfinite(out.ptr<float>()[i]))
      throw ConfigError(m.card.onnx_path, "", "the network returns non-finite Q-values "
                        "(an ONNX opset OpenCV 4.6 runs incorrectly? export with opset 13-17)");
}

QPolicy::~QPolicy() = default;
QPolicy::QPolicy(QPolicy&&) noexcept = default;
QPolicy& QPolicy::operator=(QPolicy&&) noexcept = default;

const ModelCard& QPolicy::card() const { return impl_->card; }

std::vector<float> QPolicy::q_values(const std::vector<float>& obs) {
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
  return std::vector<float>(out.ptr<float>(), out.ptr<float>() + m.card.actions.size());
}

int greedy_action(const std::vector<float>& q) {
  if (q.empty()) throw std::invalid_argument("greedy_action: no Q-values");
  int best = 0;
  for (size_t i = 1; i < q.size(); ++i)
    if (q[i] > q[static_cast<size_t>(best)]) best = static_cast<int>(i);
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
  const int outputs = static_cast<int>(policy.card().actions.size());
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
    if (v.size() != static_cast<size_t>(n + outputs))
      throw ConfigError(path + ":" + std::to_string(line_no), "",
                        "expected " + std::to_string(n + outputs) + " numbers (" + std::to_string(n) +
                            " inputs and " + std::to_string(outputs) + " Q-values), got " +
                            std::to_string(v.size()));
    const auto q = policy.q_values(std::vector<float>(v.begin(), v.begin() + n));
    for (int a = 0; a < outputs; ++a)
      c.max_abs_error = std::max(c.max_abs_error, static_cast<double>(std::abs(
                                                      q[static_cast<size_t>(a)] - v[static_cast<size_t>(n + a)])));
    ++c.rows;
  }
  return c;
}

}  // namespace activeslam::policy
