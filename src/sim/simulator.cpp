#include "activeslam/sim/simulator.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "activeslam/common/rng.hpp"
#include "activeslam/sim/social_force.hpp"
#include "activeslam/sim/world_validate.hpp"
#include "shapes.hpp"

namespace activeslam::sim {

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::kRunning: return "running";
    case Outcome::kGoal: return "goal";
    case Outcome::kCollision: return "collision";
    case Outcome::kTimeout: return "timeout";
  }
  return "?";
}

namespace {

constexpr uintptr_t kRobotTag = 1;
constexpr int32 kVelocityIterations = 8;
constexpr int32 kPositionIterations = 3;

// Closest hit: returning the fraction clips the ray there, so later callbacks are nearer.
class ClosestHit : public b2RayCastCallback {
 public:
  float fraction = 1.0f;
  bool hit = false;
  float ReportFixture(b2Fixture* f, const b2Vec2&, const b2Vec2&, float fr) override {
    if (f->GetUserData().pointer == kRobotTag) return -1.0f;  // own body: ignore
    hit = true;
    fraction = fr;
    return fr;
  }
};

// Every hit, for the camera; a wall clips the ray, since nothing behind it is ever seen.
class AllHits : public b2RayCastCallback {
 public:
  AllHits(const std::vector<sensors::SurfaceKind>& kinds, const b2Vec2& p1, const b2Vec2& p2,
          std::vector<sensors::SurfaceHit>& hits)
      : kinds_(kinds), length_(static_cast<double>((p2 - p1).Length())), hits_(hits) {}
  float ReportFixture(b2Fixture* f, const b2Vec2& point, const b2Vec2& normal, float fr) override {
    const uintptr_t tag = f->GetUserData().pointer;
    if (tag == kRobotTag) return -1.0f;
    sensors::SurfaceHit h;
    h.distance_m = fr * length_;
    h.surface_id = static_cast<int>(tag - 2);
    h.kind = kinds_.at(tag - 2);
    h.point_W = {point.x, point.y};
    h.normal_W = {normal.x, normal.y};
    hits_.push_back(h);
    return h.kind == sensors::SurfaceKind::kWall ? fr : 1.0f;
  }

 private:
  const std::vector<sensors::SurfaceKind>& kinds_;
  double length_;
  std::vector<sensors::SurfaceHit>& hits_;
};

sensors::SurfaceKind surface_kind(const WorldSpec& w, int obstacle_index) {
  if (obstacle_index < 0) return sensors::SurfaceKind::kWall;
  switch (w.obstacles.at(static_cast<size_t>(obstacle_index)).type) {
    case ObstacleType::kCylinder: return sensors::SurfaceKind::kCylinder;
    case ObstacleType::kBox: return sensors::SurfaceKind::kBox;
    case ObstacleType::kPolygon: return sensors::SurfaceKind::kPolygon;
    case ObstacleType::kPerson: return sensors::SurfaceKind::kPerson;
  }
  return sensors::SurfaceKind::kWall;
}

double step_toward(double current, double target, double max_delta) {
  if (max_delta <= 0.0) return target;
  return current + std::clamp(target - current, -max_delta, max_delta);
}

}  // namespace

struct Simulator::Impl : sensors::RayCaster {
  WorldSpec world;
  std::vector<detail::StaticShape> shapes;
  sensors::Lidar lidar;
  sensors::WheelOdometry odometry;
  Rng lidar_rng, odom_rng;

  std::unique_ptr<b2World> b2;
  b2Body* robot = nullptr;
  b2Fixture* robot_fixture = nullptr;
  std::vector<std::pair<int, b2Body*>> people;   // obstacle index, body
  // A social person's walk: its waypoint cycle, the one it heads for, and its velocity in
  // double precision (the body's is float).
  struct Walker {
    std::size_t person = 0;                        // into people
    std::vector<Vec2> cycle;
    std::size_t next = 0;
    Vec2 velocity;
  };
  std::vector<Walker> walkers;
  std::vector<SocialAgent> agents;                 // scratch, reused every physics step
  std::vector<StaticGap> gaps;
  std::vector<Vec2> next_velocities;
  std::vector<std::string> fixture_labels;        // by fixture user data - 2
  std::vector<sensors::SurfaceKind> fixture_kinds;  // the same index

