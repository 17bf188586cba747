#pragma once
// What a planner is to the navigation stack: each control step it gets the scan, the pose
// estimate and the goal (what a real robot has; never ground truth) and decides a velocity.
// The modes of activeslam_run are implementations of this interface.

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "activeslam/common/enum_names.hpp"
#include "activeslam/common/pose2.hpp"
#include "activeslam/nav/dwa.hpp"
#include "activeslam/nav/explorer.hpp"
#include "activeslam/nav/goal_seeker.hpp"
#include "activeslam/nav/grid_path.hpp"
#include "activeslam/nav/obstacle_tracker.hpp"
#include "activeslam/policy/observation.hpp"
#include "activeslam/policy/q_policy.hpp"
#include "activeslam/sensors/lidar.hpp"
#include "activeslam/sensors/sensor_kind.hpp"

namespace activeslam::nav {

struct PlanInput {
  const sensors::LaserScan& scan;  ///< laser frame
  Pose2 X_RL;                      ///< the lidar's mount in base_link
  Pose2 X_MR;                      ///< the robot's pose estimate in the map frame
  Vec2 goal_M;                     ///< the goal in the map frame
  const slam::OccupancyGrid* map = nullptr;  ///< the latest SLAM map, if any
  const Pose2* X_OR = nullptr;     ///< odometry at the scan's time, if any (smooth, drifts)
  /// Camera mode: the pseudo-scan of the predicted depth (camera frame) and the camera's mount
  /// in base_link. A network trained on the camera (card observation.sensor) steers on it.
  const sensors::LaserScan* camera_scan = nullptr;
  Pose2 X_RC{};
  /// The estimate's uncertainty (explore mode weighs it; the goal modes ignore it).
  PoseUncertainty uncertainty{};
};

struct Decision {
  Twist twist;
  /// The discrete action: an index into the deciding network's card's table (d3qn,
  /// hybrid/avoid) or into policy::kActions (hybrid/path); -1 for a continuous command.
  int action = -1;
  std::string mode;           ///< what decided: "goal_seeker", "d3qn", ...
  std::vector<float> q_values;  ///< the network's, when one decided
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual Decision decide(const PlanInput& in) = 0;
  /// A new goal or episode: forget what was committed to (stacked frames, directions).
  virtual void reset() = 0;
  /// The goal moved (explore mode's next viewpoint): drop what was planned for the old one.
  /// Planners that track people keep their tracks, which a reset() would lose.
  virtual void goal_changed() { reset(); }
  /// Explore mode: true once nothing is left to explore (and, when asked, it is home).
  virtual bool finished() const { return false; }
  /// Network forward times so far, µs (empty for planners without a network).
  const std::vector<double>& forward_us() const { return forward_us_; }

 protected:
  std::vector<double> forward_us_;
};

/// The reactive goal seeker (nav::GoalSeeker).
class GoalSeekerPlanner : public Planner {
 public:
  explicit GoalSeekerPlanner(const GoalSeekerParams& p = {}) : seeker_(p) {}
  Decision decide(const PlanInput& in) override;
  void reset() override { seeker_.reset(); }

 private:
  GoalSeeker seeker_;
};

/// The goal-directed D3QN end to end: the observation the network was trained on (built by
/// policy::ObservationBuilder with the card's settings, here on the pose estimate) and the
/// greedy action, on the lidar or (a camera-trained card) the camera's pseudo-scan. Throws
/// ConfigError for a bad model or one not trained on the goal reward.
class D3qnPlanner : public Planner {
 public:
  explicit D3qnPlanner(const std::string& model_path);
  Decision decide(const PlanInput& in) override;
  void reset() override { builder_.reset(); }
  const policy::ModelCard& card() const { return policy_.card(); }

