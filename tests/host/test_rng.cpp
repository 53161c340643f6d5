#include <gtest/gtest.h>

#include <cmath>

#include "htetro_sim/rng.hpp"

using htetro::host::Rng;

TEST(Rng, SameSeedSameSequence) {
  Rng a(42, 3), b(42, 3);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.normal(), b.normal());
}

TEST(Rng, StreamsAndSeedsDiffer) {
  Rng a(42, 3), b(42, 4), c(43, 3);
  EXPECT_NE(a.uniform(), b.uniform());
  Rng a2(42, 3);
  EXPECT_NE(a2.uniform(), c.uniform());
}

TEST(Rng, NormalHasUnitMoments) {
  Rng r(7);
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = r.normal();
    s += v;
    s2 += v * v;
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.01);  // 4.5 sigma of the sample mean
  EXPECT_NEAR(var, 1.0, 0.015);
}

TEST(Rng, UniformInUnitInterval) {
  Rng r(9);
  double lo = 1, hi = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1 - 1e-3);
}

TEST(Rng, ZeroSigmaDrawsNothing) {
  Rng a(5), b(5);
  EXPECT_EQ(a.gaussian(0.0), 0.0);
  EXPECT_EQ(a.uniform(), b.uniform());
}
