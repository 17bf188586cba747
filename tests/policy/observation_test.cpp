#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "activeslam/common/rng.hpp"
#include "activeslam/policy/observation.hpp"
#include "policy/reference_observation.hpp"

namespace activeslam::policy {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

sensors::LaserScan scan_of(std::vector<float> ranges) {
  sensors::LaserScan s;
  s.angle_min_rad = -kPi;
  s.angle_increment_rad = 2 * kPi / static_cast<double>(ranges.size());
  s.range_min_m = 0.15;
  s.range_max_m = 12;
  s.ranges_m = std::move(ranges);
  return s;
}

TEST(Observation, SectorsAreMinPooledAndNormalised) {
  ObservationParams p;
  p.sectors = 4;
  p.clip_range_m = 2.0;
  const ObservationBuilder b(p);
  // 8 beams at -180, -135, ..., 135 deg: two per sector.
  const auto s = b.sectors(scan_of({1.0f, 0.5f, kInf, 3.0f, 1.5f, std::nanf(""), -kInf, 1.0f}));
  ASSERT_EQ(s.size(), 4u);
  EXPECT_FLOAT_EQ(s[0], 0.25f);  // min(1.0, 0.5) / 2
  EXPECT_FLOAT_EQ(s[1], 1.0f);   // +inf and 3.0 clip to 2
  EXPECT_FLOAT_EQ(s[2], 0.75f);  // 1.5, the NaN skipped
  EXPECT_FLOAT_EQ(s[3], 0.0f);   // -inf: touching
}

TEST(Observation, MountYawRotatesTheSectors) {
  ObservationParams p;
  p.sectors = 4;
  p.clip_range_m = 2.0;
  const ObservationBuilder b(p);
  std::vector<float> r(8, kInf);
  r[4] = 1.0f;  // straight ahead of the laser
  EXPECT_FLOAT_EQ(b.sectors(scan_of(r))[2], 0.5f);               // [0, 90) deg
  EXPECT_FLOAT_EQ(b.sectors(scan_of(r), {0, 0, kPi / 2})[3], 0.5f);  // laser looks left
}

TEST(Observation, FramesStackNewestFirstAndTheGoalIsInTheRobotFrame) {
  ObservationParams p;
  p.sectors = 2;
  p.stack = 3;
  p.clip_range_m = 1.0;
  p.goal_distance_max_m = 4.0;
  ObservationBuilder b(p);
  EXPECT_EQ(b.size(), 8);
  auto o = b.push(scan_of({0.2f, 0.4f}), {}, {0, 0, kPi / 2}, {0.0, 2.0});
  ASSERT_EQ(o.size(), 8u);
  EXPECT_EQ(std::vector<float>(o.begin(), o.begin() + 7),
            (std::vector<float>{0.2f, 0.4f, 0.2f, 0.4f, 0.2f, 0.4f, 0.5f}));
  EXPECT_NEAR(o[7], 0.0f, 1e-6);  // the robot faces the goal
  o = b.push(scan_of({0.6f, 0.8f}), {}, {0, 0, 0}, {0.0, 2.0});
  EXPECT_FLOAT_EQ(o[0], 0.6f);
  EXPECT_FLOAT_EQ(o[2], 0.2f);
  EXPECT_FLOAT_EQ(o[4], 0.2f);
  EXPECT_FLOAT_EQ(o[7], 0.5f);  // goal to the left: +90 deg = +0.5
  b.reset();
  o = b.push(scan_of({1.0f, 1.0f}), {}, {0, 0, 0}, {-8.0, 0.0});
  EXPECT_FLOAT_EQ(o[2], 1.0f);   // the stack is refilled after reset
  EXPECT_FLOAT_EQ(o[6], 1.0f);   // 8 m, clipped
  EXPECT_NEAR(std::fabs(o[7]), 1.0f, 1e-6);  // behind
  EXPECT_THROW(ObservationBuilder(ObservationParams{0}), std::invalid_argument);
}

TEST(Observation, MotionCompensationHoldsStaticObstaclesStillAcrossFrames) {
  ObservationParams p;
  p.sectors = 8;
  p.stack = 2;
  p.clip_range_m = 3.0;
  p.with_goal = false;
  p.motion_compensated = true;
  ObservationBuilder comp(p);
  p.motion_compensated = false;
  ObservationBuilder plain(p);
  // A wall 2 m ahead (+x), seen by the beam at 0 deg; the robot then drives 0.5 m toward it.
  std::vector<float> r(8, kInf);
  r[4] = 2.0f;
  comp.push(scan_of(r), {}, {0, 0, 0}, {});
  plain.push(scan_of(r), {}, {0, 0, 0}, {});
  r[4] = 1.5f;
  const auto oc = comp.push(scan_of(r), {}, {0.5, 0, 0}, {});
  const auto op = plain.push(scan_of(r), {}, {0.5, 0, 0}, {});
  // Sector 4 is [0, 45) deg. Plain: the old frame still reads 2 m; compensated: the old
  // frame's wall point re-projected from the new pose reads 1.5 m, the same as the new one.
  EXPECT_NEAR(op[8 + 4], 2.0f / 3.0f, 1e-6);
  EXPECT_NEAR(oc[4], 1.5f / 3.0f, 1e-5);
  EXPECT_NEAR(oc[8 + 4], 1.5f / 3.0f, 1e-5);
  // A turn: the old point moves into the sector it now lies in, in the robot frame.
  const auto ot = comp.push(scan_of(std::vector<float>(8, kInf)), {}, {0.5, 0, 2.0}, {});
  EXPECT_FLOAT_EQ(ot[4], 1.0f);               // the newest frame sees nothing
  EXPECT_NEAR(ot[8 + 1], 1.5f / 3.0f, 1e-5);  // 1.5 m at -2 rad: sector [-135, -90) deg
  EXPECT_FLOAT_EQ(ot[8 + 4], 1.0f);
  // Too-close beams still read 0; NaN beams are skipped.
  std::vector<float> c(8, std::nanf(""));
  c[0] = -kInf;
  comp.reset();
  const auto oz = comp.push(scan_of(c), {}, {0, 0, 0}, {});
  EXPECT_NEAR(oz[0], 0.0f, 1e-3);
  EXPECT_FLOAT_EQ(oz[3], 1.0f);
}

TEST(Observation, ApproxAtan2IsWithinItsBoundEverywhere) {
  double worst = 0;
  for (int i = 0; i <= 400000; ++i) {
    const double a = -kPi + 2 * kPi * i / 400000.0;
    for (const double r : {1e-3, 0.7, 3.0}) {
      const double y = r * std::sin(a), x = r * std::cos(a);
      worst = std::max(worst, std::abs(detail::approx_atan2(y, x) - std::atan2(y, x)));
    }
  }
  EXPECT_LT(worst, 2.5e-7);
  EXPECT_EQ(detail::approx_atan2(0.0, 0.0), std::atan2(0.0, 0.0));
  EXPECT_EQ(detail::approx_atan2(-0.0, -1.0), std::atan2(-0.0, -1.0));  // -pi, not +pi
  EXPECT_EQ(detail::approx_atan2(0.0, -1.0), std::atan2(0.0, -1.0));
}

// The cheaper pooling (squared distances, atan2 only at sector edges) gives the very floats
// the reference per-point atan2 and hypot give: the shipped networks were trained on those.
TEST(Observation, MotionCompensatedPoolingMatchesThePerPointAtan2AndHypotExactly) {
  ObservationParams p;  // d3qn_goal's layout
  p.sectors = 72;
  p.stack = 5;
  p.frame_offsets = {0, 1, 2, 4, 8};
  p.clip_range_m = 3.5;
  p.motion_compensated = true;
  Rng rng(7);
  size_t compared = 0;
  for (int episode = 0; episode < 40; ++episode) {
    ObservationBuilder b(p);
    reference::MotionCompensatedObservation ref(p);
    // Half the episodes on 72-beam scans from poses on the sector grid: beams then land on
    // sector edges, where the exact atan2 must decide.
    const bool on_edges = episode % 2 == 0;
    Pose2 X_WR{rng.uniform(0, 6), rng.uniform(0, 6), on_edges ? 0.0 : rng.uniform(-kPi, kPi)};
    Pose2 X_OR{rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-kPi, kPi)};
    const Vec2 goal{rng.uniform(0, 6), rng.uniform(0, 6)};
    const Pose2 X_RL{on_edges ? 0.0 : -0.05, 0, on_edges ? 0.0 : 0.01};
    for (int step = 0; step < 30; ++step) {
      std::vector<float> r(on_edges ? 72 : 360);
      for (auto& v : r) {
        const double u = rng.uniform();
        v = u < 0.03 ? std::numeric_limits<float>::quiet_NaN()
            : u < 0.05 ? -kInf
            : u < 0.15 ? kInf
                       : static_cast<float>(rng.uniform(0.12, 5.0));
      }
      const auto got = b.push(scan_of(r), X_RL, X_WR, goal, &X_OR);
      const auto want = ref.push(scan_of(r), X_RL, X_WR, goal, &X_OR);
      ASSERT_EQ(got, want) << "episode " << episode << " step " << step;
      compared += got.size();
      // Moves on the sector grid keep the edge cases on edges.
      const double dyaw = on_edges ? 2 * kPi / 72 * rng.uniform_int(-1, 1) : rng.uniform(-0.1, 0.1);
      const double step_m = on_edges ? 0.0 : rng.uniform(0, 0.08);
      X_WR = X_WR * Pose2{step_m, 0, dyaw};
      X_OR = X_OR * Pose2{step_m, 0, dyaw};
    }
  }
  EXPECT_EQ(compared, 40u * 30u * (72u * 5u + 2u));
}

