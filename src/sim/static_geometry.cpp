#include "activeslam/sim/static_geometry.hpp"

#include <algorithm>
#include <limits>

#include "activeslam/sim/simulator.hpp"
#include "shapes.hpp"

namespace activeslam::sim {

struct StaticGeometry::Impl {
  std::vector<detail::StaticShape> shapes;
  std::unique_ptr<Simulator> sim;  // a copy without people, for its raycasts
};

StaticGeometry::StaticGeometry(const WorldSpec& world) : impl_(std::make_unique<Impl>()) {
  WorldSpec w = world;
  w.obstacles.erase(std::remove_if(w.obstacles.begin(), w.obstacles.end(),
                                   [](const ObstacleSpec& o) { return o.type == ObstacleType::kPerson; }),
                    w.obstacles.end());
  impl_->shapes = detail::static_shapes(w);
  impl_->sim = std::make_unique<Simulator>(w, 0);
}

StaticGeometry::~StaticGeometry() = default;

double StaticGeometry::distance_m(const Vec2& p) const {
  b2Transform id;
  id.SetIdentity();
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : impl_->shapes) best = std::min(best, detail::disc_distance(p, 0.0, s.shape(), id));
  return best;
}

double StaticGeometry::cast_ray(const Vec2& origin, double dir_x, double dir_y,
                                double max_range_m) const {
  return impl_->sim->cast_ray(origin, dir_x, dir_y, max_range_m);
}

}  // namespace activeslam::sim
