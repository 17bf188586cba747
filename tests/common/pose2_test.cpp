#include <gtest/gtest.h>

#include "activeslam/common/pose2.hpp"

namespace activeslam {
namespace {

TEST(Pose2, ComposeThenInverseIsIdentity) {
  const Pose2 X_AB{1.0, -2.0, 0.7}, X_BC{0.3, 0.4, -2.5};
  const Pose2 X_AC = X_AB * X_BC;
  const Pose2 back = X_AB.inverse() * X_AC;
  EXPECT_NEAR(back.x, X_BC.x, 1e-12);
  EXPECT_NEAR(back.y, X_BC.y, 1e-12);
  EXPECT_NEAR(back.yaw, X_BC.yaw, 1e-12);
  // A point one metre ahead of a robot facing +y lies one metre up.
  const Vec2 p = Pose2{2.0, 3.0, kPi / 2}.transform({1.0, 0.0});
  EXPECT_NEAR(p.x, 2.0, 1e-12);
  EXPECT_NEAR(p.y, 4.0, 1e-12);
}

TEST(Pose2, WrapAngleStaysInHalfOpenRange) {
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(20 * kPi + 0.1), 0.1, 1e-9);
}

}  // namespace
}  // namespace activeslam
