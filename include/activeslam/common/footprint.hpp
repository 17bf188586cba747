#pragma once

namespace activeslam {

/// The largest robot radius (m) a world or robot.yaml may give: the planners' search windows
/// and grids are sized for a mobile base. The readers refuse a larger radius naming the file
/// and field; make_planner refuses it from code.
constexpr double kMaxRobotRadius_m = 2.0;

}  // namespace activeslam
