#pragma once
// A trained Q-network (ONNX, run through OpenCV's DNN module) and its model card. The card
// is a YAML file beside the network (models/d3qn_goal.yaml for models/d3qn_goal.onnx) that
// says what the network expects: the observation layout and normalisation, the action table,
// the reward it was trained on. Loading checks the card against the network and its action
// table against this build's action sets (policy::ActionSet), so a stale or swapped model
// fails at start-up with a clear error instead of steering the robot with the wrong inputs.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "activeslam/policy/actions.hpp"
#include "activeslam/policy/observation.hpp"
#include "activeslam/sensors/sensor_kind.hpp"

namespace activeslam::policy {

struct ModelCard {
  std::string name;                ///< e.g. d3qn_goal
  std::string algo;                ///< dqn | ddqn | d3qn
  RewardKind reward = RewardKind::kGoal;
  std::string onnx_path;           ///< resolved against the card's folder
  std::uint64_t onnx_fnv1a64 = 0;  ///< of the ONNX file's bytes
  int observation_size = 0;
  ObservationParams observation;
  /// What the scan in the observation comes from: "lidar", or "camera" (the pseudo-scan of
  /// a depth image over the camera's field of view: sensors::pseudo_scan).
  sensors::SensorKind sensor = sensors::SensorKind::kLidar;
  /// The action table, index = network output: one of this build's sets (actions_of), to
  /// within kActionTolerance.
  std::vector<Action> actions;
  ActionSet action_set = ActionSet::kPaper;  ///< which one
  /// The twist of network output `index`. Throws std::out_of_range outside the table.
  const Action& action(int index) const { return policy::action(action_set, index); }
  std::string card_path;
};

/// How close a card's action table must be to a set's, entry by entry (m/s, rad/s).
constexpr double kActionTolerance = 1e-9;

/// Reads a card strictly (unknown keys rejected by name). Throws ConfigError naming the file,
/// field and value.
ModelCard load_model_card(const std::string& card_path);
/// The same from the card's text; card_path names it in errors and places the network.
ModelCard parse_model_card(const std::string& text, const std::string& card_path);

/// "models/d3qn_goal.onnx", "models/d3qn_goal.yaml" or "models/d3qn_goal" -> the card's path.
std::string card_path_for(const std::string& model_path);

/// The index of the largest Q-value (the first of equal ones).
/// Throws std::invalid_argument for no Q-values.
int greedy_action(const std::vector<float>& q);

class QPolicy {
 public:
  /// Loads the card and its network. Throws ConfigError on a missing, corrupt or mismatched
  /// model: a missing file, an unreadable ONNX file, a hash that differs from the card's, an
  /// input size or output count that differs from the card's, an action table that is none
  /// of this build's sets.
  explicit QPolicy(const std::string& model_path);
  ~QPolicy();
  QPolicy(QPolicy&&) noexcept;
  QPolicy& operator=(QPolicy&&) noexcept;

  const ModelCard& card() const;

  /// Q-values of one observation, one per entry of the card's action table. Throws
  /// std::invalid_argument on a wrong size or a non-finite entry (the builder never makes
  /// one; a bug upstream must not steer).
  std::vector<float> q_values(const std::vector<float>& observation);
  /// The greedy action.
  int act(const std::vector<float>& observation);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The parity check of an export: the network's Q-values on the reference inputs written
/// beside it (NAME.reference.csv: observation then PyTorch's Q-values, one row each).
struct ReferenceCheck {
  int rows = 0;
  double max_abs_error = 0.0;
};
/// Throws ConfigError on a missing or malformed reference file.
ReferenceCheck check_reference(QPolicy& policy, const std::string& reference_csv);
/// models/NAME.reference.csv for the card models/NAME.yaml.
std::string reference_path_for(const ModelCard& card);

}  // namespace activeslam::policy
