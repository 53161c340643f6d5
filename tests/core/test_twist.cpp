#include <gtest/gtest.h>

#include <cmath>

#include "../support/tolerances.hpp"
#include "test_support.hpp"

using htetro::BodyTwist;
using htetro::IcrForm;

namespace {

constexpr double kTol = 1e-12;

TEST(TwistIcrForm, RoundTripOverRandomTwists) {
  htetro_test::Rng rng(11);
  for (int n = 0; n < 2000; ++n) {
    const BodyTwist<double> t{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-2, 2)};
    const IcrForm<double> f = htetro::to_icr_form(t);
    EXPECT_GE(f.gamma, -M_PI / 2 - kTol);
    EXPECT_LE(f.gamma, M_PI / 2 + kTol);
    EXPECT_EQ(f.speed < 0, t.vx < 0);  // sign(X_dot_d) carries the direction
    const BodyTwist<double> back = htetro::to_twist(f);
    EXPECT_NEAR(back.vx, t.vx, kTol);
    EXPECT_NEAR(back.vy, t.vy, kTol);
    EXPECT_NEAR(back.omega, t.omega, kTol);
  }
}

TEST(TwistIcrForm, IcrPointRotatesTheCentroidWithTheTwist) {
  htetro_test::Rng rng(12);
  for (int n = 0; n < 500; ++n) {
    const BodyTwist<double> t{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.1, 2)};
    const auto c = htetro::to_icr_form(t).icr();
    // The ICR itself does not move.
    const auto v = htetro::point_velocity(t, c);
    EXPECT_NEAR(v.x, 0.0, htetro_test::kDoubleRoundoff);
    EXPECT_NEAR(v.y, 0.0, htetro_test::kDoubleRoundoff);
    const auto back = htetro::twist_from_icr_point(c, t.omega);
    EXPECT_NEAR(back.vx, t.vx, htetro_test::kDoubleRoundoff);
    EXPECT_NEAR(back.vy, t.vy, htetro_test::kDoubleRoundoff);
  }
}

TEST(TwistIcrForm, SidewaysAndBackwardsEdgeCases) {
  // Pure +y: sign(0) = +1, gamma = +90 deg, positive speed.
  auto f = htetro::to_icr_form(BodyTwist<double>{0.0, 0.3, 0.0});
  EXPECT_NEAR(f.gamma, M_PI / 2, kTol);
  EXPECT_NEAR(f.speed, 0.3, kTol);
  EXPECT_TRUE(f.is_translation());
  // Pure -x: gamma = 0, negative speed.
  f = htetro::to_icr_form(BodyTwist<double>{-0.2, 0.0, 0.0});
  EXPECT_NEAR(f.gamma, 0.0, kTol);
  EXPECT_NEAR(f.speed, -0.2, kTol);
  // At rest.
  f = htetro::to_icr_form(BodyTwist<double>{0.0, 0.0, 0.5});
  EXPECT_EQ(f.speed, 0.0);
  EXPECT_NEAR(f.radius(), 0.0, kTol);
}

TEST(TwistIcrForm, PositiveRadiusPutsTheIcrOnTheLeft) {
  // Forward along +x turning left (CCW): the ICR is at +y.
  const auto f = htetro::to_icr_form(BodyTwist<double>{0.5, 0.0, 0.25});
  EXPECT_NEAR(f.radius(), 2.0, kTol);
  EXPECT_NEAR(f.icr().x, 0.0, kTol);
  EXPECT_NEAR(f.icr().y, 2.0, kTol);
}

}  // namespace