TEST(Observation, FrameOffsetsPickFramesThatManyStepsBack) {
  ObservationParams p;
  p.sectors = 1;
  p.stack = 3;
  p.frame_offsets = {0, 2, 5};
  p.clip_range_m = 1.0;
  p.with_goal = false;
  for (const bool compensated : {false, true}) {
    p.motion_compensated = compensated;
    ObservationBuilder b(p);
    ASSERT_EQ(b.size(), 3);
    // Step k sees its obstacle at 0.1 * (k + 1) m; the robot stands still.
    std::vector<float> o;
    for (int k = 0; k < 8; ++k) o = b.push(scan_of({0.1f * (k + 1)}), {}, {}, {});
    EXPECT_NEAR(o[0], 0.8f, 1e-5) << "compensated " << compensated;  // step 7
    EXPECT_NEAR(o[1], 0.6f, 1e-5) << "compensated " << compensated;  // step 5
    EXPECT_NEAR(o[2], 0.3f, 1e-5) << "compensated " << compensated;  // step 2
    b.reset();  // the first frame after a reset fills the whole history
    o = b.push(scan_of({0.5f}), {}, {}, {});
    EXPECT_NEAR(o[2], 0.5f, 1e-5);
    o = b.push(scan_of({0.9f}), {}, {}, {});
    EXPECT_NEAR(o[0], 0.9f, 1e-5);
    EXPECT_NEAR(o[1], 0.5f, 1e-5);
  }
  for (const std::vector<int>& bad : {std::vector<int>{0, 2}, {1, 2, 3}, {0, 2, 2}, {0, 3, 1},
                                      {0, 1, 5000}}) {
    p.frame_offsets = bad;
    EXPECT_THROW(ObservationBuilder{p}, std::invalid_argument);
  }
}

}  // namespace
}  // namespace activeslam::policy
