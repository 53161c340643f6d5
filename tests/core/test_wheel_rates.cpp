#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../support/tolerances.hpp"
#include "test_support.hpp"

using htetro::BodyTwist;
using htetro::Shape;

namespace {

htetro::RobotParams<double> params() {
  return htetro::RobotParams<double>{};
}

// Recovers the module speed and world yaw rate from a wheel pair (E1).
void decompose(const htetro::RobotParams<double>& p, double wl, double wr, double* v, double* yaw) {
  *v = htetro::module_speed_from_wheels(wl, wr, p.wheel_radius);
  *yaw = htetro::module_yaw_rate_from_wheels(wl, wr, p.wheel_radius, p.wheel_to_centre);
}

TEST(WheelRates, UnsaturatedCommandPassesThroughExactly) {
  const auto p = params();
  const double v[4] = {0.1, -0.05, 0.2, 0.0};
  const double bd[4] = {0.5, -0.3, 0.0, 1.0};
  const double omega = 0.2;
  const auto w = htetro::constrained_wheel_rates(v, bd, omega, p);
  EXPECT_DOUBLE_EQ(w.propulsion_scale, 1.0);
  for (int i = 0; i < 4; ++i) {
    double vi, yaw;
    decompose(p, w.left[i], w.right[i], &vi, &yaw);
    EXPECT_NEAR(vi, v[i], htetro_test::kDoubleRoundoff);
    EXPECT_NEAR(yaw, omega + bd[i], htetro_test::kDoubleRoundoff);  // E2: theta_dot + beta_dot
  }
}

TEST(WheelRates, SaturationKeepsIcrAndSteeringRatesOverRandomCommands) {
  const auto p = params();
  htetro_test::Rng rng(41);
  int saturated = 0;
  for (int n = 0; n < 5000; ++n) {
    double v[4], bd[4];
    for (int i = 0; i < 4; ++i) {
      v[i] = rng.uniform(-2.0, 2.0);  // up to 4x what the wheels can do
      bd[i] = rng.uniform(-p.steer_rate_max, p.steer_rate_max);
    }
    const double omega = rng.uniform(-2, 2);
    const auto w = htetro::constrained_wheel_rates(v, bd, omega, p);
    ASSERT_FALSE(w.steering_saturated);
    const double s = w.propulsion_scale;
    ASSERT_GE(s, 0.0);
    ASSERT_LE(s, 1.0);
    if (s < 1.0) ++saturated;
    double peak = 0;
    for (int i = 0; i < 4; ++i) {
      EXPECT_LE(std::fabs(w.left[i]), p.wheel_rate_max + 1e-9);
      EXPECT_LE(std::fabs(w.right[i]), p.wheel_rate_max + 1e-9);
      peak = std::max({peak, std::fabs(w.left[i]), std::fabs(w.right[i])});
      double vi, yaw;
      decompose(p, w.left[i], w.right[i], &vi, &yaw);
      // One common scale on propulsion (E9): module speeds and the body yaw
      // rate shrink together (the ICR stays), the steering rate is untouched.
      EXPECT_NEAR(vi, s * v[i], htetro_test::kDoubleAccumulated);
      EXPECT_NEAR(yaw - s * omega, bd[i], htetro_test::kDoubleAccumulated);
    }
    // The scale is the largest that fits: some wheel sits at the limit.
    if (s < 1.0) {
      EXPECT_NEAR(peak, p.wheel_rate_max, htetro_test::kDoubleAccumulated);
    }
  }
  EXPECT_GT(saturated, 1000);  // the property was exercised
}

TEST(WheelRates, InconsistentSteeringLimitIsReportedAndStillBounded) {
  auto p = params();
  p.steer_rate_max = 100.0;  // d * 100 / r_w exceeds the wheel limit
  const double v[4] = {0.1, 0.1, 0.1, 0.1};
  const double bd[4] = {50.0, 0.0, 0.0, -50.0};
  const auto w = htetro::constrained_wheel_rates(v, bd, 0.0, p);
  EXPECT_TRUE(w.steering_saturated);
  for (int i = 0; i < 4; ++i) {
    EXPECT_LE(std::fabs(w.left[i]), p.wheel_rate_max + 1e-12);
    EXPECT_LE(std::fabs(w.right[i]), p.wheel_rate_max + 1e-12);
  }
}

TEST(WheelRates, IcrOfScaledModuleSpeedsIsUnchanged) {
  // Drive a far-too-fast twist: after scaling, forward kinematics of the
  // module speeds gives the same ICR as the command.
  const auto p = params();
  const auto g = htetro::shape_geometry<double>(Shape::L, p.block_side);
  const BodyTwist<double> t{2.0, 1.0, 3.0};
  double phi[4], v[4];
  const double bd[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    const auto m = htetro::module_target(t, g.axis[i], g.alpha[i], 0.0, 0.0);
    phi[i] = m.beta_d + g.alpha[i];
    v[i] = m.speed;
  }
  const auto w = htetro::constrained_wheel_rates(v, bd, t.omega, p);
  ASSERT_LT(w.propulsion_scale, 0.5);
  double vs[4];
  for (int i = 0; i < 4; ++i) vs[i] = htetro::module_speed_from_wheels(w.left[i], w.right[i], p.wheel_radius);
  BodyTwist<double> back{};
  ASSERT_TRUE(htetro::forward_kinematics(g, phi, vs, &back));
  const auto c0 = htetro::to_icr_form(t).icr();
  const auto c1 = htetro::to_icr_form(back).icr();
  EXPECT_NEAR(c1.x, c0.x, htetro_test::kDoubleAccumulated);
  EXPECT_NEAR(c1.y, c0.y, htetro_test::kDoubleAccumulated);
  EXPECT_NEAR(back.omega, w.propulsion_scale * t.omega, htetro_test::kDoubleAccumulated);
}

}  // namespace
