#include <gtest/gtest.h>

#include <cmath>

#include "../support/tolerances.hpp"
#include "test_support.hpp"

using htetro::BodyTwist;
using htetro::Shape;
using htetro::Vec2;

namespace {

template <typename T>
struct Tol;
template <>
struct Tol<double> {
  static constexpr double angle = 1e-9;
  static constexpr double speed = 1e-9;
};
template <>
struct Tol<float> {
  static constexpr double angle = 1e-4;
  static constexpr double speed = 1e-4;
};

class ModuleTargetsTest : public testing::TestWithParam<Shape> {
 protected:
  // Random ICRs within 10 m, random yaw rates; a fixed seed per shape.
  template <typename T>
  void check_properties() {
    const auto g = htetro::shape_geometry<T>(GetParam(), static_cast<T>(0.25));
    htetro_test::Rng rng(100 + static_cast<int>(GetParam()));
    for (int n = 0; n < 2000; ++n) {
      const Vec2<T> icr{static_cast<T>(rng.uniform(-10, 10)), static_cast<T>(rng.uniform(-10, 10))};
      const T omega = static_cast<T>(rng.uniform(-1, 1));
      if (static_cast<double>(std::fabs(omega)) < 1e-3) continue;
      const BodyTwist<T> t = htetro::twist_from_icr_point(icr, omega);
      T beta_now[4];
      for (auto& b : beta_now) b = static_cast<T>(rng.uniform(-M_PI, M_PI));
      for (int i = 0; i < 4; ++i) {
        const T dx = icr.x - g.axis[i].x, dy = icr.y - g.axis[i].y;
        const double dist = std::hypot(static_cast<double>(dx), static_cast<double>(dy));
        if (dist < 1e-2) continue;  // ICR on the steering axis: the module turns in place
        const auto m = htetro::module_target(t, g.axis[i], g.alpha[i], beta_now[i], static_cast<T>(1e-6));
        ASSERT_TRUE(m.moving);
        const T phi = m.beta_d + g.alpha[i];
        // Heading perpendicular to (ICR - p_i): E4.
        const double dot = (std::cos(static_cast<double>(phi)) * static_cast<double>(dx) +
                            std::sin(static_cast<double>(phi)) * static_cast<double>(dy)) /
                           dist;
        EXPECT_NEAR(dot, 0.0, Tol<T>::angle) << "module " << i + 1;
        // Signed radius: ICR = p_i + r_i n_i and v_i = r_i omega (E10).
        const T r = htetro::signed_radius(g.axis[i], phi, icr);
        EXPECT_NEAR(std::fabs(static_cast<double>(r)), dist, Tol<T>::speed * (1 + dist));
        EXPECT_NEAR(static_cast<double>(m.speed), static_cast<double>(r * omega), Tol<T>::speed * (1 + dist));
        // The module's velocity along its heading equals the rigid-body velocity.
        const auto u = htetro::point_velocity(t, g.axis[i]);
        EXPECT_NEAR(static_cast<double>(m.speed * std::cos(phi)), static_cast<double>(u.x),
                    Tol<T>::speed * (1 + dist));
        EXPECT_NEAR(static_cast<double>(m.speed * std::sin(phi)), static_cast<double>(u.y),
                    Tol<T>::speed * (1 + dist));
        // The nearer of the two headings is chosen: |beta_e| <= 90 deg.
        EXPECT_LE(std::fabs(std::remainder(static_cast<double>(m.beta_d - beta_now[i]), 2 * M_PI)),
                  M_PI / 2 + Tol<T>::angle);
      }
    }
  }
};

TEST_P(ModuleTargetsTest, HeadingsArePerpendicularToTheIcrInDouble) {
  check_properties<double>();
}
TEST_P(ModuleTargetsTest, HeadingsArePerpendicularToTheIcrInFloat) {
  check_properties<float>();
}

TEST_P(ModuleTargetsTest, PureTranslationLimitGivesParallelHeadingsAndEqualSpeeds) {
  const auto g = htetro::shape_geometry<double>(GetParam(), 0.25);
  const BodyTwist<double> t{0.2, -0.1, 0.0};
  for (int i = 0; i < 4; ++i) {
    const auto m = htetro::module_target(t, g.axis[i], g.alpha[i], 0.0, 1e-6);
    EXPECT_NEAR(std::remainder(m.beta_d + g.alpha[i] - std::atan2(-0.1, 0.2), M_PI), 0.0,
                htetro_test::kDoubleRoundoff);
    EXPECT_NEAR(std::fabs(m.speed), std::hypot(0.2, 0.1), htetro_test::kDoubleRoundoff);
  }
}

TEST_P(ModuleTargetsTest, RotationInPlaceLimitPutsHeadingsTangentToTheCentroidCircle) {
  const auto g = htetro::shape_geometry<double>(GetParam(), 0.25);
  const BodyTwist<double> t{0.0, 0.0, 0.5};
  for (int i = 0; i < 4; ++i) {
    const double rad = std::hypot(g.axis[i].x, g.axis[i].y);
    if (rad < 1e-9) continue;
    const auto m = htetro::module_target(t, g.axis[i], g.alpha[i], 0.0, 1e-6);
    const double phi = m.beta_d + g.alpha[i];
    EXPECT_NEAR(std::cos(phi) * g.axis[i].x + std::sin(phi) * g.axis[i].y, 0.0, htetro_test::kDoubleRoundoff);
    EXPECT_NEAR(std::fabs(m.speed), 0.5 * rad, htetro_test::kDoubleRoundoff);
    // CCW rotation: the module's velocity is omega z x p_i.
    EXPECT_NEAR(m.speed * std::cos(phi), -0.5 * g.axis[i].y, htetro_test::kDoubleRoundoff);
  }
}

TEST_P(ModuleTargetsTest, SignOfRadiusFollowsSideOfTheIcr) {
  // Driving +x, ICR far on the left (+y): every module has r_i > 0 when it
  // faces forward and r_i < 0 when it is reversed (speed negative).
  const auto g = htetro::shape_geometry<double>(GetParam(), 0.25);
  const Vec2<double> icr{0.0, 5.0};
  const auto t = htetro::twist_from_icr_point(icr, 0.1);
  for (int i = 0; i < 4; ++i) {
    for (double beta_now : {0.0, M_PI}) {
      const double fwd = -g.alpha[i];  // beta that points the wheel along +x
      const auto m = htetro::module_target(t, g.axis[i], g.alpha[i], fwd + beta_now, 1e-6);
      const double r = htetro::signed_radius(g.axis[i], m.beta_d + g.alpha[i], icr);
      EXPECT_GT(m.speed * r, 0.0);  // v_i = r_i omega with omega > 0
      EXPECT_EQ(r > 0, beta_now == 0.0);
    }
  }
}

TEST(ModuleTargets, AtRestHoldsTheCurrentAngle) {
  const auto g = htetro::shape_geometry<double>(Shape::O, 0.25);
  const auto m = htetro::module_target(BodyTwist<double>{0, 0, 0}, g.axis[0], g.alpha[0], 0.7, 1e-4);
  EXPECT_FALSE(m.moving);
  EXPECT_DOUBLE_EQ(m.beta_d, 0.7);
  EXPECT_DOUBLE_EQ(m.speed, 0.0);
}

TEST(ModuleTargets, HysteresisKeepsTheDirectionNearNinetyDegrees) {
  const auto g = htetro::shape_geometry<double>(Shape::I, 0.25);
  const BodyTwist<double> t{0.0, 0.2, 0.0};  // wants heading +90 deg
  // From -5 deg the forward heading is 95 deg away.
  const auto plain = htetro::module_target(t, g.axis[0], g.alpha[0], -5 * M_PI / 180, 1e-6, 0.0);
  const auto hyst = htetro::module_target(t, g.axis[0], g.alpha[0], -5 * M_PI / 180, 1e-6, 10 * M_PI / 180);
  EXPECT_LT(plain.speed, 0.0);
  EXPECT_NEAR(plain.beta_d, -M_PI / 2, htetro_test::kDoubleRoundoff);
  EXPECT_GT(hyst.speed, 0.0);
  EXPECT_NEAR(hyst.beta_d, M_PI / 2, htetro_test::kDoubleRoundoff);
}

INSTANTIATE_TEST_SUITE_P(AllShapes, ModuleTargetsTest, testing::ValuesIn(htetro_test::kAllShapes),
                         htetro_test::shape_name);

}  // namespace
