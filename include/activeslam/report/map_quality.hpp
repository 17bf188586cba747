#pragma once
// A built map against the world it was built in (evaluation only: it reads the truth).

#include <vector>

#include "activeslam/common/pose2.hpp"
#include "activeslam/sim/world_spec.hpp"
#include "activeslam/slam/occupancy_grid.hpp"

namespace activeslam::report {

struct MapQuality {
  double precision = 0.0;  ///< occupied map cells within one cell of a true surface or inside
  double recall = 0.0;     ///< true surface cells the lidar hit that have an occupied map cell
                           ///< within one cell
  double coverage = 0.0;   ///< room cells the map knows (free or occupied)
  int occupied_cells = 0;
  int seen_surface_cells = 0;
};

/// `X_WR_true`: the robot's true poses; the surface the lidar saw is found by casting the
/// lidar's beams from them against the static geometry (people are not part of the map).
MapQuality evaluate_map(const slam::OccupancyGrid& map, const sim::WorldSpec& world,
                        const std::vector<Pose2>& X_WR_true, int beams = 360);

/// The free area an explorer can map: cells (at resolution_m over the room) whose centre is
/// off every static obstacle and within the robot's reach: swept by its disc while its centre
/// keeps robot.radius_m clear, connected to the start. People are not obstacles here.
struct ReachableArea {
  double resolution_m = 0.05;
  int width = 0, height = 0;     ///< cells; cell (0, 0) has its corner at the room's origin
  std::vector<char> cells;       ///< 1: reachable free
  int count = 0;
  double area_m2() const { return count * resolution_m * resolution_m; }
};
ReachableArea reachable_free_area(const sim::WorldSpec& world, double resolution_m = 0.05);

/// The fraction of `area` the map knows (free or occupied at the cell holding its centre).
double coverage_of(const slam::OccupancyGrid& map, const ReachableArea& area);

/// Occupied: at least map_server's occupied_thresh (0.65).
constexpr int kOccupiedValue = 65;

}  // namespace activeslam::report