  StepResult result;
  GroundTruth truth;
  sensors::LaserScan scan;
  double v_applied = 0.0, omega_applied = 0.0;
  bool goal_ends_episode = true;

  Impl(const WorldSpec& w)
      : world(w), lidar(w.lidar), odometry(w.odometry) {
    validate_world(world);
    shapes = detail::static_shapes(world);
  }

  Pose2 robot_pose() const {
    const b2Vec2 p = robot->GetPosition();
    return {p.x, p.y, wrap_angle(robot->GetAngle())};
  }

  bool is_social(const ObstacleSpec& o) const { return o.behavior == PersonBehavior::kSocial; }

  void advance_waypoint(Walker& wk, const Vec2& at) const {
    // Bounded by the cycle's length: waypoints may coincide.
    for (std::size_t k = 0; k < wk.cycle.size() && wk.cycle.size() > 1; ++k) {
      if (distance(at, wk.cycle[wk.next]) > world.social.waypoint_tolerance_m) break;
      wk.next = (wk.next + 1) % wk.cycle.size();
    }
  }

  // Sets every social person's velocity for the coming physics step of h seconds, after the
  // robot's and the blind people's velocities for it are set. Every person reacts to the
  // same instant (bodies are set only when all are computed), so their order does not matter.
  void steer_social_people(double h) {
    if (walkers.empty()) return;
    const SocialForceParams& sp = world.social;
    next_velocities.resize(walkers.size());
    for (std::size_t k = 0; k < walkers.size(); ++k) {
      Walker& wk = walkers[k];
      const auto& [index, body] = people[wk.person];
      const ObstacleSpec& o = world.obstacles[index];
      const b2Vec2 bp = body->GetPosition();
      const Vec2 at{bp.x, bp.y};
      advance_waypoint(wk, at);
      agents.clear();
      for (std::size_t j = 0; j < people.size(); ++j) {
        if (j == wk.person) continue;
        const b2Body* other = people[j].second;
        const b2Vec2 q = other->GetPosition();
        const b2Vec2 u = other->GetLinearVelocity();
        agents.push_back({{q.x, q.y}, {u.x, u.y},
                          world.obstacles[people[j].first].radius_m, false});
      }
      const b2Vec2 rp = robot->GetPosition();
      const b2Vec2 rv = robot->GetLinearVelocity();
      agents.push_back({{rp.x, rp.y}, {rv.x, rv.y}, world.robot.radius_m, true});
      static_gaps(at, o.radius_m, wk.cycle[wk.next]);
      const Vec2 a = social_acceleration(sp, {at, wk.velocity, o.radius_m, false}, o.speed_mps,
                                         wk.cycle[wk.next], agents, gaps);
      next_velocities[k] = social_velocity_step(sp, wk.velocity, a, o.speed_mps, h, gaps);
    }
    for (std::size_t k = 0; k < walkers.size(); ++k) {
      walkers[k].velocity = next_velocities[k];
      people[walkers[k].person].second->SetLinearVelocity(
          b2Vec2(static_cast<float>(next_velocities[k].x), static_cast<float>(next_velocities[k].y)));
    }
  }

  void static_gaps(const Vec2& at, double radius_m, const Vec2& waypoint) {
    b2Transform id;
    id.SetIdentity();
    gaps.clear();
    // The straight walk to the waypoint, as a segment: a surface is off the route when the
    // segment stays farther from it than the person's radius and the repulsion's decay length
    // (a waypoint closer to a wall than that is approached as a wall is).
    const bool walking = distance(at, waypoint) > 1e-6;
    b2EdgeShape route;
    if (walking)
      route.SetTwoSided(b2Vec2(static_cast<float>(at.x), static_cast<float>(at.y)),
                        b2Vec2(static_cast<float>(waypoint.x), static_cast<float>(waypoint.y)));
    for (const auto& s : shapes) {
      const detail::DiscGap g = detail::disc_gap(at, radius_m, s.shape(), id);
      const bool off =
          walking && detail::surface_distance(route, id, s.shape(), id) > radius_m + world.social.wall_b_m;
      gaps.push_back({g.distance_m, g.normal, off});
    }
  }