 private:
  policy::QPolicy policy_;
  policy::ObservationBuilder builder_;
};

/// Nav2's default stack in spirit: A* on the SLAM map (unknown = free, inflated), re-planned
/// every second and when the current scan blocks the path, followed by DWA on the scan.
/// Before the first map it heads straight for the goal.
/// A* on the SLAM map and DWA along it. The DWA checks its arcs against the scan's returns
/// that stay put and against where the tracked moving obstacles will be at each moment, and
/// may stop or turn in place (DwaParams::allow_stop) to let a person pass.
struct ClassicalParams {
  GridPathParams grid;
  DwaParams dwa = [] {
    DwaParams d;
    d.allow_stop = true;
    d.wait_for_movers = true;
    d.escape_max_speed_mps = 0.7;  // the Kobuki's top speed
    d.escape_max_yaw_rate_radps = 1.5;
    d.escape_reverse_speed_mps = 0.7;
    return d;
  }();
  bool track_moving = true;        ///< false: every return is treated as standing still
  /// Waiting (DwaParams::wait_for_movers) lets a person cross the robot's way. A person
  /// walking at the robot (it lies ahead of them, within GridPathParams::mover_band_m of the
  /// line they walk) is not waited for: they would walk into it. The best arc drives instead,
  /// along the path the A* plans out of their way.
  bool wait_in_walkers_way = false;
  /// A person can stop or turn round: for this long into each rollout a moving track's
  /// returns are also checked where they are now, beside where its velocity carries them.
  double moving_hold_s = 1.0;
  /// Velocities over 0.7 s: a person who turns round at the end of a corridor reads
  /// as walking back within two scans, where a one-second window reads them as walking away,
  /// or standing, for four, while they walk into the robot. People are followed up to 8 m
  /// off: one walking down a corridor at the robot is seen while another way is still open.
  ObstacleTrackerParams tracker = [] {
    ObstacleTrackerParams t;
    t.min_span_s = 0.2;
    t.window_s = 0.7;
    t.range_max_m = 8.0;
    t.segment_gap_beams = 2.0;
    return t;
  }();
  /// A progress check and a back-up, as Nav2's recoveries: with no moving track about, a robot
  /// whose position has stayed within stuck_progress_m for stuck_window_s (lined up a little
  /// off a narrow gap's centre, where no forward arc clears the jambs and turning in place faces
  /// the target best) backs straight up at backup_speed_mps for backup_s, as far as the scan
  /// behind leaves room, and plans afresh. stuck_window_s 0: off.
  double stuck_window_s = 5.0;
  double stuck_progress_m = 0.05;
  double backup_speed_mps = 0.1;
  double backup_s = 1.5;
};

class ClassicalPlanner : public Planner {
 public:
  explicit ClassicalPlanner(const ClassicalParams& p = {}) : p_(p), tracker_(p.tracker) {}
  Decision decide(const PlanInput& in) override;
  void reset() override {
    path_.clear();
    since_plan_ = 1 << 20;
    tracker_.reset();
    recent_.clear();
    backup_until_utime_ = 0;
  }
  void goal_changed() override {
    path_.clear();
    since_plan_ = 1 << 20;
  }
  const std::vector<Vec2>& path() const { return path_; }

