#pragma once
// A* on an occupancy grid, as a global planner: unknown cells count as free (the robot is
// exploring), cells near occupied ones cost more (so that paths keep off walls), and cells
// within the robot's radius of an obstacle are lethal but still passable at a high price,
// so that a robot that starts close to an obstacle can always plan its way out.

#include <optional>
#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/slam/occupancy_grid.hpp"

namespace activeslam::nav {

struct GridPathParams {
  int occupied_threshold = 65;    ///< cells with p(occupied) >= this % are obstacles
  double lethal_m = 0.22;         ///< robot radius plus a little: almost impassable
  double inflation_m = 0.55;      ///< cost falls from lethal to 0 over this distance
  double lethal_cost = 200.0;     ///< per metre, on top of the distance
  double inflation_cost = 4.0;    ///< per metre at the lethal edge, falling linearly to 0
  /// People walking at the robot: each mover's straight walk over mover_horizon_s (stopped by
  /// the first obstacle) sweeps a band mover_band_m either side. A step into the band against
  /// the walker's heading (more than 120 degrees from it), taken when the walker is less than
  /// mover_margin_s from getting there or already past (the robot's time is its path so far
  /// at mover_robot_speed_mps), costs mover_cost per metre more: a corridor a person walks
  /// down toward the robot is left for another way round, where one crossing it, or walked
  /// the same way, or reached well ahead of the person, is not (0 s: off).
  double mover_horizon_s = 10.0;
  double mover_band_m = 0.8;       ///< a person's radius plus what the DWA keeps from one
  double mover_cost = 50.0;        ///< per metre, on top of the distance
  double mover_robot_speed_mps = 0.3;
  double mover_margin_s = 3.0;
  /// The walk is swept along headings up to this either side of the measured one, in
  /// mover_heading_steps steps each side (0: the measured heading only): a heading measured
  /// over a second of noisy returns is off by tens of degrees, and a straight walk along it
  /// runs into a corridor's wall where the person walks on down the corridor.
  double mover_heading_spread_rad = 0.35;
  int mover_heading_steps = 2;
  /// Given the path being driven, a replan keeps it (on from its point nearest the start)
  /// unless the new path costs this much less (in metres of free travel; 0: always the new
  /// one): two ways round that cost about the same, each in turn a little less as a walker's
  /// measured velocity wavers, would have the robot turn back and forth between them.
  double keep_path_cost = 3.0;
};

/// A walking person as the tracker sees it, map frame.
struct MoverPrediction {
  Vec2 position_M;
  Vec2 velocity_M_mps;
};

/// Extra points to treat as obstacles (e.g. the current scan, for people the map lacks).
/// Returns waypoints from start to goal in the map frame (cell centres, then the goal), or
/// nothing when no path exists. Start and goal outside the grid are taken in by growing it
/// with unknown cells (1 m beyond them). `current_path`: the path being driven
/// (GridPathParams::keep_path_cost), costed to its own end: a caller whose goal has moved on
/// passes none (ClassicalPlanner::goal_changed).
std::optional<std::vector<Vec2>> plan_grid_path(const slam::OccupancyGrid& grid, const Vec2& start,
                                                const Vec2& goal, const GridPathParams& params = {},
                                                const std::vector<Vec2>& extra_obstacles = {},
                                                const std::vector<MoverPrediction>& movers = {},
                                                const std::vector<Vec2>& current_path = {});

/// The point `lookahead_m` along `path` past its point closest to `p`.
Vec2 lookahead_point(const std::vector<Vec2>& path, const Vec2& p, double lookahead_m);

/// lookahead_point, brought nearer along the path (in steps of 0.1 m, to min_lookahead_m at
/// most) so that the straight line from `p` to it passes no nearer than clearance_m to any of
/// `obstacles`: a target past a door's jamb, seen across the jamb, draws a local planner into
/// the jamb, where standing still faces the target best.
Vec2 visible_lookahead_point(const std::vector<Vec2>& path, const Vec2& p, double lookahead_m,
                             const std::vector<Vec2>& obstacles, double clearance_m, double min_lookahead_m);

}  // namespace activeslam::nav
