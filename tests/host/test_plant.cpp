#include <gtest/gtest.h>

#include <cmath>

#include "../support/all_shapes.hpp"
#include "../support/tolerances.hpp"
#include "htetro_sim/plant.hpp"
#include "htetro_sim/rng.hpp"

using namespace htetro::host;
using htetro::Shape;

namespace {
constexpr double kFitTolerance = 1e-9;  // closed form vs QR, double precision [m/s, rad/s]
using htetro_test::kAllShapes;
}  // namespace

class PlantShapes : public ::testing::TestWithParam<Shape> {};

TEST_P(PlantShapes, CoreLeastSquaresMatchesEigenOnRandomModuleVelocities) {
  const auto g = htetro::shape_geometry<double>(GetParam(), 0.25);
  Rng r(11);
  for (int k = 0; k < 200; ++k) {
    std::array<double, 4> phi{}, v{};
    double phi_c[4], v_c[4];
    for (size_t i = 0; i < 4; ++i) {
      phi[i] = phi_c[i] = (r.uniform() * 2 - 1) * M_PI;
      v[i] = v_c[i] = (r.uniform() * 2 - 1) * 0.5;
    }
    htetro::BodyTwist<double> core{};
    ASSERT_TRUE(htetro::forward_kinematics(g, phi_c, v_c, &core));
    const htetro::BodyTwist<double> eig = fit_twist_eigen(g, phi, v);
    EXPECT_NEAR(core.vx, eig.vx, kFitTolerance);
    EXPECT_NEAR(core.vy, eig.vy, kFitTolerance);
    EXPECT_NEAR(core.omega, eig.omega, kFitTolerance);
  }
}

TEST_P(PlantShapes, ConsistentRotationHasNoSlipAndTurnsTheBody) {
  // Steer every module perpendicular to its axis about the centroid and drive
  // the wheels for a pure rotation at omega: the fit is exact, slip is zero.
  const htetro::RobotParams<double> p;
  MotorConfig m;
  m.time_constant = 0.0;
  m.accel_max = 0.0;
  Plant plant(GetParam(), p, m);
  const auto& g = plant.geometry();
  const double omega = 0.3;  // [rad/s]
  std::array<double, 4> beta{}, l{}, r{};
  for (size_t i = 0; i < 4; ++i) {
    const double phi = std::atan2(g.axis[i].x, -g.axis[i].y);  // heading of omega z x p_i
    beta[i] = phi - g.alpha[i];
    const double v = omega * std::hypot(g.axis[i].x, g.axis[i].y);
    // module world yaw rate must equal omega too: wR - wL = 2 d omega / r_w
    l[i] = (v - p.wheel_to_centre * omega) / p.wheel_radius;
    r[i] = (v + p.wheel_to_centre * omega) / p.wheel_radius;
  }
  plant.reset(Pose2{}, beta);
  plant.set_wheel_commands(l, r);
  for (int k = 0; k < 1000; ++k) plant.step(0.001);
  EXPECT_NEAR(plant.pose().theta, 0.3, 1e-6);
  EXPECT_NEAR(plant.pose().x, 0.0, 1e-6);
  EXPECT_NEAR(plant.pose().y, 0.0, 1e-6);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(std::hypot(plant.module(i).slip.x, plant.module(i).slip.y), 0.0,
                htetro_test::kDoubleAccumulated);
    EXPECT_NEAR(htetro::sm::wrap_pi(plant.beta(i) - beta[static_cast<size_t>(i)]), 0.0, 1e-6);
  }
}

TEST_P(PlantShapes, OneModuleAcrossTheOthersSlips) {
  const htetro::RobotParams<double> p;
  MotorConfig m;
  m.time_constant = 0.0;
  m.accel_max = 0.0;
  Plant plant(GetParam(), p, m);
  const auto& g = plant.geometry();
  std::array<double, 4> beta{}, w{};
  for (size_t i = 0; i < 4; ++i) {
    beta[i] = -g.alpha[i];  // all wheels along body x
    w[i] = 0.2 / p.wheel_radius;
  }
  beta[0] += M_PI / 2;  // module 1 drives along body y
  plant.reset(Pose2{}, beta);
  plant.set_wheel_commands(w, w);
  plant.step(0.001);
  EXPECT_GT(std::hypot(plant.module(0).slip.x, plant.module(0).slip.y), 0.05);
}

INSTANTIATE_TEST_SUITE_P(All, PlantShapes, ::testing::ValuesIn(kAllShapes),
                         [](const ::testing::TestParamInfo<Shape>& i) {
                           return std::string(1, htetro::shape_letter(i.param));
                         });

TEST(WheelMotor, FirstOrderLagReachesSixtyThreePercentAtTau) {
  MotorConfig c;
  c.time_constant = 0.06;
  c.accel_max = 0.0;
  WheelMotor w;
  w.set_command(10.0);
  for (int k = 0; k < 60; ++k) w.step(0.001, c);
  EXPECT_NEAR(w.rate(), 10.0 * (1 - std::exp(-1.0)), 1e-6);
}

TEST(WheelMotor, AccelerationAndRateLimits) {
  MotorConfig c;
  c.time_constant = 0.0;
  c.accel_max = 80.0;
  c.rate_max = 16.0;
  WheelMotor w;
  w.set_command(100.0);
  w.step(0.01, c);
  EXPECT_NEAR(w.rate(), 0.8, htetro_test::kDoubleRoundoff);  // 80 rad/s^2 * 10 ms
  for (int k = 0; k < 100; ++k) w.step(0.01, c);
  EXPECT_NEAR(w.rate(), 16.0, htetro_test::kDoubleRoundoff);
}
