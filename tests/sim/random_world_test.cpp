#include <gtest/gtest.h>

#include <set>

#include "activeslam/sim/random_world.hpp"
#include "activeslam/sim/simulator.hpp"
#include "activeslam/sim/world_io.hpp"
#include "activeslam/sim/world_validate.hpp"

namespace activeslam::sim {
namespace {

TEST(RandomWorld, EverySeedGivesAValidVariedWorld) {
  RandomWorldParams p;
  p.people_max = 2;
  std::set<std::string> kinds;
  int people = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const WorldSpec w = generate_random_world(p, seed);
    ASSERT_NO_THROW(validate_world(w)) << "seed " << seed;
    EXPECT_GE(w.room.width_m, p.room_min_m);
    EXPECT_LE(w.room.width_m, p.room_max_m);
    EXPECT_GE(distance({w.robot.start.x, w.robot.start.y}, w.goal.position),
              p.min_start_goal_distance_m);
    for (const auto& o : w.obstacles) {
      kinds.insert(to_string(o.type));
      people += o.type == ObstacleType::kPerson;
    }
    Simulator sim(w, seed);  // builds in Box2D
    EXPECT_GT(sim.clearance_m(), kContactMargin_m);
    // Written out, it reads back as a valid file.
    EXPECT_NO_THROW(validate_world(parse_world_yaml(world_to_yaml(w), "gen.yaml")));
  }
  EXPECT_EQ(kinds.size(), 4u);
  EXPECT_GT(people, 10);
}

TEST(RandomWorld, SameSeedSameWorldOtherSeedOtherWorld) {
  const RandomWorldParams p;
  EXPECT_EQ(world_to_yaml(generate_random_world(p, 17)), world_to_yaml(generate_random_world(p, 17)));
  EXPECT_NE(world_to_yaml(generate_random_world(p, 17)), world_to_yaml(generate_random_world(p, 18)));
}

// Distance walked between two turns of a person's route.
double route_length(const ObstacleSpec& o) { return distance(o.path.front(), o.path.back()); }

TEST(RandomWorld, ShorterRoutesTurnPeopleRoundSooner) {
  RandomWorldParams p;
  p.people_min = p.people_max = 1;
  RandomWorldParams short_routes = p;
  short_routes.person_route_half_min_m = 0.5;
  short_routes.person_route_half_max_m = 0.8;
  int n = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    for (const auto& o : generate_random_world(p, seed).obstacles) {
      if (o.type != ObstacleType::kPerson) continue;
      EXPECT_GE(route_length(o), 2.0 - 1e-9) << "seed " << seed;
      EXPECT_LE(route_length(o), 5.0 + 1e-9) << "seed " << seed;
    }
    for (const auto& o : generate_random_world(short_routes, seed).obstacles) {
      if (o.type != ObstacleType::kPerson) continue;
      EXPECT_GE(route_length(o), 1.0 - 1e-9) << "seed " << seed;
      EXPECT_LE(route_length(o), 1.6 + 1e-9) << "seed " << seed;
      ++n;
    }
  }
  EXPECT_GT(n, 30);
  RandomWorldParams bad = p;
  bad.person_route_half_min_m = 3.0;  // above the maximum
  try {
    generate_random_world(bad, 1);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("person_route_half_min_m"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3.0"), std::string::npos) << e.what();
  }
}

TEST(RandomWorld, ImpossibleParametersFailClearly) {
  RandomWorldParams p;
  p.room_min_m = p.room_max_m = 2.0;
  p.min_start_goal_distance_m = 10.0;
  EXPECT_THROW(generate_random_world(p, 1), std::runtime_error);
}

}  // namespace
}  // namespace activeslam::sim
