// Social people (behavior: social): the force model on its own, and in the simulator the
// behaviour it is known for: people pass each other, give way to a standing robot, never
// enter walls, and do it the same way every run; plus the world file's keys for it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "activeslam/common/hash.hpp"
#include "activeslam/sim/simulator.hpp"
#include "activeslam/sim/social_force.hpp"
#include "activeslam/sim/static_geometry.hpp"
#include "activeslam/sim/world_io.hpp"
#include "test_worlds.hpp"

namespace activeslam::sim {
namespace {

using testing::box;
using testing::open_room;
using testing::person;

ObstacleSpec social_person(std::vector<Vec2> path, double speed, PathMode mode = PathMode::kPingPong,
                           double offset = 0.0) {
  ObstacleSpec o = person(std::move(path), speed, mode, offset);
  o.behavior = PersonBehavior::kSocial;
  return o;
}

// One physics step per control step (0.05 s, the default 0.2 s / 4 substeps), so that every
// physics step can be looked at.
WorldSpec fine_room() {
  WorldSpec w = open_room();
  w.dt_s = 0.05;
  w.substeps = 1;
  w.max_steps = 100000;
  return w;
}

Vec2 at(const Simulator& sim, int obstacle) {
  const Pose2& p = sim.ground_truth().obstacles.at(static_cast<size_t>(obstacle)).X_WO;
  return {p.x, p.y};
}

// --- The force on its own ---------------------------------------------------------------

TEST(SocialForce, DrivingTermRelaxesTowardTheDesiredVelocity) {
  SocialForceParams p;
  const SocialAgent self{{0, 0}, {0.2, 0.0}, 0.25, false};
  const Vec2 a = social_acceleration(p, self, 0.8, {0, 5}, {}, {});
  EXPECT_NEAR(a.x, (0.0 - 0.2) / p.tau_s, 1e-12);
  EXPECT_NEAR(a.y, (0.8 - 0.0) / p.tau_s, 1e-12);
}

TEST(SocialForce, RepulsionDecaysExponentiallyAndWeighsWhatIsBehindByLambda) {
  SocialForceParams p;
  p.side_bias = 0.0;
  p.tau_s = 1e9;  // no driving term to speak of
  const SocialAgent self{{0, 0}, {0, 0}, 0.25, false};
  const Vec2 goal{10, 0};  // walking toward +x
  auto push = [&](const Vec2& other_at) {
    const SocialAgent other{other_at, {0, 0}, 0.25, false};
    return social_acceleration(p, self, 0.0, goal, {other}, {});
  };
  const Vec2 ahead = push({1.0, 0});
  const Vec2 ahead_farther = push({1.0 + p.person_b_m, 0});
  const Vec2 behind = push({-1.0, 0});
  EXPECT_NEAR(ahead.x, -p.person_a_mps2 * std::exp((0.5 - 1.0) / p.person_b_m), 1e-9);
  EXPECT_NEAR(ahead_farther.x / ahead.x, std::exp(-1.0), 1e-9);
  EXPECT_NEAR(behind.x / -ahead.x, p.fov_lambda, 1e-9);
  EXPECT_NEAR(ahead.y, 0.0, 1e-12);
  // The robot has its own strength.
  p.robot_a_mps2 = 2 * p.person_a_mps2;
  const SocialAgent robot{{1.0, 0}, {0, 0}, 0.25, true};
  EXPECT_NEAR(social_acceleration(p, self, 0.0, goal, {robot}, {}).x, 2 * ahead.x, 1e-9);
}

TEST(SocialForce, SideBiasPushesToTheRightOfTheWalkingDirection) {
  SocialForceParams p;
  const SocialAgent self{{0, 0}, {0, 0}, 0.25, false};
  const SocialAgent other{{1.0, 0}, {0, 0}, 0.25, false};
  EXPECT_LT(social_acceleration(p, self, 0.0, {10, 0}, {other}, {}).y, 0.0);  // +x: right is -y
}

TEST(SocialForce, WallsPushAlongTheirNormal) {
  SocialForceParams p;
  const SocialAgent self{{0, 0}, {0, 0}, 0.25, false};
  const Vec2 a = social_acceleration(p, self, 0.0, {0, 0}, {}, {{0.1, {0.0, 1.0}}});
  EXPECT_NEAR(a.x, 0.0, 1e-12);
  EXPECT_NEAR(a.y, p.wall_a_mps2 * std::exp(-0.1 / p.wall_b_m), 1e-9);
}

TEST(SocialForce, VelocityStepCapsTheSpeedAndNeverClosesOnAWall) {
  SocialForceParams p;
  // Capped at max_speed_factor * v0.
  const Vec2 v = social_velocity_step(p, {0, 0}, {100, 0}, 0.8, 0.05, {});
  EXPECT_NEAR(v.x, p.max_speed_factor * 0.8, 1e-12);
  // 2 cm from a wall below (normal +y), heading into it at 1 m/s: the step may close at
  // most the gap less the skin, and keeps its tangential part.
  const double h = 0.05;
  const Vec2 t = social_velocity_step(p, {0.5, -1.0}, {0, 0}, 0.8, h, {{0.02, {0, 1}}});
  EXPECT_NEAR(-t.y * h, 0.02 - kSocialWallSkin_m, 1e-12);
  EXPECT_GT(t.x, 0.0);
  // In a wedge whose two walls it touches it stands still rather than enter either.
  const Vec2 w = social_velocity_step(p, {-1, -1}, {0, 0}, 0.8, h, {{0.0, {0, 1}}, {0.0, {1, 0}}});
  EXPECT_LE(-w.y * h, 1e-12);
  EXPECT_LE(-w.x * h, 1e-12);
}

TEST(SocialForce, WaypointsAreVisitedInTheOrderOfTheMode) {
  const auto pp = social_person({{0, 0}, {4, 0}, {4, 3}}, 1.0, PathMode::kPingPong);
  const auto c = waypoint_cycle(pp);
  ASSERT_EQ(c.size(), 4u);  // there and back: 0, 1, 2, 1
  EXPECT_DOUBLE_EQ(c[3].x, 4.0);
  EXPECT_DOUBLE_EQ(c[3].y, 0.0);
  EXPECT_EQ(first_waypoint(pp), 1u);
  auto at_offset = [](ObstacleSpec o, double s) {
    o.start_offset_m = s;
    return first_waypoint(o);
  };
  EXPECT_EQ(at_offset(pp, 5.0), 2u);   // 1 m up the second leg
  EXPECT_EQ(at_offset(pp, 8.0), 3u);   // 1 m back down it (7 m to the end)
  EXPECT_EQ(at_offset(pp, 12.0), 0u);  // on the last leg home
  EXPECT_EQ(at_offset(pp, 15.0), 1u);  // round again: 1 m along the first leg
  const auto loop = social_person({{0, 0}, {4, 0}, {4, 3}}, 1.0, PathMode::kLoop);
  EXPECT_EQ(waypoint_cycle(loop).size(), 3u);
  EXPECT_EQ(at_offset(loop, 10.0), 0u);  // on the closing edge (7 to 12 m)
}

// --- In the simulator --------------------------------------------------------------------

TEST(SocialPeople, WalkTheirPathThereAndBack) {
  WorldSpec w = fine_room();
  w.obstacles.push_back(social_person({{3, 3}, {7, 3}}, 0.8));
  Simulator sim(w, 1);
  double max_x = 0.0;
  int back_home_step = -1;
  for (int k = 0; k < 400 && back_home_step < 0; ++k) {
    sim.step({0, 0});
    const Vec2 p = at(sim, 0);
    max_x = std::max(max_x, p.x);
    if (max_x > 6.5 && p.x < 3.5) back_home_step = k;
    ASSERT_NEAR(p.y, 3.0, 1e-3) << "step " << k;  // nothing to push it off the line
  }
  EXPECT_GT(max_x, 6.5);
  EXPECT_GT(back_home_step, 0) << "never came back";
  // About 2 x 4 m at 0.8 m/s, less the turning tolerance, plus time to turn round.
  EXPECT_LT(back_home_step * w.dt_s, 14.0);
}

TEST(SocialPeople, StartAtTheirOffsetAndWalkOn) {
  WorldSpec w = fine_room();
  w.obstacles.push_back(social_person({{3, 3}, {7, 3}, {7, 6}}, 0.8, PathMode::kPingPong, 5.0));
  Simulator sim(w, 1);
  const Vec2 start = person_position_at(w.obstacles[0], 0.0);  // [7, 4], up the second leg
  EXPECT_NEAR(at(sim, 0).x, start.x, 1e-6);
  EXPECT_NEAR(at(sim, 0).y, start.y, 1e-6);
  for (int k = 0; k < 10; ++k) sim.step({0, 0});
  EXPECT_NEAR(at(sim, 0).x, 7.0, 1e-3);
  EXPECT_NEAR(at(sim, 0).y, 4.0 + 10 * w.dt_s * 0.8, 1e-3);  // on, toward [7, 6]
}

TEST(SocialPeople, HeadOnPassWithoutTouching) {
  WorldSpec w = fine_room();
  w.obstacles.push_back(social_person({{4, 4}, {16, 4}}, 0.8));
  w.obstacles.push_back(social_person({{16, 4}, {4, 4}}, 0.8));
  Simulator sim(w, 1);
  double min_gap = std::numeric_limits<double>::infinity();
  double a_minus_b_y_closest = 0.0;
  for (int k = 0; k < 260; ++k) {  // 13 s: they meet near x = 10 after 7 s
    sim.step({0, 0});
    const double gap = distance(at(sim, 0), at(sim, 1)) - 0.5;
    if (gap < min_gap) a_minus_b_y_closest = at(sim, 0).y - at(sim, 1).y;
    min_gap = std::min(min_gap, gap);
  }
  EXPECT_GT(min_gap, 0.0);
  const Vec2 a = at(sim, 0), b = at(sim, 1);
  EXPECT_GT(a.x, 13.0) << "the one from the left did not get past";
  EXPECT_LT(b.x, 7.0) << "the one from the right did not get past";
  // Each kept to its own right: the one walking +x passed below.
  EXPECT_LT(a_minus_b_y_closest, 0.0);
  // The blind pair walks straight through each other: the test world is a real encounter.
  WorldSpec blind = w;
  for (auto& o : blind.obstacles) o.behavior = PersonBehavior::kBlind;
  Simulator bsim(blind, 1);
  double blind_min = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 260; ++k) {
    bsim.step({0, 0});
    blind_min = std::min(blind_min, distance(at(bsim, 0), at(bsim, 1)) - 0.5);
  }
  EXPECT_LT(blind_min, 0.0);
}

TEST(SocialPeople, GiveWayToAStandingRobot) {
  WorldSpec w = fine_room();  // robot at (10, 10), radius 0.177
  w.obstacles.push_back(social_person({{5, 10}, {15, 10}}, 0.8));
  Simulator sim(w, 1);
  double min_gap = std::numeric_limits<double>::infinity();
  double min_speed_near = std::numeric_limits<double>::infinity();
  double max_offset_near = 0.0;
  double max_x = 0.0;
  Vec2 prev = at(sim, 0);
  for (int k = 0; k < 400; ++k) {  // 20 s
    sim.step({0, 0});
    ASSERT_NE(sim.last_result().outcome, Outcome::kCollision)
        << "step " << k << ": " << sim.last_result().collided_with;
    const Vec2 p = at(sim, 0);
    max_x = std::max(max_x, p.x);
    const double gap = distance(p, {10, 10}) - 0.25 - w.robot.radius_m;
    min_gap = std::min(min_gap, gap);
    if (gap < 1.0) {
      min_speed_near = std::min(min_speed_near, distance(p, prev) / w.dt_s);
      max_offset_near = std::max(max_offset_near, std::fabs(p.y - 10.0));
    }
    prev = p;
  }
  EXPECT_GT(min_gap, kContactMargin_m);
  EXPECT_TRUE(min_speed_near < 0.7 * 0.8 || max_offset_near > 0.2)
      << "speed near the robot " << min_speed_near << " m/s, off its line by " << max_offset_near;
  // It went round and walked on, rather than stopping in front of the robot.
  EXPECT_GT(max_x, 12.0);
  // A blind person on the same path walks into the robot.
  WorldSpec blind = w;
  blind.obstacles[0].behavior = PersonBehavior::kBlind;
  Simulator bsim(blind, 1);
  for (int k = 0; k < 400 && !bsim.last_result().done(); ++k) bsim.step({0, 0});
  EXPECT_EQ(bsim.last_result().outcome, Outcome::kCollision);
}

// Every physics step, the person's disc is clear of every static shape; returns the
// smallest gap seen.
double expect_never_in_a_wall(const WorldSpec& w, int steps, const std::string& what) {
  Simulator sim(w, 1);
  const StaticGeometry geometry(w);
  double min_gap = std::numeric_limits<double>::infinity();
  double travelled = 0.0;
  Vec2 prev = at(sim, 0);
  for (int k = 0; k < steps; ++k) {
    sim.step({0, 0});
    const Vec2 p = at(sim, 0);
    travelled += distance(p, prev);
    prev = p;
    const double gap = geometry.distance_m(p) - w.obstacles[0].radius_m;
    min_gap = std::min(min_gap, gap);
    EXPECT_GT(gap, 0.0) << what << ": inside a static shape at step " << k << " at [" << p.x
                        << ", " << p.y << "]";
    if (gap <= 0.0) break;
  }
  EXPECT_GT(travelled, 1.0) << what << ": it should at least have walked to the obstacle";
  return min_gap;
}

TEST(SocialPeople, NeverEnterWallsOrStaticObstacles) {
  // The waypoint behind an interior wall: the straight line runs into it.
  WorldSpec wall = fine_room();
  wall.walls.push_back({{8, 5}, {8, 15}, 0.1});
  wall.obstacles.push_back(social_person({{5, 12}, {11, 12}}, 0.8));
  // A box across the straight path.
  WorldSpec boxed = fine_room();
  boxed.obstacles.push_back(social_person({{3, 14}, {9, 14}}, 1.2));
  boxed.obstacles.push_back(box(6.0, 14.0, 1.0, 1.0, 0.4));
  // A waypoint in the room's corner, closer to both walls than the person's radius allows.
  WorldSpec corner = fine_room();
  corner.obstacles.push_back(social_person({{3, 3}, {0.26, 0.26}}, 1.2));
  corner.social.waypoint_tolerance_m = 0.001;  // so that it keeps pressing into the corner
  for (const auto& [world, name] : {std::pair{wall, "interior wall"}, std::pair{boxed, "box"},
                                    std::pair{corner, "corner"}}) {
    // Repelled, it keeps its distance; the velocity trim is the backstop.
    EXPECT_GT(expect_never_in_a_wall(world, 4000, name), 0.05) << name;  // 200 s
    // With no wall repulsion at all, the velocity trim alone keeps it out, right at the skin.
    WorldSpec bare = world;
    bare.social.wall_a_mps2 = 0.0;
    const double min_gap = expect_never_in_a_wall(bare, 4000, std::string(name) + ", no repulsion");
    EXPECT_LT(min_gap, 0.02) << name << ": it should have pressed against the surface";
  }
}

// The narrowest door the suite and the generator draw (0.8 m clear) at the slowest walk they
// draw (0.3 m/s): the jambs' repulsion alone outweighs that drive and would hold the person in
// front of a door it fits through.
TEST(SocialPeople, WalkThroughADoorTheyFitThrough) {
  WorldSpec w = fine_room();  // the robot stands at (10, 10), 5 m from the door
  w.walls.push_back({{8, 0}, {8, 14.6}, 0.1});
  w.walls.push_back({{8, 15.4}, {8, 20}, 0.1});
  w.obstacles.push_back(social_person({{5, 15}, {11, 15}}, 0.3));
  Simulator sim(w, 1);
  int through = -1, back = -1;
  for (int k = 0; k < 1600 && back < 0; ++k) {  // 80 s; 12 m at 0.3 m/s is 40 s
    sim.step({0, 0});
    const Vec2 p = at(sim, 0);
    if (through < 0 && p.x > 9.0) through = k;
    if (through >= 0 && p.x < 7.0) back = k;
  }
  EXPECT_GE(through, 0) << "held in front of the door at [" << at(sim, 0).x << ", " << at(sim, 0).y << "]";
  EXPECT_GE(back, 0) << "did not come back through the door";
  EXPECT_GT(expect_never_in_a_wall(w, 1600, "door"), 0.0);
}

std::uint64_t hash_of_social_run(const WorldSpec& w, std::uint64_t seed) {
  Simulator sim(w, seed);
  std::uint64_t h = fnv1a(nullptr, 0);
  for (int k = 0; k < 400 && !sim.last_result().done(); ++k) {
    sim.step({0.3, 0.4 * std::sin(0.05 * k)});
    for (const auto& o : sim.ground_truth().obstacles) {
      const double v[3] = {o.X_WO.x, o.X_WO.y, o.X_WO.yaw};
      h = fnv1a(v, sizeof v, h);
    }
  }
  return h;
}

TEST(SocialPeople, SameSeedGivesTheSameWalk) {
  WorldSpec w = fine_room();
  w.obstacles.push_back(social_person({{8, 8}, {14, 12}, {12, 14}}, 0.8, PathMode::kLoop));
  w.obstacles.push_back(social_person({{14, 12}, {8, 8}}, 0.6, PathMode::kPingPong, 1.0));
  w.obstacles.push_back(box(11.0, 12.5, 0.6, 0.6, 0.0));
  const auto a = hash_of_social_run(w, 5);
  EXPECT_EQ(a, hash_of_social_run(w, 5));
  EXPECT_EQ(a, hash_of_social_run(w, 6));  // nothing random in it
  // reset() replays it too.
  Simulator sim(w, 5);
  for (int k = 0; k < 200 && !sim.last_result().done(); ++k) sim.step({0.0, 0.5});
  const Vec2 first = at(sim, 0);
  const int steps = sim.last_result().step;
  sim.reset(5);
  for (int k = 0; k < 200 && !sim.last_result().done(); ++k) sim.step({0.0, 0.5});
  EXPECT_EQ(steps, sim.last_result().step);
  EXPECT_EQ(first.x, at(sim, 0).x);
  EXPECT_EQ(first.y, at(sim, 0).y);
}

TEST(SocialPeople, StartingInsideAStaticShapeIsRejected) {
  WorldSpec w = fine_room();
  w.obstacles.push_back(social_person({{5, 5}, {9, 5}}, 0.8));
  w.obstacles.push_back(box(5.0, 5.0, 1.0, 1.0, 0.0));
  EXPECT_THROW(Simulator(w, 1), WorldError);
  w.obstacles[0].behavior = PersonBehavior::kBlind;  // blind people walk through anything
  EXPECT_NO_THROW(Simulator(w, 1));
}

// --- The world file -----------------------------------------------------------------------

const std::string kSocialWorld = R"(name: social
room: {width_m: 8.0, height_m: 6.0}
robot: {start: [1.0, 1.0, 0.0]}
goal: {position: [7.0, 5.0]}
obstacles:
  - {type: person, path: [[1.0, 3.0], [7.0, 3.0]], behavior: social}
  - {type: person, path: [[7.0, 4.0], [1.0, 4.0]], speed_mps: 0.5, behavior: blind}
social: {tau_s: 0.4, person_a_mps2: 3.0, fov_lambda: 0.25, waypoint_tolerance_m: 0.2}
)";

