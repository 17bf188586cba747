#pragma once
// Worlds for tests that carry the robot somewhere its map has never been.

#include "activeslam/sim/world_spec.hpp"

namespace activeslam::test {

/// `base` with its room made an empty 12 x 2 m corridor, the robot in its middle.
inline sim::WorldSpec corridor_like(const sim::WorldSpec& base) {
  sim::WorldSpec c = base;
  c.room = {12.0, 2.0, 0.1};
  c.obstacles.clear();
  c.robot.start = {6.0, 1.0, 0.3};
  c.goal.position = {11.0, 1.0};
  return c;
}

}  // namespace activeslam::test
