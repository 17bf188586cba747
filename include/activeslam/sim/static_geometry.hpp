#pragma once
// The static part of a world (room walls, extra walls, cylinders, boxes, polygons) as
// geometry to query: for evaluating maps against the truth.

#include <memory>

#include "activeslam/sim/world_spec.hpp"

namespace activeslam::sim {

class StaticGeometry {
 public:
  explicit StaticGeometry(const WorldSpec& world);
  ~StaticGeometry();
  /// Distance from p to the nearest static surface; 0 inside an obstacle or a wall.
  double distance_m(const Vec2& p) const;
  /// Closest static hit along a ray (people ignored), +inf for none within max_range_m.
  double cast_ray(const Vec2& origin, double dir_x, double dir_y, double max_range_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace activeslam::sim