 private:
  ClassicalParams p_;
  ObstacleTracker tracker_;
  std::vector<Vec2> path_;
  int since_plan_ = 1 << 20;
  std::deque<std::pair<int64_t, Vec2>> recent_;  ///< (utime, position) over stuck_window_s
  int64_t backup_until_utime_ = 0;
};

struct HybridParams {
  double avoid_distance_m = 0.6;   ///< an obstacle this close ahead hands over to the D3QN
  double avoid_half_angle_rad = 1.2;  ///< "ahead": within this of the heading
  double clear_distance_m = 0.9;   ///< the D3QN hands back once nothing is this close ahead
  double lookahead_m = 0.8;        ///< pure pursuit along the path
  int replan_steps = 5;            ///< re-plan at least this often (1 s at 0.2 s)
  /// On the path, each of the paper's actions is held this long in a rollout against the
  /// scan's static returns and against where tracked moving obstacles will be at each
  /// moment; the one nearest pure pursuit's command that keeps robot_radius_m +
  /// safety_margin_m clear drives, or, if none does, the one that stays farthest (0: no
  /// check). A person walking across the path is then passed behind, not met.
  double check_horizon_s = 2.4;
  double robot_radius_m = 0.177;
  double safety_margin_m = 0.2;
  ObstacleTrackerParams tracker;
};

/// The paper's flow (its Fig. 5): toward the goal along an A* path on the SLAM map while
/// nothing is near, using the paper's discrete actions; when an obstacle comes within
/// avoid_distance_m ahead, the paper-reward D3QN avoids it; when clear, back to the path.
/// Re-plans when the current scan blocks the path (a moving obstacle); follows it with the
/// action whose rollout keeps clear of the scan and of where tracked people will be.
class HybridPlanner : public Planner {
 public:
  HybridPlanner(const std::string& avoid_model, const HybridParams& p = {},
                const GridPathParams& grid = {});
  Decision decide(const PlanInput& in) override;
  void reset() override;
  void goal_changed() override {
    path_.clear();
    since_plan_ = 1 << 20;
  }

 private:
  HybridParams p_;
  GridPathParams grid_;
  policy::QPolicy avoid_;
  /// The paper's action nearest pure pursuit's (v, w) that the rollout finds clear.
  int safe_action(const Pose2& X_MR, const std::vector<Vec2>& pts_R, double v, double w) const;