void expect_rejected(const std::string& text, const std::string& field, const std::string& value) {
  try {
    WorldSpec w = parse_world_yaml(text, "bad.yaml");
    validate_world(w);
    FAIL() << "accepted; expected an error on " << field;
  } catch (const WorldError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("bad.yaml:", 0), 0u) << msg;  // file and line
    EXPECT_NE(msg.find(field), std::string::npos) << "field '" << field << "' not in: " << msg;
    EXPECT_NE(msg.find(value), std::string::npos) << "value '" << value << "' not in: " << msg;
  }
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

TEST(SocialWorldFile, BehaviorAndSocialBlockParseAndRoundTrip) {
  const WorldSpec a = parse_world_yaml(kSocialWorld, "social.yaml");
  validate_world(a);
  EXPECT_EQ(a.obstacles[0].behavior, PersonBehavior::kSocial);
  EXPECT_EQ(a.obstacles[1].behavior, PersonBehavior::kBlind);
  EXPECT_DOUBLE_EQ(a.social.tau_s, 0.4);
  EXPECT_DOUBLE_EQ(a.social.person_a_mps2, 3.0);
  EXPECT_DOUBLE_EQ(a.social.fov_lambda, 0.25);
  EXPECT_DOUBLE_EQ(a.social.waypoint_tolerance_m, 0.2);
  EXPECT_DOUBLE_EQ(a.social.wall_b_m, SocialForceParams{}.wall_b_m);  // unset: the default
  const std::string yaml = world_to_yaml(a);
  const WorldSpec b = parse_world_yaml(yaml, "round_trip.yaml");
  validate_world(b);
  EXPECT_EQ(yaml, world_to_yaml(b));
  EXPECT_EQ(b.obstacles[0].behavior, PersonBehavior::kSocial);
  EXPECT_EQ(b.obstacles[1].behavior, PersonBehavior::kBlind);
  EXPECT_TRUE(b.social == a.social);
  // A world of blind people with default parameters writes neither key.
  WorldSpec c = a;
  c.obstacles[0].behavior = PersonBehavior::kBlind;
  c.social = SocialForceParams{};
  const std::string plain = world_to_yaml(c);
  EXPECT_EQ(plain.find("behavior"), std::string::npos) << plain;
  EXPECT_EQ(plain.find("social:"), std::string::npos) << plain;
  // Parameters off their defaults are written even with no social person.
  c.social.side_bias = 0.0;
  EXPECT_DOUBLE_EQ(parse_world_yaml(world_to_yaml(c), "x.yaml").social.side_bias, 0.0);
}