  void build(std::uint64_t seed) {
    lidar_rng = Rng(seed, RngStream::kLidar);
    odom_rng = Rng(seed, RngStream::kOdometry);
    b2 = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
    b2->SetAllowSleeping(false);
    fixture_labels.clear();
    fixture_kinds.clear();
    people.clear();
    walkers.clear();

    b2BodyDef ground_def;
    b2Body* ground = b2->CreateBody(&ground_def);
    for (const auto& s : shapes) {
      b2FixtureDef fd;
      fd.shape = &s.shape();
      fd.userData.pointer = 2 + fixture_labels.size();
      fixture_labels.push_back(s.label);
      fixture_kinds.push_back(surface_kind(world, s.obstacle_index));
      ground->CreateFixture(&fd);
    }

    const auto& rb = world.robot;
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position.Set(static_cast<float>(rb.start.x), static_cast<float>(rb.start.y));
    bd.angle = static_cast<float>(rb.start.yaw);
    bd.allowSleep = false;
    robot = b2->CreateBody(&bd);
    b2CircleShape disc;
    disc.m_radius = static_cast<float>(rb.radius_m);
    b2FixtureDef fd;
    fd.shape = &disc;
    fd.density = static_cast<float>(rb.mass_kg / (kPi * rb.radius_m * rb.radius_m));
    fd.friction = 0.3f;
    fd.userData.pointer = kRobotTag;
    robot_fixture = robot->CreateFixture(&fd);

    for (size_t i = 0; i < world.obstacles.size(); ++i) {
      const auto& o = world.obstacles[i];
      if (o.type != ObstacleType::kPerson) continue;
      b2BodyDef pd;
      pd.type = b2_kinematicBody;
      const Vec2 p0 = person_position_at(o, 0.0);
      pd.position.Set(static_cast<float>(p0.x), static_cast<float>(p0.y));
      pd.allowSleep = false;
      b2Body* body = b2->CreateBody(&pd);
      b2CircleShape c;
      c.m_radius = static_cast<float>(o.radius_m);
      b2FixtureDef pf;
      pf.shape = &c;
      pf.userData.pointer = 2 + fixture_labels.size();
      fixture_labels.push_back("obstacles[" + std::to_string(i) + "] (person)");
      fixture_kinds.push_back(sensors::SurfaceKind::kPerson);
      body->CreateFixture(&pf);
      if (is_social(o)) {
        Walker wk;
        wk.person = people.size();
        wk.cycle = waypoint_cycle(o);
        wk.next = first_waypoint(o);
        advance_waypoint(wk, p0);
        // Under way at its preferred speed, as a blind person is from the first step.
        const Vec2 to{wk.cycle[wk.next].x - p0.x, wk.cycle[wk.next].y - p0.y};
        const double len = std::hypot(to.x, to.y);
        if (len > 0.0) wk.velocity = {o.speed_mps * to.x / len, o.speed_mps * to.y / len};
        walkers.push_back(std::move(wk));
      }
      people.emplace_back(static_cast<int>(i), body);
    }

    result = StepResult{};
    v_applied = omega_applied = 0.0;
    odometry.reset();
    truth.obstacles.clear();
    for (size_t i = 0; i < world.obstacles.size(); ++i) {
      const auto& o = world.obstacles[i];
      ObstaclePose op;
      op.index = static_cast<int>(i);
      op.type = o.type;
      if (o.type == ObstacleType::kPolygon) {
        Vec2 c{};
        for (const auto& p : o.points) c = {c.x + p.x / o.points.size(), c.y + p.y / o.points.size()};
        op.X_WO = {c.x, c.y, 0.0};
      } else {
        op.X_WO = {o.center.x, o.center.y, o.type == ObstacleType::kBox ? o.yaw_rad : 0.0};
      }
      truth.obstacles.push_back(op);
    }
    observe(0);
    lidar.scan_into(truth.X_WR, *this, lidar_rng, 0, scan);
  }

