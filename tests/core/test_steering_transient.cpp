#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../support/tolerances.hpp"
#include "test_support.hpp"

using htetro::BodyTwist;
using htetro::Shape;
using htetro::TransientMode;
using htetro::Vec2;

namespace {

constexpr double kDt = 0.02;  // 50 Hz

struct TransientRun {
  int arrival[4] = {-1, -1, -1, -1};  // first tick after which |err_i| stays < 1e-9
  double max_residual_m = 0;          // over the transient's lambda ticks
  double max_residual_rad = 0;
  int ticks[5] = {0, 0, 0, 0, 0};  // per TransientMode
  double max_rate = 0;
};

// Drives the steering of an ideal module set (beta integrates beta_dot
// exactly) from beta0 toward the fixed twist `target`.
TransientRun run_transient(Shape s, const double beta0[4], const BodyTwist<double>& target,
                           int max_ticks = 600) {
  const htetro::RobotParams<double> p;
  const auto g = htetro::shape_geometry<double>(s, p.block_side);
  htetro::SteeringTransient<double> tr;
  double beta[4] = {beta0[0], beta0[1], beta0[2], beta0[3]};
  TransientRun run;
  for (int k = 0; k < max_ticks; ++k) {
    htetro::ModuleTarget<double> tg[4];
    htetro::module_targets(target, g, beta, 1e-9, 0.0, tg);
    const auto out = tr.step(g, beta, tg, kDt, p);
    run.ticks[static_cast<int>(out.mode)]++;
    if (out.mode != TransientMode::Parallel && out.mode != TransientMode::Idle) {
      run.max_residual_m =
          std::max(run.max_residual_m, out.commanded.at_infinity ? 0.0 : out.commanded.residual_m);
      run.max_residual_rad = std::max(run.max_residual_rad, out.commanded.residual_rad);
    }
    for (int i = 0; i < 4; ++i) {
      run.max_rate = std::max(run.max_rate, std::fabs(out.beta_dot[i]));
      beta[i] += out.beta_dot[i] * kDt;
    }
    for (int i = 0; i < 4; ++i) {
      const double e = std::remainder(tg[i].beta_d - beta[i], M_PI);
      if (std::fabs(e) < 1e-9) {
        if (run.arrival[i] < 0) run.arrival[i] = k;
      } else {
        run.arrival[i] = -1;
      }
    }
  }
  return run;
}

// Steering angles that put every wheel perpendicular to (icr - p_i).
void betas_for_icr(Shape s, Vec2<double> icr, double beta[4]) {
  const auto g = htetro::shape_geometry<double>(s, 0.25);
  for (int i = 0; i < 4; ++i) {
    beta[i] = std::remainder(std::atan2(icr.x - g.axis[i].x, -(icr.y - g.axis[i].y)) - g.alpha[i], 2 * M_PI);
  }
}

class SteeringTransientTest : public testing::TestWithParam<Shape> {};

TEST_P(SteeringTransientTest, ParallelCaseKeepsAllHeadingsEqual) {
  const htetro::RobotParams<double> p;
  const auto g = htetro::shape_geometry<double>(GetParam(), p.block_side);
  double beta[4];
  for (int i = 0; i < 4; ++i) beta[i] = 0.2 - g.alpha[i];  // every wheel at 0.2 rad in F_b
  const BodyTwist<double> target{0.1, 0.15, 0.0};          // translation toward 56 deg
  htetro::SteeringTransient<double> tr;
  for (int k = 0; k < 200; ++k) {
    htetro::ModuleTarget<double> tg[4];
    htetro::module_targets(target, g, beta, 1e-9, 0.0, tg);
    const auto out = tr.step(g, beta, tg, kDt, p);
    ASSERT_EQ(out.mode, TransientMode::Parallel) << "tick " << k;
    for (int i = 0; i < 4; ++i) beta[i] += out.beta_dot[i] * kDt;
    for (int i = 1; i < 4; ++i) {
      EXPECT_NEAR(std::remainder(beta[i] + g.alpha[i] - beta[0] - g.alpha[0], M_PI), 0.0,
                  htetro_test::kDoubleRoundoff);
    }
  }
  EXPECT_NEAR(std::remainder(beta[1] - std::atan2(0.15, 0.1), M_PI), 0.0, 1e-6);
}

TEST_P(SteeringTransientTest, LambdaCaseEveryModuleArrivesOnTheSameTick) {
  htetro_test::Rng rng(51 + static_cast<int>(GetParam()));
  int transients = 0;
  for (int n = 0; n < 40; ++n) {
    const Vec2<double> c0{rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const Vec2<double> c1{rng.uniform(-3, 3), rng.uniform(-3, 3)};
    double beta0[4];
    betas_for_icr(GetParam(), c0, beta0);
    const auto target = htetro::twist_from_icr_point(c1, 0.2);
    const TransientRun r = run_transient(GetParam(), beta0, target);
    ASSERT_GE(r.arrival[0], 0) << "no arrival, transient " << n;
    for (int i = 1; i < 4; ++i)
      EXPECT_EQ(r.arrival[i], r.arrival[0]) << "module " << i + 1 << ", transient " << n;
    EXPECT_LE(r.max_rate, htetro::RobotParams<double>{}.steer_rate_max + 1e-12);
    if (r.arrival[0] > 1) ++transients;
  }
  EXPECT_GT(transients, 30);
}

TEST_P(SteeringTransientTest, FromStraightDrivingToATurnArrivesTogether) {
  // Start parallel (straight along +x), end concurrent: the paper's (c3) case.
  const auto g = htetro::shape_geometry<double>(GetParam(), 0.25);
  double beta0[4];
  for (int i = 0; i < 4; ++i) beta0[i] = std::remainder(0.05 - g.alpha[i], 2 * M_PI);
  const auto target = htetro::twist_from_icr_point(Vec2<double>{0.2, 1.5}, 0.2);
  const TransientRun r = run_transient(GetParam(), beta0, target);
  ASSERT_GT(r.arrival[0], 2);
  for (int i = 1; i < 4; ++i) EXPECT_EQ(r.arrival[i], r.arrival[0]);
}

INSTANTIATE_TEST_SUITE_P(AllShapes, SteeringTransientTest, testing::ValuesIn(htetro_test::kAllShapes),
                         htetro_test::shape_name);

// E6: measure, do not assume. For I (collinear modules on the body x axis)
// the lambda family keeps the normals exactly concurrent; for the other six
// it does not, and the figure is reported.
TEST(SteeringTransientConcurrency, ResidualIsZeroForIAndMeasuredForTheOthers) {
  std::printf(
      "lambda-rule non-concurrency over 200 random transients (ICRs 1.5-3 m to one side, 0.25 m blocks):\n");
  std::printf("  shape  max residual [m]  max residual [deg]  tan/cot/prop ticks\n");
  for (Shape s : htetro_test::kAllShapes) {
    htetro_test::Rng rng(61);
    double worst_m = 0, worst_rad = 0;
    int ticks[5] = {0, 0, 0, 0, 0};
    for (int n = 0; n < 200; ++n) {
      // ICRs off to one side of the I's line and staying there, so that the tan
      // frame applies to I (crossing the line turns wheels through 90 deg).
      const double side0 = (n % 2) ? 1 : -1, side1 = side0;
      const Vec2<double> c0{rng.uniform(-1, 1), side0 * rng.uniform(1.5, 3)};
      const Vec2<double> c1{rng.uniform(-1, 1), side1 * rng.uniform(1.5, 3)};
      double beta0[4];
      betas_for_icr(s, c0, beta0);
      const TransientRun r = run_transient(s, beta0, htetro::twist_from_icr_point(c1, 0.2), 300);
      worst_m = std::max(worst_m, r.max_residual_m);
      worst_rad = std::max(worst_rad, r.max_residual_rad);
      for (int m = 0; m < 5; ++m) ticks[m] += r.ticks[m];
    }
    std::printf("  %c      %.2e          %.3f               %d/%d/%d\n", htetro::shape_letter(s), worst_m,
                worst_rad * 180 / M_PI, ticks[2], ticks[3], ticks[4]);
    if (s == Shape::I) {
      EXPECT_EQ(ticks[3] + ticks[4], 0) << "I stayed in the tan frame";
      EXPECT_LT(worst_m, 1e-9);
      EXPECT_LT(worst_rad, 1e-9);
    } else {
      EXPECT_GT(worst_m, 1e-4) << "the lambda rule is not exact for " << htetro::shape_letter(s);
    }
  }
}

TEST(SteeringTransientLambda, MatchesTheCorrectedTangentAdditionFormula) {
  // Target: straight along +x (tan phi_d = 0), start concurrent. Rule (*) is
  // then (c2): tan(phi_i') = lambda tan(phi_i), and lambda must equal E7's
  //   (1 + tan(b+) / tan(b_init + a)) / (1 - tan(b_init + a) tan(b+))
  // evaluated for the reference module with its step b+.
  const htetro::RobotParams<double> p;
  const auto g = htetro::shape_geometry<double>(Shape::O, p.block_side);
  double beta[4];
  betas_for_icr(Shape::O, Vec2<double>{0.4, 1.2}, beta);
  htetro::ModuleTarget<double> tg[4];
  htetro::module_targets(BodyTwist<double>{0.2, 0.0, 0.0}, g, beta, 1e-9, 0.0, tg);
  htetro::SteeringTransient<double> tr;
  const auto out = tr.step(g, beta, tg, kDt, p);
  ASSERT_EQ(out.mode, TransientMode::LambdaTan);
  const int m = out.reference;
  const double phi_m = beta[m] + g.alpha[m];
  const double bplus = out.beta_dot[m] * kDt;
  const double t0 = std::tan(phi_m), tb = std::tan(bplus);
  const double lambda_e7 = (1 + tb / t0) / (1 - t0 * tb);
  EXPECT_NEAR(lambda_e7, 1 - out.progress, htetro_test::kDoubleRoundoff);
  for (int i = 0; i < 4; ++i) {
    const double phi = beta[i] + g.alpha[i];
    EXPECT_NEAR(std::tan(phi + out.beta_dot[i] * kDt), lambda_e7 * std::tan(phi),
                htetro_test::kDoubleAccumulated)
        << "module " << i + 1;
  }
  // The paper's printed denominator (1 - tan b+) gives a different lambda.
  EXPECT_GT(std::fabs((1 + tb / t0) / (1 - tb) - lambda_e7), 1e-4);
}

}  // namespace
