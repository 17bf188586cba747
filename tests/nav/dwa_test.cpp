// The DWA's nearest-point distance against the plain minimum of std::hypot it stands for.
#include "activeslam/nav/dwa.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

using activeslam::Vec2;
using activeslam::nav::nearest_distance_m;

namespace {

double plain_minimum(const std::vector<Vec2>& pts, double x, double y) {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& o : pts) m = std::min(m, std::hypot(o.x - x, o.y - y));
  return m;
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(NearestDistance, IsThePlainMinimumOfHypotToTheLastBit) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-6.0, 6.0), angle(-M_PI, M_PI), radius(0.05, 5.0);
  int cases = 0;
  for (int k = 0; k < 3000; ++k) {
    const double x = u(rng), y = u(rng);
    std::vector<Vec2> pts;
    if (k % 2 == 0) {
      for (int i = 0; i < 40 + k % 300; ++i) pts.push_back({u(rng), u(rng)});
    } else {
      // Near ties: points on one circle round the query, equal in exact arithmetic.
      const double r = radius(rng);
      for (int i = 0; i < 60; ++i) {
        const double a = angle(rng);
        pts.push_back({x + r * std::cos(a), y + r * std::sin(a)});
      }
    }
    const double want = plain_minimum(pts, x, y), got = nearest_distance_m(pts, x, y);
    ASSERT_TRUE(same(got, want)) << "case " << k << ": " << got << " against " << want;
    ++cases;
  }
  EXPECT_EQ(cases, 3000);
}

TEST(NearestDistance, NoPointsIsInfinityAndANaNPointIsPassedOver) {
  EXPECT_EQ(nearest_distance_m({}, 0.0, 0.0), std::numeric_limits<double>::infinity());
  const std::vector<Vec2> pts{{std::nan(""), 1.0}, {3.0, 4.0}};
  EXPECT_TRUE(same(nearest_distance_m(pts, 0.0, 0.0), plain_minimum(pts, 0.0, 0.0)));
  EXPECT_EQ(nearest_distance_m(pts, 0.0, 0.0), 5.0);
}

}  // namespace
