// Each mode enum has one table of names: parse and print agree for every value, and an
// unknown name is refused with the name and the choices.
#include <gtest/gtest.h>

#include "activeslam/nav/planner.hpp"
#include "activeslam/policy/actions.hpp"
#include "activeslam/sensors/sensor_kind.hpp"
#include "activeslam/slam/pose_estimator.hpp"

namespace activeslam {
namespace {

template <class E, std::size_t N, class Parse>
void expect_round_trip(const common::EnumNames<E, N>& names, Parse parse) {
  for (const auto& [value, name] : names) {
    EXPECT_EQ(parse(name), value) << name;
    EXPECT_STREQ(common::enum_name(names, value), name);
  }
}

TEST(EnumNames, ParseAndPrintAgree) {
  expect_round_trip(nav::kPlannerModeNames, nav::parse_planner_mode);
  expect_round_trip(sensors::kSensorKindNames, sensors::parse_sensor_kind);
  expect_round_trip(slam::kEstimatorKindNames, slam::parse_estimator_kind);
  expect_round_trip(policy::kActionSetNames, policy::parse_action_set);
  EXPECT_STREQ(nav::to_string(nav::PlannerMode::kGoalSeeker), "goal_seeker");
  EXPECT_STREQ(slam::to_string(slam::EstimatorKind::kDeadReckoning), "dead_reckoning");
  EXPECT_STREQ(sensors::to_string(sensors::SensorKind::kCamera), "camera");
}

TEST(EnumNames, UnknownNameIsRefusedWithTheChoices) {
  try {
    nav::parse_planner_mode("d3qm");
    FAIL() << "a misspelt mode was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown planner mode 'd3qm' (d3qn, hybrid, classical, goal_seeker or explore)");
  }
  EXPECT_THROW(sensors::parse_sensor_kind("sonar"), std::invalid_argument);
  EXPECT_THROW(slam::parse_estimator_kind("RBPF"), std::invalid_argument);
}

TEST(DefaultModel, OneNamePerModeAndSensor) {
  using nav::PlannerMode;
  using sensors::SensorKind;
  EXPECT_EQ(nav::default_model(PlannerMode::kD3qn, SensorKind::kLidar), "d3qn_goal");
  EXPECT_EQ(nav::default_model(PlannerMode::kD3qn, SensorKind::kCamera), "d3qn_camera");
  EXPECT_EQ(nav::default_model(PlannerMode::kHybrid, SensorKind::kLidar), nav::kHybridDefaultModel);
  EXPECT_EQ(nav::default_model(PlannerMode::kClassical, SensorKind::kLidar), "");
}

}  // namespace
}  // namespace activeslam