  policy::ObservationBuilder builder_;
  ObstacleTracker tracker_;
  std::vector<Vec2> path_;
  int since_plan_ = 1 << 20;
  bool avoiding_ = false;
};

/// The hybrid mode's avoidance network: the paper-reward D3QN its rollout check was tuned
/// with (with d3qn_paper instead, the hybrid reaches 94% in the dynamic world).
constexpr const char* kHybridDefaultModel = "d3qn_avoid";

enum class PlannerMode {
  kD3qn,        ///< the goal-directed D3QN end to end
  kHybrid,      ///< A* on the SLAM map, the paper-reward D3QN near obstacles
  kClassical,   ///< A* on the inflated map + DWA
  kGoalSeeker,  ///< the reactive goal seeker
  kExplore,     ///< no goal: frontier viewpoints (nav::Explorer) driven to by ExploreParams::drive
};

inline constexpr common::EnumNames<PlannerMode, 5> kPlannerModeNames{{{PlannerMode::kD3qn, "d3qn"},
                                                                      {PlannerMode::kHybrid, "hybrid"},
                                                                      {PlannerMode::kClassical, "classical"},
                                                                      {PlannerMode::kGoalSeeker, "goal_seeker"},
                                                                      {PlannerMode::kExplore, "explore"}}};
inline const char* to_string(PlannerMode m) { return common::enum_name(kPlannerModeNames, m); }
/// What activeslam_run, activeslam_eval and activeslam_robot drive with when no mode is
/// chosen: the mode best on the benchmark suite (docs/results.md), the one that never hit a
/// static obstacle there.
inline constexpr PlannerMode kDefaultPlannerMode = PlannerMode::kClassical;
/// Throws std::invalid_argument for an unknown name.
inline PlannerMode parse_planner_mode(const std::string& s) {
  return common::parse_enum(kPlannerModeNames, s, "planner mode");
}

/// Whether a mode drives to the world's goal (all but explore).
inline bool needs_goal(PlannerMode m) { return m != PlannerMode::kExplore; }

struct ExploreParams {
  ExplorerParams explorer;
  /// The stack that reaches each viewpoint: classical (A* + DWA, which hit no static obstacle
  /// in explore mode's evaluation, docs/exploration.md) or hybrid (A* with the learned
  /// avoider near obstacles and people).
  PlannerMode drive = PlannerMode::kClassical;
  int choose_steps = 10;        ///< re-choose the viewpoint at least this often (2 s at 0.2 s)
  double reached_m = 0.35;      ///< a viewpoint this close is reached: choose the next
  /// A viewpoint reached, or not this much nearer after stuck_steps, is given up (no later
  /// choice lands within blacklist_radius_m of it).
  double progress_m = 0.3;
  int stuck_steps = 60;
  double blacklist_radius_m = 0.5;
  /// Steps in a row that found no reachable frontier before it is done: 3 s at 0.2 s, three
  /// map updates at 1 Hz (a map may close a frontier the next one opens again).
  int empty_steps_to_finish = 15;
  bool return_home = false;     ///< when done, drive back to where it started
  double spin_radps = 0.6;      ///< before the first map, and while waiting for one
};

/// The network a mode runs when none is named: d3qn_goal (d3qn), d3qn_camera (d3qn on the
/// camera), kHybridDefaultModel (hybrid); "" for the modes without one.
std::string default_model(PlannerMode mode, sensors::SensorKind sensor);

struct PlannerParams {
  PlannerMode mode = PlannerMode::kGoalSeeker;
  /// The robot's footprint, a disc: make_planner gives it to every planner (the DWA's arcs,
  /// A*'s lethal band, the hybrid's rollout check, the goal seeker, the explorer's viewpoints),
  /// over their own robot_radius_m. Their defaults are the Turtlebot2's; each distance that is
  /// the radius plus a margin keeps its margin.
  double robot_radius_m = 0.177;
  /// The robot's limits, |v| and |omega|: the classical DWA samples its arcs, and its escape
  /// steps aside from a person, no faster (below its own 0.4 m/s, 1 rad/s cruising and 0.7 m/s,
  /// 1.5 rad/s escape), nor the goal seeker (0.4 m/s, 1.2 rad/s), so that what they predict is
  /// what the robot can drive. The hybrid's and d3qn's action tables are the networks' own; the
  /// safety filter clamps them on the robot.
  double max_speed_mps = 0.7;
  double max_yaw_rate_radps = 3.14;
  /// kCamera: the d3qn mode on a camera-trained network (default d3qn_camera), fed the
  /// pseudo-scan of the predicted depth (SLAM keeps the lidar).
  sensors::SensorKind sensor = sensors::SensorKind::kLidar;
  std::string model;          ///< the network; empty: default_model(mode, sensor)
  GoalSeekerParams seeker;
  HybridParams hybrid;
  ExploreParams explore;      ///< explore mode
};

/// Explore mode: each step re-reads the SLAM map, picks the next viewpoint with nav::Explorer
/// and lets the drive planner take the robot there; finished() once no reachable frontier is
/// left (and, with return_home, once back at the start).
class ExplorePlanner : public Planner {
 public:
  ExplorePlanner(const ExploreParams& p, std::unique_ptr<Planner> drive);
  Decision decide(const PlanInput& in) override;
  void reset() override;
  bool finished() const override { return finished_; }
  /// The viewpoint it is driving to, if any.
  const std::optional<Candidate>& target() const { return target_; }
  /// Viewpoints chosen so far (loop closures among them).
  int choices() const { return choices_; }
  int loop_closures() const { return loop_closures_; }

 private:
  void choose(const PlanInput& in, const Vec2& here);
  ExploreParams p_;
  std::unique_ptr<Planner> drive_;
  Explorer explorer_;
  std::optional<Candidate> target_;
  std::optional<Vec2> home_;
  std::vector<Vec2> blacklist_;
  int since_choice_ = 1 << 20;
  int since_progress_ = 0;
  double best_distance_m_ = 0.0;
  int empty_steps_ = 0;
  int choices_ = 0, loop_closures_ = 0;
  bool going_home_ = false, finished_ = false;
};

/// Throws std::invalid_argument for a sensor the mode cannot use, ConfigError for a bad model.
std::unique_ptr<Planner> make_planner(const PlannerParams& p);

}  // namespace activeslam::nav
