#include <gtest/gtest.h>

#include <cmath>

#include "../support/tolerances.hpp"
#include "test_support.hpp"

using htetro::Vec2;

namespace {

htetro::RobotParams<double> params() {
  return htetro::RobotParams<double>{};
}

TEST(IcrLocator, PositionErrorOnlyGivesDrivingDirectionAndNearlyNoRotation) {
  const auto p = params();
  const auto c = htetro::locate_icr(Vec2<double>{0.1, 0.2}, 0.0, p);
  EXPECT_NEAR(c.gamma_d, std::atan2(0.2, 0.1), htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(c.speed, std::hypot(0.1, 0.2), htetro_test::kDoubleRoundoff);
  EXPECT_DOUBLE_EQ(c.theta_dot_d, 0.0);
  // E8: the theta_dot_d -> 0 limit, no division by zero: R_d = +R_max.
  EXPECT_DOUBLE_EQ(c.radius_d, p.radius_max);
  EXPECT_TRUE(std::isfinite(c.twist.omega));
  EXPECT_NEAR(c.twist.omega, c.speed / p.radius_max, htetro_test::kDoubleOneRounding);
  EXPECT_NEAR(c.twist.vx, 0.1, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(c.twist.vy, 0.2, htetro_test::kDoubleRoundoff);
}

TEST(IcrLocator, BackwardMotionUsesSignOfXdotAndKeepsGammaInHalfPlane) {
  const auto p = params();
  const auto c = htetro::locate_icr(Vec2<double>{-0.3, 0.1}, 0.0, p);
  EXPECT_LT(c.speed, 0.0);
  EXPECT_GE(c.gamma_d, -M_PI / 2);
  EXPECT_LE(c.gamma_d, M_PI / 2);
  EXPECT_NEAR(c.twist.vx, -0.3, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(c.twist.vy, 0.1, htetro_test::kDoubleRoundoff);
}

TEST(IcrLocator, YawRateIsProportionalToOrientationErrorAndCapped) {
  auto p = params();
  p.k_theta = 2.0;
  p.yaw_rate_max = 1.0;
  EXPECT_NEAR(htetro::locate_icr(Vec2<double>{0, 0}, 0.2, p).theta_dot_d, 0.4, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(htetro::locate_icr(Vec2<double>{0, 0}, -3.0, p).theta_dot_d, -1.0,
              htetro_test::kDoubleRoundoff);
  // theta_e is wrapped: 350 deg of error is -10 deg.
  EXPECT_NEAR(htetro::locate_icr(Vec2<double>{0, 0}, 350 * M_PI / 180, p).theta_dot_d, -10 * M_PI / 180 * 2,
              htetro_test::kDoubleRoundoff);
}

TEST(IcrLocator, RotationInPlaceWhenThereIsNoPositionError) {
  const auto p = params();
  const auto c = htetro::locate_icr(Vec2<double>{0, 0}, 0.3, p);
  EXPECT_DOUBLE_EQ(c.radius_d, 0.0);
  EXPECT_DOUBLE_EQ(c.twist.vx, 0.0);
  EXPECT_DOUBLE_EQ(c.twist.vy, 0.0);
  EXPECT_NEAR(c.twist.omega, p.k_theta * 0.3, htetro_test::kDoubleRoundoff);
}

TEST(IcrLocator, TanhRadiusMatchesEquationAndIsCappedAtRmax) {
  const auto p = params();
  htetro_test::Rng rng(21);
  for (int n = 0; n < 1000; ++n) {
    const Vec2<double> v{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
    const double te = rng.uniform(-1, 1);
    const auto c = htetro::locate_icr(v, te, p);
    ASSERT_TRUE(std::isfinite(c.radius_d));
    EXPECT_LE(std::fabs(c.radius_d), p.radius_max + 1e-9);
    const double expect = p.radius_max * std::tanh(c.speed / (c.theta_dot_d * p.radius_max));
    EXPECT_NEAR(c.radius_d, expect, 1e-9 * p.radius_max);
    // The twist rotates about the ICR at distance R_d: omega = V / R_d.
    EXPECT_NEAR(c.twist.omega * c.radius_d, c.speed, htetro_test::kDoubleAccumulated);
    // Small R (R << R_max): tanh is linear, omega is theta_dot_d itself.
    if (std::fabs(c.speed / c.theta_dot_d) < 1.0) {
      EXPECT_NEAR(c.twist.omega, c.theta_dot_d, 1e-3 * std::fabs(c.theta_dot_d) + 1e-9);
    }
  }
}

TEST(IcrLocator, RadiusIsContinuousThroughTheSmallYawRateLimit) {
  const auto p = params();
  const double v = 0.3;
  // Approaching theta_dot = 0 from above, R_d tends to +R_max smoothly.
  double last = 0;
  for (double td = 1e-2; td > 1e-9; td /= 2) {
    const double r = htetro::capped_radius(v, td, p.radius_max);
    EXPECT_GE(r, last - 1e-9);
    EXPECT_LE(r, p.radius_max);
    last = r;
  }
  EXPECT_NEAR(last, p.radius_max, htetro_test::kDoubleAccumulated);
  EXPECT_DOUBLE_EQ(htetro::capped_radius(v, 0.0, p.radius_max), p.radius_max);
  EXPECT_DOUBLE_EQ(htetro::capped_radius(v, -0.0 - 1e-300, p.radius_max), -p.radius_max);
}

TEST(IcrLocator, WorldToBodyRotatesByMinusTheta) {
  const auto b = htetro::world_to_body(Vec2<double>{0.0, 1.0}, M_PI / 2);
  EXPECT_NEAR(b.x, 1.0, htetro_test::kDoubleRoundoff);  // world +y is body +x when the robot faces +y
  EXPECT_NEAR(b.y, 0.0, htetro_test::kDoubleRoundoff);
}

TEST(IcrLocator, LiteralErrorFormPointsAlongTheError) {
  const auto p = params();
  const auto c = htetro::locate_icr_from_error(Vec2<double>{0.0, -2.0}, 0.0, 1.0, 0.25, p);
  EXPECT_NEAR(c.gamma_d, -M_PI / 2, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(c.speed, 0.25, htetro_test::kDoubleRoundoff);  // capped
  EXPECT_NEAR(c.twist.vy, -0.25, htetro_test::kDoubleRoundoff);
}

TEST(IcrLocator, EquivalentDifferentialDriveRadiusIsVOverThetaDot) {
  // eq. (radius), with the wheels at +-L/2 (erratum E12): R = L/2 (v_r + v_l)/(v_r - v_l) = V / theta_dot.
  const double v = 0.4, td = 0.2, span = 0.75;
  const auto w = htetro::equivalent_wheels(v, span, td);
  EXPECT_NEAR(span / 2 * (w.right + w.left) / (w.right - w.left), v / td, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR((w.left + w.right) / 2, v, htetro_test::kDoubleRoundoff);
  EXPECT_GT(w.right, w.left);  // turning left (CCW): the right wheel is the outer one
}

}  // namespace
