#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

using htetro::BodyTwist;
using htetro::Shape;

namespace {

class ModuleControllerTest : public testing::TestWithParam<Shape> {};

// An ideal plant: each module's steering angle follows its wheels (E1, E2):
// beta_dot = module yaw rate - body yaw rate.
TEST_P(ModuleControllerTest, ConvergesToTheCommandedTwistWithinLimits) {
  htetro::ModuleController<double> c;
  c.set_shape(GetParam());
  const auto& p = c.params();
  const BodyTwist<double> cmd{0.15, 0.1, 0.2};
  double beta[4] = {0.3, -1.0, 2.0, 0.0};
  htetro::ModuleCommand<double> out{};
  for (int k = 0; k < 300; ++k) {
    out = c.step(cmd, beta, 0.02);
    for (int i = 0; i < 4; ++i) {
      ASSERT_LE(std::fabs(out.wheels.left[i]), p.wheel_rate_max + 1e-9);
      ASSERT_LE(std::fabs(out.wheels.right[i]), p.wheel_rate_max + 1e-9);
      const double yaw = htetro::module_yaw_rate_from_wheels(out.wheels.left[i], out.wheels.right[i],
                                                             p.wheel_radius, p.wheel_to_centre);
      beta[i] += (yaw - cmd.omega * out.wheels.propulsion_scale) * 0.02;
    }
  }
  double phi[4], v[4];
  for (int i = 0; i < 4; ++i) {
    phi[i] = beta[i] + c.geometry().alpha[i];
    v[i] = htetro::module_speed_from_wheels(out.wheels.left[i], out.wheels.right[i], p.wheel_radius);
  }
  BodyTwist<double> got{};
  ASSERT_TRUE(htetro::forward_kinematics(c.geometry(), phi, v, &got));
  EXPECT_NEAR(got.vx, cmd.vx, 1e-6);
  EXPECT_NEAR(got.vy, cmd.vy, 1e-6);
  EXPECT_NEAR(got.omega, cmd.omega, 1e-6);
  EXPECT_LT(out.transient.commanded.residual_m, 1e-6);
}

TEST_P(ModuleControllerTest, FloatTickMatchesDouble) {
  htetro::ModuleController<double> cd;
  htetro::ModuleController<float> cf;
  cd.set_shape(GetParam());
  cf.set_shape(GetParam());
  htetro_test::Rng rng(71);
  for (int n = 0; n < 300; ++n) {
    const BodyTwist<double> t{rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.5, 0.5)};
    double bd[4];
    float bf[4];
    for (int i = 0; i < 4; ++i) {
      bd[i] = rng.uniform(-3, 3);
      bf[i] = static_cast<float>(bd[i]);
    }
    cd.reset();
    cf.reset();
    const auto od = cd.step(t, bd, 0.02);
    const auto of = cf.step(
        BodyTwist<float>{static_cast<float>(t.vx), static_cast<float>(t.vy), static_cast<float>(t.omega)}, bf,
        0.02f);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(std::remainder(static_cast<double>(of.target[i].beta_d) - od.target[i].beta_d, 2 * M_PI),
                  0.0, 1e-4);
      EXPECT_NEAR(of.wheels.left[i], od.wheels.left[i], 1e-3 * (1 + std::fabs(od.wheels.left[i])));
      EXPECT_NEAR(of.wheels.right[i], od.wheels.right[i], 1e-3 * (1 + std::fabs(od.wheels.right[i])));
    }
  }
}

TEST(ModuleController, ZeroCommandGivesZeroWheelRates) {
  htetro::ModuleController<double> c;
  const double beta[4] = {0.1, 0.2, 0.3, 0.4};
  const auto out = c.step(BodyTwist<double>{0, 0, 0}, beta, 0.02);
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(out.wheels.left[i], 0.0);
    EXPECT_DOUBLE_EQ(out.wheels.right[i], 0.0);
  }
  EXPECT_EQ(out.transient.mode, htetro::TransientMode::Idle);
}

INSTANTIATE_TEST_SUITE_P(AllShapes, ModuleControllerTest, testing::ValuesIn(htetro_test::kAllShapes),
                         htetro_test::shape_name);

}  // namespace