TEST(SocialWorldFile, BadValuesAreRejectedByFieldAndValue) {
  expect_rejected(replaced(kSocialWorld, "behavior: social", "behavior: sneaky"),
                  "obstacles[0].behavior", "sneaky");
  expect_rejected(replaced(kSocialWorld, "social: {tau_s: 0.4,", "social: {tau: 1,"), "social.tau",
                  "'tau'");
  expect_rejected(replaced(kSocialWorld, "tau_s: 0.4", "tau_s: 0"), "social.tau_s", "0");
  expect_rejected(replaced(kSocialWorld, "fov_lambda: 0.25", "fov_lambda: 1.5"), "social.fov_lambda",
                  "1.5");
  expect_rejected(replaced(kSocialWorld, "person_a_mps2: 3.0", "person_a_mps2: -1"),
                  "social.person_a_mps2", "-1");
  expect_rejected(replaced(kSocialWorld, "social: {", "social: {wall_b_m: 0, "), "social.wall_b_m",
                  "0");
  expect_rejected(replaced(kSocialWorld, "social: {tau_s: 0.4, person_a_mps2: 3.0, fov_lambda: 0.25, "
                                         "waypoint_tolerance_m: 0.2}",
                           "social: [1, 2]"),
                  "social", "[1, 2]");
}

}  // namespace
}  // namespace activeslam::sim