  double cast_ray(const Vec2& origin, double dir_x, double dir_y,
                  double max_range_m) const override {
    ClosestHit cb;
    const b2Vec2 p1(static_cast<float>(origin.x), static_cast<float>(origin.y));
    const b2Vec2 p2(static_cast<float>(origin.x + dir_x * max_range_m),
                    static_cast<float>(origin.y + dir_y * max_range_m));
    b2->RayCast(&cb, p1, p2);
    if (!cb.hit) return std::numeric_limits<double>::infinity();
    return cb.fraction * static_cast<double>((p2 - p1).Length());
  }

  void cast_all(const Vec2& origin, double dir_x, double dir_y, double max_range_m,
                std::vector<sensors::SurfaceHit>& hits) const {
    hits.clear();
    const b2Vec2 p1(static_cast<float>(origin.x), static_cast<float>(origin.y));
    const b2Vec2 p2(static_cast<float>(origin.x + dir_x * max_range_m),
                    static_cast<float>(origin.y + dir_y * max_range_m));
    AllHits cb(fixture_kinds, p1, p2, hits);
    b2->RayCast(&cb, p1, p2);
    std::sort(hits.begin(), hits.end(), [](const auto& a, const auto& b) { return a.distance_m < b.distance_m; });
    // Hits reported before the wall clipped the ray may lie behind it.
    const auto wall = std::find_if(hits.begin(), hits.end(),
                                   [](const auto& h) { return h.kind == sensors::SurfaceKind::kWall; });
    if (wall != hits.end()) hits.erase(wall + 1, hits.end());
  }

  void observe(std::int64_t utime) {
    truth.utime = utime;
    truth.X_WR = robot_pose();
    truth.v_mps = v_applied;
    truth.omega_radps = omega_applied;
    for (const auto& [index, body] : people) {
      const b2Vec2 p = body->GetPosition();
      truth.obstacles[index].X_WO = {p.x, p.y, wrap_angle(std::atan2(body->GetLinearVelocity().y,
                                                                     body->GetLinearVelocity().x))};
    }
  }

  // The first fixture the robot is within kContactMargin_m of, or nullptr. Checked after
  // every physics step: Box2D's own contact callbacks lag one step behind the motion.
  b2Fixture* touching() const {
    struct Query : b2QueryCallback {
      const Impl* self;
      b2Fixture* hit = nullptr;
      bool ReportFixture(b2Fixture* f) override {
        if (f == self->robot_fixture) return true;
        const b2Vec2 c = self->robot->GetPosition();
        if (detail::disc_distance({c.x, c.y}, self->world.robot.radius_m, *f->GetShape(),
                                  f->GetBody()->GetTransform()) < kContactMargin_m) {
          hit = f;
          return false;
        }
        return true;
      }
    } q;
    q.self = this;
    b2AABB box = robot_fixture->GetAABB(0);
    const float m = static_cast<float>(kContactMargin_m) + b2_polygonRadius;
    box.lowerBound -= b2Vec2(m, m);
    box.upperBound += b2Vec2(m, m);
    b2->QueryAABB(&q, box);
    return q.hit;
  }

  // The robot's surface to the nearest surface of body b (+inf for the robot itself).
  double distance_to(const b2Body* b) const {
    const b2Vec2 c = robot->GetPosition();
    double best = std::numeric_limits<double>::infinity();
    for (const b2Fixture* f = b->GetFixtureList(); f; f = f->GetNext())
      if (f != robot_fixture)
        best = std::min(best, detail::disc_distance({c.x, c.y}, world.robot.radius_m,
                                                    *f->GetShape(), b->GetTransform()));
    return best;
  }

  double clearance() const {
    double best = std::numeric_limits<double>::infinity();
    for (const b2Body* b = b2->GetBodyList(); b; b = b->GetNext()) best = std::min(best, distance_to(b));
    return best;
  }

