#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "../support/tolerances.hpp"
#include "test_support.hpp"

using htetro::BodyTwist;
using htetro::Shape;

namespace {

class ForwardKinematicsTest : public testing::TestWithParam<Shape> {};

TEST_P(ForwardKinematicsTest, ForwardOfInverseIsTheTwist) {
  const auto g = htetro::shape_geometry<double>(GetParam(), 0.25);
  htetro_test::Rng rng(31);
  for (int n = 0; n < 2000; ++n) {
    const BodyTwist<double> t{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-1, 1)};
    double phi[4], v[4];
    for (int i = 0; i < 4; ++i) {
      const auto m = htetro::module_target(t, g.axis[i], g.alpha[i], rng.uniform(-M_PI, M_PI), 0.0);
      phi[i] = m.beta_d + g.alpha[i];
      v[i] = m.speed;
    }
    BodyTwist<double> back{};
    ASSERT_TRUE(htetro::forward_kinematics(g, phi, v, &back));
    EXPECT_NEAR(back.vx, t.vx, htetro_test::kDoubleRoundoff);
    EXPECT_NEAR(back.vy, t.vy, htetro_test::kDoubleRoundoff);
    EXPECT_NEAR(back.omega, t.omega, htetro_test::kDoubleRoundoff);
  }
}

TEST_P(ForwardKinematicsTest, ClosedFormEqualsEigenLeastSquares) {
  const auto g = htetro::shape_geometry<double>(GetParam(), 0.25);
  htetro_test::Rng rng(32);
  for (int n = 0; n < 500; ++n) {
    double phi[4], v[4];
    Eigen::Matrix<double, 8, 3> a;
    Eigen::Matrix<double, 8, 1> b;
    for (int i = 0; i < 4; ++i) {
      phi[i] = rng.uniform(-M_PI, M_PI);  // inconsistent headings: a real least-squares problem
      v[i] = rng.uniform(-0.5, 0.5);
      a.row(2 * i) << 1, 0, -g.axis[i].y;
      a.row(2 * i + 1) << 0, 1, g.axis[i].x;
      b(2 * i) = v[i] * std::cos(phi[i]);
      b(2 * i + 1) = v[i] * std::sin(phi[i]);
    }
    const Eigen::Vector3d ref = a.colPivHouseholderQr().solve(b);
    BodyTwist<double> t{};
    ASSERT_TRUE(htetro::forward_kinematics(g, phi, v, &t));
    EXPECT_NEAR(t.vx, ref(0), htetro_test::kDoubleRoundoff);
    EXPECT_NEAR(t.vy, ref(1), htetro_test::kDoubleRoundoff);
    EXPECT_NEAR(t.omega, ref(2), htetro_test::kDoubleRoundoff);
  }
}

TEST_P(ForwardKinematicsTest, FloatMatchesDouble) {
  const auto gd = htetro::shape_geometry<double>(GetParam(), 0.25);
  const auto gf = htetro::shape_geometry<float>(GetParam(), 0.25f);
  htetro_test::Rng rng(33);
  for (int n = 0; n < 200; ++n) {
    double phi[4], v[4];
    float phif[4], vf[4];
    for (int i = 0; i < 4; ++i) {
      phi[i] = rng.uniform(-M_PI, M_PI);
      v[i] = rng.uniform(-0.5, 0.5);
      phif[i] = static_cast<float>(phi[i]);
      vf[i] = static_cast<float>(v[i]);
    }
    BodyTwist<double> td{};
    BodyTwist<float> tf{};
    htetro::forward_kinematics(gd, phi, v, &td);
    htetro::forward_kinematics(gf, phif, vf, &tf);
    EXPECT_NEAR(tf.vx, td.vx, htetro_test::kFloatRoundoff);
    EXPECT_NEAR(tf.vy, td.vy, htetro_test::kFloatRoundoff);
    EXPECT_NEAR(tf.omega, td.omega, 1e-5);
  }
}

INSTANTIATE_TEST_SUITE_P(AllShapes, ForwardKinematicsTest, testing::ValuesIn(htetro_test::kAllShapes),
                         htetro_test::shape_name);

TEST(ForwardKinematics, WheelRatesToModuleSpeedAndYawRate) {
  // E1: v = r_w (wL + wR)/2, module yaw rate = r_w (wR - wL)/(2 d).
  EXPECT_NEAR(htetro::module_speed_from_wheels(10.0, 10.0, 0.035), 0.35, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(htetro::module_yaw_rate_from_wheels(-5.0, 5.0, 0.035, 0.08), 0.035 * 10 / 0.16,
              htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(htetro::module_speed_from_wheels(-5.0, 5.0, 0.035), 0.0, htetro_test::kDoubleRoundoff);
}

}  // namespace
