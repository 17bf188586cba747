#include <gtest/gtest.h>

#include <cmath>

#include "activeslam/common/rng.hpp"

namespace activeslam {
namespace {

TEST(Rng, StreamsAreReproducibleAndIndependent) {
  Rng a(7, RngStream::kLidar), b(7, RngStream::kLidar), c(7, RngStream::kOdometry);
  bool all_same_as_c = true;
  for (int i = 0; i < 100; ++i) {
    const double x = a.gaussian();
    EXPECT_EQ(x, b.gaussian());
    all_same_as_c = all_same_as_c && x == c.gaussian();
  }
  EXPECT_FALSE(all_same_as_c);
}

TEST(Rng, GaussianAndUniformHaveTheirMoments) {
  Rng r(123);
  const int n = 200000;
  double s = 0, s2 = 0, u = 0;
  for (int i = 0; i < n; ++i) {
    const double g = r.gaussian(1.0, 2.0);
    s += g;
    s2 += g * g;
    u += r.uniform();
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 1.0, 5 * 2.0 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(var), 2.0, 0.02);
  EXPECT_NEAR(u / n, 0.5, 5 * 0.29 / std::sqrt(n));
  for (int i = 0; i < 1000; ++i) {
    const int k = r.uniform_int(-2, 3);
    ASSERT_GE(k, -2);
    ASSERT_LE(k, 3);
  }
}

}  // namespace
}  // namespace activeslam