  double person_clearance() const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [index, body] : people) best = std::min(best, distance_to(body));
    return best;
  }

  void step(const VelocityCommand& cmd) {
    if (!std::isfinite(cmd.v_mps) || !std::isfinite(cmd.omega_radps))
      throw std::invalid_argument("velocity command must be finite, got v=" +
                                  std::to_string(cmd.v_mps) +
                                  " omega=" + std::to_string(cmd.omega_radps));
    if (result.done())
      throw std::logic_error(std::string("Simulator::step: the episode is over (") +
                             to_string(result.outcome) + "); call reset()");
    const auto& rb = world.robot;
    const double v_target = std::clamp(cmd.v_mps, -rb.max_speed_mps, rb.max_speed_mps);
    const double w_target =
        std::clamp(cmd.omega_radps, -rb.max_yaw_rate_radps, rb.max_yaw_rate_radps);
    const double h = world.dt_s / world.substeps;
    const Pose2 before = robot_pose();

    b2Fixture* hit = nullptr;
    for (int k = 0; k < world.substeps && !hit; ++k) {
      v_applied = step_toward(v_applied, v_target, rb.max_accel_mps2 * h);
      omega_applied = step_toward(omega_applied, w_target, rb.max_yaw_accel_radps2 * h);
      // Box2D moves the body along its velocity and then turns it. Aiming the velocity
      // at the chord of the arc (mid-step heading, length shortened by sinc) makes each
      // physics step land exactly on the differential-drive arc.
      const double half = 0.5 * omega_applied * h;
      const double sinc = std::fabs(half) < 1e-9 ? 1.0 : std::sin(half) / half;
      const double heading = robot->GetAngle() + half;
      robot->SetLinearVelocity(b2Vec2(static_cast<float>(v_applied * sinc * std::cos(heading)),
                                      static_cast<float>(v_applied * sinc * std::sin(heading))));
      robot->SetAngularVelocity(static_cast<float>(omega_applied));
      const double t_next = result.t_s + (k + 1) * h;
      for (const auto& [index, body] : people) {
        if (is_social(world.obstacles[index])) continue;
        const Vec2 target = person_position_at(world.obstacles[index], t_next);
        const b2Vec2 p = body->GetPosition();
        body->SetLinearVelocity(b2Vec2(static_cast<float>((target.x - p.x) / h),
                                       static_cast<float>((target.y - p.y) / h)));
      }
      steer_social_people(h);
      b2->Step(static_cast<float>(h), kVelocityIterations, kPositionIterations);
      hit = touching();
    }

    result.step += 1;
    result.t_s = result.step * world.dt_s;
    const auto utime = static_cast<std::int64_t>(std::llround(result.t_s * 1e6));
    observe(utime);
    odometry.update(before, truth.X_WR, world.dt_s, utime, odom_rng);
    lidar.scan_into(truth.X_WR, *this, lidar_rng, utime, scan);

    const double to_goal = distance({truth.X_WR.x, truth.X_WR.y}, world.goal.position);
    if (hit) {
      result.outcome = Outcome::kCollision;
      result.collided_with = fixture_labels.at(hit->GetUserData().pointer - 2);
    } else if (goal_ends_episode && to_goal <= world.goal.tolerance_m) {
      result.outcome = Outcome::kGoal;
    } else if (result.step >= world.max_steps) {
      result.outcome = Outcome::kTimeout;
    }
  }
};

Simulator::Simulator(const WorldSpec& world, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(world)) {
  reset(seed);
}

Simulator::~Simulator() = default;

void Simulator::reset(std::uint64_t seed) { impl_->build(seed); }

void Simulator::set_goal_ends_episode(bool ends) { impl_->goal_ends_episode = ends; }

const StepResult& Simulator::step(const VelocityCommand& cmd) {
  impl_->step(cmd);
  return impl_->result;
}

const WorldSpec& Simulator::world() const { return impl_->world; }
const StepResult& Simulator::last_result() const { return impl_->result; }
const GroundTruth& Simulator::ground_truth() const { return impl_->truth; }
const sensors::LaserScan& Simulator::scan() const { return impl_->scan; }
const sensors::OdometryReading& Simulator::odometry() const { return impl_->odometry.reading(); }
double Simulator::clearance_m() const { return impl_->clearance(); }
double Simulator::person_clearance_m() const { return impl_->person_clearance(); }

void Simulator::cast_all(const Vec2& origin, double dir_x, double dir_y, double max_range_m,
                         std::vector<sensors::SurfaceHit>& hits) const {
  impl_->cast_all(origin, dir_x, dir_y, max_range_m, hits);
}

double Simulator::cast_ray(const Vec2& origin, double dir_x, double dir_y,
                           double max_range_m) const {
  return impl_->cast_ray(origin, dir_x, dir_y, max_range_m);
}

}  // namespace activeslam::sim
