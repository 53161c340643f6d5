#include <gtest/gtest.h>

#include <cmath>

#include "../support/tolerances.hpp"
#include "test_support.hpp"

using htetro::Shape;
using htetro::Vec2;

namespace {

const bool kAll[4] = {true, true, true, true};

class ConcurrencyTest : public testing::TestWithParam<Shape> {};

TEST_P(ConcurrencyTest, HeadingsFromOneIcrAreConcurrentAtThatIcr) {
  const auto g = htetro::shape_geometry<double>(GetParam(), 0.25);
  htetro_test::Rng rng(7);
  for (int n = 0; n < 500; ++n) {
    const Vec2<double> icr{rng.uniform(-5, 5), rng.uniform(-5, 5)};
    double phi[4];
    for (int i = 0; i < 4; ++i) {
      // Heading perpendicular to (icr - p_i), either direction.
      phi[i] = std::atan2(icr.x - g.axis[i].x, -(icr.y - g.axis[i].y)) + (n % 2) * M_PI;
    }
    const auto c = htetro::normals_concurrency(g, phi, kAll);
    ASSERT_FALSE(c.at_infinity);
    EXPECT_NEAR(c.icr.x, icr.x, 1e-7);
    EXPECT_NEAR(c.icr.y, icr.y, 1e-7);
    EXPECT_NEAR(c.residual_m, 0.0, htetro_test::kDoubleAccumulated);
    EXPECT_NEAR(c.residual_rad, 0.0, htetro_test::kDoubleAccumulated);
  }
}

TEST_P(ConcurrencyTest, ParallelHeadingsAreConcurrentAtInfinity) {
  const auto g = htetro::shape_geometry<double>(GetParam(), 0.25);
  const double phi[4] = {0.3, 0.3 + M_PI, 0.3, 0.3 - M_PI};
  const auto c = htetro::normals_concurrency(g, phi, kAll);
  EXPECT_TRUE(c.at_infinity);
  EXPECT_NEAR(c.residual_rad, 0.0, htetro_test::kDoubleRoundoff);
  EXPECT_DOUBLE_EQ(c.residual_m, 0.0);
}

TEST_P(ConcurrencyTest, OneTurnedModuleShowsAsResidual) {
  const auto g = htetro::shape_geometry<double>(GetParam(), 0.25);
  const Vec2<double> icr{0.3, 2.0};
  double phi[4];
  for (int i = 0; i < 4; ++i) phi[i] = std::atan2(icr.x - g.axis[i].x, -(icr.y - g.axis[i].y));
  phi[2] += 0.1;
  const auto c = htetro::normals_concurrency(g, phi, kAll);
  EXPECT_GT(c.residual_m, 0.01);
  EXPECT_GT(c.residual_rad, 0.01);
  EXPECT_LT(c.residual_rad, 0.2);
}

INSTANTIATE_TEST_SUITE_P(AllShapes, ConcurrencyTest, testing::ValuesIn(htetro_test::kAllShapes),
                         htetro_test::shape_name);

TEST(Concurrency, ModulesAtRestDoNotCount) {
  const auto g = htetro::shape_geometry<double>(Shape::O, 0.25);
  const Vec2<double> icr{1.0, 1.0};
  double phi[4];
  for (int i = 0; i < 4; ++i) phi[i] = std::atan2(icr.x - g.axis[i].x, -(icr.y - g.axis[i].y));
  phi[3] = 1.234;  // garbage heading on a module at rest
  const bool use[4] = {true, true, true, false};
  const auto c = htetro::normals_concurrency(g, phi, use);
  EXPECT_EQ(c.lines, 3);
  EXPECT_NEAR(c.residual_m, 0.0, htetro_test::kDoubleAccumulated);
  EXPECT_NEAR(c.icr.x, 1.0, htetro_test::kDoubleAccumulated);
}

}  // namespace

namespace {

TEST(Concurrency, NearlyParallelHeadingsWithinToleranceAreAtInfinity) {
  // Shape I driving sideways: every normal lies on the body x axis; encoder
  // noise makes them cross near the modules, where any residual is meaningless.
  const auto g = htetro::shape_geometry<double>(htetro::Shape::I, 0.25);
  const double phi[4] = {M_PI / 2 + 0.002, M_PI / 2 - 0.001, M_PI / 2 + 0.0015, M_PI / 2 - 0.002};
  const bool all[4] = {true, true, true, true};
  const auto strict = htetro::normals_concurrency(g, phi, all);
  EXPECT_FALSE(strict.at_infinity);  // without a tolerance the noise defines a finite "ICR"
  const auto tolerant = htetro::normals_concurrency(g, phi, all, 0.035);
  EXPECT_TRUE(tolerant.at_infinity);
  EXPECT_DOUBLE_EQ(tolerant.residual_m, 0.0);
  EXPECT_NEAR(tolerant.residual_rad, 0.002, 0.0021);
}

}  // namespace
