#pragma once
// Autonomous exploration without a goal: where to go next on the SLAM map so far.
// Frontiers (free cells beside unknown ones, grouped into 8-connected components) are
// reached over the known-free cells by one Dijkstra from the robot; each reachable
// frontier offers a viewpoint, and the strategy picks one:
//   nearest      explore_lite's behaviour with its gain term off: the closest frontier;
//   information  the largest utility
//                  U = gain_weight * gain_m2 - travel_weight * travel_m
//                      - uncertainty_weight * u * novelty,
//                where gain_m2 is the unknown area the lidar would see from the viewpoint,
//                travel_m the path to it, u the pose uncertainty (PoseUncertainty::level)
//                and novelty the unknown fraction around the viewpoint. While u is above
//                loop_threshold, places the robot passed long ago (well mapped, novelty
//                near 0) are candidates too: going back there closes a loop, which is what
//                shrinks a particle filter's spread.
// The explorer outputs a goal pose; the planner stack (classical or hybrid) drives to it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "activeslam/common/enum_names.hpp"
#include "activeslam/common/pose2.hpp"
#include "activeslam/slam/occupancy_grid.hpp"

namespace activeslam::nav {

enum class ExploreStrategy { kNearest, kInformation };
inline constexpr common::EnumNames<ExploreStrategy, 2> kExploreStrategyNames{
    {{ExploreStrategy::kNearest, "nearest"}, {ExploreStrategy::kInformation, "information"}}};
inline const char* to_string(ExploreStrategy s) { return common::enum_name(kExploreStrategyNames, s); }

struct ExplorerParams {
  ExploreStrategy strategy = ExploreStrategy::kInformation;
  int occupied_threshold = 65;    ///< %: at least this is an obstacle
  int free_threshold = 65;        ///< %: below this (and known) is free; the cells at a shadow's
                                  ///< edge are seen little and sit between 35 and 65
  int min_frontier_cells = 6;     ///< smaller components (under 0.3 m of edge at 5 cm) are noise
  double robot_radius_m = 0.177;  ///< cells nearer an obstacle than this plus keep_off_m are
  double keep_off_m = 0.1;        ///< not entered (so no viewpoint is either)...
  double costly_m = 0.15;         ///< ...and this much farther out cost three times their length
  double sensor_range_m = 3.5;    ///< gain counts unknown cells within this of the viewpoint
  int gain_rays = 480;            ///< rays from the viewpoint: 2 pi 3.5 m / 5 cm reach every cell
  double gain_weight_per_m2 = 1.0;   ///< utility per m^2 of unknown area in view
  double travel_weight_per_m = 0.5;  ///< utility lost per metre of travel
  double uncertainty_weight = 4.0;   ///< utility lost per unit of u at novelty 1
  /// u = position_std_m / pose_std_ref_m + ess_weight * (1 - ess_fraction).
  double pose_std_ref_m = 0.05;
  double ess_weight = 1.0;
  double loop_threshold = 1.0;     ///< u above this: loop-closure candidates are offered
  double loop_min_path_m = 6.0;    ///< a place is a loop closure when passed this much path ago
  double loop_gain_per_u = 3.0;    ///< utility of a loop closure per unit of u above threshold
  double history_spacing_m = 0.5;  ///< visited places are remembered this far apart
  /// information: the viewpoint being driven to is kept while no other candidate's utility
  /// beats it by more than keep_margin (0: the best each time); a candidate within
  /// keep_radius_m of it is the same frontier, its edge receding as the robot comes.
  double keep_margin = 1.0;
  double keep_radius_m = 1.0;
};

/// ExplorerParams from a YAML map (docs/explore.yaml lists every key) layered over `base`;
/// the strategy comes from --explore-strategy, robot_radius_m and sensor_range_m from the
/// world. Unknown keys and bad values are ConfigError naming the source and field.
ExplorerParams parse_explorer_params(const std::string& yaml_text, const std::string& source,
                                     const ExplorerParams& base = {});
ExplorerParams load_explorer_params(const std::string& path, const ExplorerParams& base = {});

/// The pose estimate's uncertainty, as the particle filter reports it.
struct PoseUncertainty {
  double position_std_m = 0.0;  ///< sqrt of the trace of the x-y covariance, m
  double ess_fraction = 1.0;    ///< effective sample size / particles (1: no filter)
  double level(const ExplorerParams& p) const;
};

struct Frontier {
  int cells = 0;         ///< size of the component
  Vec2 centroid_M;
  Vec2 viewpoint_M;      ///< its cell the robot reaches first (the one nearest by travel)
  double travel_m = 0.0; ///< along free cells; infinity when unreachable
  bool reachable = false;
};

/// Frontier components of `grid` with the travel from `start_M` (inflated known-free cells,
/// 8-connected). Reachable ones first, nearest first.
std::vector<Frontier> find_frontiers(const slam::OccupancyGrid& grid, const Vec2& start_M,
                                     const ExplorerParams& p = {});

/// Unknown area (m^2) in view of `from_M` within sensor_range_m (rays stop at obstacles),
/// and the unknown fraction of the cells in view (novelty).
struct ViewGain {
  double unknown_m2 = 0.0;
  double novelty = 0.0;
};
ViewGain view_gain(const slam::OccupancyGrid& grid, const Vec2& from_M, const ExplorerParams& p = {});

struct Candidate {
  Vec2 viewpoint_M;
  double gain_m2 = 0.0;
  double travel_m = 0.0;
  double novelty = 0.0;
  bool loop_closure = false;  ///< a visited place, not a frontier
  double utility = 0.0;
};

/// The information strategy's utility of a candidate (the formula in this file's header).
double utility(const Candidate& c, const PoseUncertainty& u, const ExplorerParams& p);

/// Candidates scored and sorted best first. `visited_M`: places passed, oldest first, with
/// the path length at each (for loop closures); may be empty.
std::vector<Candidate> rank_candidates(const slam::OccupancyGrid& grid, const Vec2& start_M,
                                       const PoseUncertainty& u,
                                       const std::vector<std::pair<Vec2, double>>& visited_M,
                                       double path_so_far_m, const ExplorerParams& p = {});

/// The stateful part: remembers where the robot has been and picks the next goal.
class Explorer {
 public:
  explicit Explorer(const ExplorerParams& p = {}) : p_(p) {}
  /// Call every step with the pose estimate; cheap.
  void observe(const Vec2& p_M);
  /// The next viewpoint on `grid` from `p_M`, or nothing when no reachable frontier is left;
  /// none within avoid_radius_m of a point of `avoid` (viewpoints given up on). `current`:
  /// the viewpoint being driven to (kept as keep_margin says).
  std::optional<Candidate> choose(const slam::OccupancyGrid& grid, const Vec2& p_M,
                                  const PoseUncertainty& u, const std::vector<Vec2>& avoid = {},
                                  double avoid_radius_m = 0.5,
                                  const std::optional<Vec2>& current = std::nullopt) const;
  double path_m() const { return path_m_; }
  const ExplorerParams& params() const { return p_; }
  void reset() {
    visited_.clear();
    path_m_ = 0.0;
    last_.reset();
  }

 private:
  ExplorerParams p_;
  std::vector<std::pair<Vec2, double>> visited_;
  std::optional<Vec2> last_;
  double path_m_ = 0.0;
};

}  // namespace activeslam::nav
