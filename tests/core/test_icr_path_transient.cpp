// ICR-path transients (icr_path_transient.hpp): properties over random
// transients for all seven shapes, between ICRs anywhere, at infinity and
// next to a module: every commanded set concurrent (<= 1 mm), the steering
// rate limit respected, the flip chosen once, every module arriving.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../support/tolerances.hpp"
#include "test_support.hpp"

using htetro::BodyTwist;
using htetro::Shape;
using htetro::Vec2;

namespace {

constexpr double kDt = 0.02;  // 50 Hz

enum class IcrKind { Finite, Infinity, NearModule, InPlace };

/// A random twist (0.2 m/s or 0.8 rad/s scale) whose ICR is of the given kind.
BodyTwist<double> random_twist(htetro_test::Rng& rng, const htetro::ShapeGeometry<double>& g, IcrKind kind) {
  switch (kind) {
    case IcrKind::Infinity: {
      const double a = rng.uniform(-M_PI, M_PI);
      return {0.2 * std::cos(a), 0.2 * std::sin(a), 0.0};
    }
    case IcrKind::InPlace:
      return {0.0, 0.0, rng.uniform(0, 1) < 0.5 ? -0.8 : 0.8};
    case IcrKind::NearModule: {
      const int m = static_cast<int>(rng.uniform(0, 4)) % 4;
      const double r = rng.uniform(0.002, 0.03), a = rng.uniform(-M_PI, M_PI);
      const Vec2<double> c{g.axis[m].x + r * std::cos(a), g.axis[m].y + r * std::sin(a)};
      return htetro::twist_from_icr_point(c, rng.uniform(0, 1) < 0.5 ? -0.8 : 0.8);
    }
    case IcrKind::Finite:
    default: {
      const Vec2<double> c{rng.uniform(-3, 3), rng.uniform(-3, 3)};
      return htetro::twist_from_icr_point(c, rng.uniform(0, 1) < 0.5 ? -0.2 : 0.2);
    }
  }
}

/// Steering angles that put each wheel on the line of its axis velocity
/// under t, each module pointing forward or backward at random.
void betas_for_twist(htetro_test::Rng& rng, const htetro::ShapeGeometry<double>& g,
                     const BodyTwist<double>& t, double beta[4]) {
  for (int i = 0; i < 4; ++i) {
    const Vec2<double> u = htetro::point_velocity(t, g.axis[i]);
    const double flip = rng.uniform(0, 1) < 0.5 ? M_PI : 0.0;
    beta[i] = std::remainder(std::atan2(u.y, u.x) + flip - g.alpha[i], 2 * M_PI);
  }
}

struct Stats {
  double worst_m = 0;     // max LS distance of a commanded set's normals from their ICR [m]
  double worst_sin = 0;   // max |sin| between a commanded line and the commanded ICR's line
  double worst_rate = 0;  // max |beta_dot| [rad/s]
  int flip_changes = 0;   // drive-direction changes of a module within a transient
                          // (not counting the ICR passing over its axis)
  int restarts = 0;       // transients started beyond the first
  int not_arrived = 0;
  int transients = 0;
  double longest = 0;  // [s]
};

void run_one(Shape s, IcrKind from, IcrKind to, htetro_test::Rng& rng, Stats* st) {
  htetro::RobotParams<double> p;
  p.transient_mode = 1;
  const auto g = htetro::shape_geometry<double>(s, p.block_side);
  const BodyTwist<double> t0 = random_twist(rng, g, from), t1 = random_twist(rng, g, to);
  double beta[4];
  betas_for_twist(rng, g, t0, beta);
  htetro::IcrPathTransient<double> tr;
  int drive_sign[4] = {0, 0, 0, 0};
  bool arrived = false;
  int k = 0;
  for (; k < 1500 && !arrived; ++k) {
    htetro::TransientOutput<double> out;
    htetro::ModuleTarget<double> tg[4];
    BodyTwist<double> exec;
    double speed[4];
    tr.step(t1, g, beta, kDt, p, &out, tg, &exec, speed);
    ASSERT_EQ(out.mode, htetro::TransientMode::IcrPath);
    double phi_next[4];
    bool all[4] = {true, true, true, true};
    const htetro::Vec3<double> x = tr.commanded_icr();
    const BodyTwist<double> unit{x.x, x.y, x.z / p.block_side};
    for (int i = 0; i < 4; ++i) {
      st->worst_rate = std::max(st->worst_rate, std::fabs(out.beta_dot[i]));
      beta[i] += out.beta_dot[i] * kDt;
      phi_next[i] = beta[i] + g.alpha[i];
      // The commanded line against the line the commanded ICR asks for.
      const Vec2<double> u = htetro::point_velocity(unit, g.axis[i]);
      const double un = std::hypot(u.x, u.y);
      if (un > 1e-3) {
        const double c = std::cos(phi_next[i]), sn = std::sin(phi_next[i]);
        st->worst_sin = std::max(st->worst_sin, std::fabs(c * u.y - sn * u.x) / un);
      }
      // The drive direction, away from the ICR: within 5 cm of it (un <
      // 0.2 |X_z|) a module the ICR passes over reverses on the same line.
      if (un > 1e-3 + 0.2 * std::fabs(x.z)) {
        const double c = std::cos(phi_next[i]), sn = std::sin(phi_next[i]);
        const int sign = c * u.x + sn * u.y >= 0 ? 1 : -1;
        if (drive_sign[i] != 0 && sign != drive_sign[i]) ++st->flip_changes;
        drive_sign[i] = sign;
      } else {
        drive_sign[i] = 0;
      }
    }
    const auto conc = htetro::normals_concurrency(g, phi_next, all, 0.0);
    if (!conc.at_infinity) st->worst_m = std::max(st->worst_m, conc.residual_m);
    arrived = out.progress >= 1.0;
    for (int i = 0; i < 4 && arrived; ++i) {
      if (tg[i].moving && std::fabs(std::remainder(tg[i].beta_d - beta[i], M_PI)) > 1e-9) arrived = false;
    }
  }
  st->restarts += static_cast<int>(tr.transients_started()) - 1;
  if (!arrived) ++st->not_arrived;
  ++st->transients;
  st->longest = std::max(st->longest, k * kDt);
}

class IcrPathTransientTest : public testing::TestWithParam<Shape> {};

TEST_P(IcrPathTransientTest, EveryCommandedSetIsConcurrentWithinTheRateLimitAndTheFlipIsChosenOnce) {
  const IcrKind kinds[4] = {IcrKind::Finite, IcrKind::Infinity, IcrKind::NearModule, IcrKind::InPlace};
  const char* names[4] = {"finite", "infinity", "near a module", "in place"};
  const double rate_max = htetro::RobotParams<double>{}.steer_rate_max;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      htetro_test::Rng rng(static_cast<uint64_t>(1000 + 17 * static_cast<int>(GetParam()) + 4 * a + b));
      Stats st;
      for (int n = 0; n < 25; ++n) run_one(GetParam(), kinds[a], kinds[b], rng, &st);
      SCOPED_TRACE(std::string(names[a]) + " -> " + names[b]);
      EXPECT_LE(st.worst_m, 1e-3);
      EXPECT_LE(st.worst_sin, 1e-9);
      EXPECT_LE(st.worst_rate, rate_max * (1 + 1e-12));
      // Shape I's collinear modules, lines all along their common normal,
      // leave a family of start ICRs on that axis with the same lines; the
      // fit may move the start along it past a module, which reverses that
      // module on its unchanged line (seen once in 400 transients). The six
      // other shapes have no such family.
      EXPECT_LE(st.flip_changes, GetParam() == Shape::I ? 1 : 0);
      EXPECT_EQ(st.restarts, 0);
      EXPECT_EQ(st.not_arrived, 0);
    }
  }
}

TEST_P(IcrPathTransientTest, FloatControllerCommandsConcurrentSetsWithinOneMillimetre) {
  // The float build: ModuleController<float> with transient_mode = 1 (the
  // firmware runs the fixed-point port, tests/firmware/test_core_icr_path.cpp),
  // ideal steering, random finite ICRs.
  htetro::RobotParams<float> p;
  p.transient_mode = 1.0f;
  htetro::ModuleController<float> mc;
  mc.set_params(p);
  mc.set_shape(GetParam());
  const auto gd = htetro::shape_geometry<double>(GetParam(), 0.25);
  htetro_test::Rng rng(77 + static_cast<int>(GetParam()));
  double worst = 0, worst_rate = 0;
  for (int n = 0; n < 40; ++n) {
    double b0[4];
    betas_for_twist(rng, gd, random_twist(rng, gd, IcrKind::Finite), b0);
    float beta[4] = {static_cast<float>(b0[0]), static_cast<float>(b0[1]), static_cast<float>(b0[2]),
                     static_cast<float>(b0[3])};
    const BodyTwist<double> t1 = random_twist(rng, gd, n % 2 ? IcrKind::Finite : IcrKind::Infinity);
    mc.reset();
    for (int k = 0; k < 200; ++k) {
      const auto out = mc.step(BodyTwist<float>{static_cast<float>(t1.vx), static_cast<float>(t1.vy),
                                                static_cast<float>(t1.omega)},
                               beta, static_cast<float>(kDt));
      double phi[4];
      bool all[4] = {true, true, true, true};
      for (int i = 0; i < 4; ++i) {
        worst_rate = std::max(worst_rate, static_cast<double>(std::fabs(out.transient.beta_dot[i])));
        beta[i] += out.transient.beta_dot[i] * static_cast<float>(kDt);
        phi[i] = static_cast<double>(beta[i]) + gd.alpha[i];
      }
      const auto c = htetro::normals_concurrency(gd, phi, all, 0.0);
      if (!c.at_infinity && std::hypot(c.icr.x, c.icr.y) < 50) worst = std::max(worst, c.residual_m);
    }
  }
  EXPECT_LE(worst, 1e-3);
  EXPECT_LE(worst_rate, 3.0 * (1 + 1e-6));
}

INSTANTIATE_TEST_SUITE_P(AllShapes, IcrPathTransientTest, testing::ValuesIn(htetro_test::kAllShapes),
                         htetro_test::shape_name);

/// One transient with steering that lags its command (the firmware's wheel
/// slew limit: the realised rate moves toward the commanded one by at most
/// accel dt per tick) from misaligned start angles (each module off its
/// line by up to +-0.09 rad). Every commanded set of DRIVING modules (speed
/// != 0) must be concurrent; rates within the limit.
void run_lagging(Shape s, IcrKind from, IcrKind to, htetro_test::Rng& rng, Stats* st, int* waits) {
  htetro::RobotParams<double> p;
  p.transient_mode = 1;
  htetro::ModuleController<double> mc;
  mc.set_params(p);
  mc.set_shape(s);
  const auto g = mc.geometry();
  const BodyTwist<double> t0 = random_twist(rng, g, from), t1 = random_twist(rng, g, to);
  double beta[4], rate[4] = {0, 0, 0, 0};
  betas_for_twist(rng, g, t0, beta);
  for (double& b : beta) b += rng.uniform(-0.09, 0.09);
  const double accel = 65.0;  // [rad/s^2]: 150 rad/s^2 of wheel slew, r_w / d = 0.4375
  bool arrived = false;
  for (int k = 0; k < 1500 && !arrived; ++k) {
    const auto out = mc.step(t1, beta, kDt);
    double phi_next[4];
    bool driving[4];
    for (int i = 0; i < 4; ++i) {
      st->worst_rate = std::max(st->worst_rate, std::fabs(out.transient.beta_dot[i]));
      phi_next[i] = beta[i] + out.transient.beta_dot[i] * kDt + g.alpha[i];
      driving[i] = out.speed[i] != 0.0;
      const double dr = std::max(-accel * kDt, std::min(accel * kDt, out.transient.beta_dot[i] - rate[i]));
      rate[i] += dr;
      beta[i] += rate[i] * kDt;
    }
    const auto conc = htetro::normals_concurrency(g, phi_next, driving, 0.0);
    if (!conc.at_infinity) st->worst_m = std::max(st->worst_m, conc.residual_m);
    arrived = out.transient.progress >= 1.0;
    for (int i = 0; i < 4 && arrived; ++i) {
      if (out.target[i].moving && std::fabs(std::remainder(out.target[i].beta_d - beta[i], M_PI)) > 1e-3) {
        arrived = false;
      }
    }
  }
  *waits = static_cast<int>(mc.icr_path().infeasible_ticks());
  if (!arrived) ++st->not_arrived;
  ++st->transients;
}

TEST_P(IcrPathTransientTest, LaggingMisalignedSteeringNeverDrivesANonConcurrentSet) {
  const IcrKind kinds[4] = {IcrKind::Finite, IcrKind::Infinity, IcrKind::NearModule, IcrKind::InPlace};
  const char* names[4] = {"finite", "infinity", "near a module", "in place"};
  const double rate_max = htetro::RobotParams<double>{}.steer_rate_max;
  int waited = 0;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      htetro_test::Rng rng(static_cast<uint64_t>(5000 + 17 * static_cast<int>(GetParam()) + 4 * a + b));
      Stats st;
      for (int n = 0; n < 25; ++n) {
        int w = 0;
        run_lagging(GetParam(), kinds[a], kinds[b], rng, &st, &w);
        waited += w;
      }
      SCOPED_TRACE(std::string(names[a]) + " -> " + names[b]);
      EXPECT_LE(st.worst_m, 1e-3);
      EXPECT_LE(st.worst_rate, rate_max * (1 + 1e-12));
      // Arrival under lag is not asserted: shape I turning in place (its
      // module 1 0.4 mm from the centroid) can chase its line forever, the
      // measured fit moving the ICR as that module turns (README, "Steering
      // transients"). Every other shape and case arrives.
      if (GetParam() != Shape::I) {
        EXPECT_EQ(st.not_arrived, 0);
      }
    }
  }
  // The misaligned starts do need waiting somewhere: the case is exercised.
  EXPECT_GT(waited, 0);
}

TEST(IcrPathTransient, DrivesThePathTwistAndReachesTheCommand) {
  // From straight driving along +x to a turn about (0, 1.5): the body keeps
  // moving during the transient and ends on exactly the commanded twist.
  htetro::RobotParams<double> p;
  p.transient_mode = 1;
  htetro::ModuleController<double> mc;
  mc.set_params(p);
  mc.set_shape(Shape::O);
  double beta[4];
  const auto g = mc.geometry();
  for (int i = 0; i < 4; ++i) beta[i] = -g.alpha[i];
  const BodyTwist<double> target = htetro::twist_from_icr_point(Vec2<double>{0.0, 1.5}, 0.15);
  double min_speed = 1e9;
  htetro::ModuleCommand<double> out{};
  for (int k = 0; k < 100; ++k) {
    out = mc.step(target, beta, kDt);
    min_speed = std::min(min_speed, std::hypot(out.executed.vx, out.executed.vy));
    for (int i = 0; i < 4; ++i) beta[i] += out.transient.beta_dot[i] * kDt;
  }
  EXPECT_GT(min_speed, 0.1);  // cos(remaining arc) keeps most of the 0.225 m/s
  EXPECT_NEAR(out.executed.vx, target.vx, htetro_test::kDoubleAccumulated);
  EXPECT_NEAR(out.executed.vy, target.vy, htetro_test::kDoubleAccumulated);
  EXPECT_NEAR(out.executed.omega, target.omega, htetro_test::kDoubleAccumulated);
  EXPECT_EQ(mc.icr_path().transients_started(), 1u);
}

TEST(IcrPathTransient, AModuleBeyondItsBrakingStepButWithinTheRateLimitDoesNotStopTheBody) {
  // Driving straight along +x at the slew's wheel rates (a 6 rad/s step),
  // one module off its line by 0.8 of steer_rate_max dt: the measured
  // lines' ICR is then farther than the braking-bounded step (0.2 of the
  // rate limit's: their target lines are on them) from the other modules'
  // lines, but within the rate limit. The tick must not wait (within the
  // slew a wait keeps propulsion on lines that are not concurrent); it
  // drives a concurrent set within the slew and the rate limit.
  htetro::RobotParams<double> p;
  p.transient_mode = 1;
  const auto g = htetro::shape_geometry<double>(Shape::T, p.block_side);
  const double step_max = p.steer_rate_max * kDt;
  double beta[4];
  for (int i = 0; i < 4; ++i) beta[i] = -g.alpha[i];
  beta[1] += 0.8 * step_max;
  const BodyTwist<double> cmd{0.2, 0.0, 0.0};
  htetro::WheelSlew<double> slew;
  for (int i = 0; i < 4; ++i) slew.left[i] = slew.right[i] = cmd.vx / p.wheel_radius;
  slew.step = 6.0;
  htetro::IcrPathTransient<double> path;
  htetro::TransientOutput<double> out;
  htetro::ModuleTarget<double> target[4];
  BodyTwist<double> executed;
  double speed[4];
  htetro::WheelRates<double> wheels;
  path.step(cmd, g, beta, kDt, p, &slew, &out, target, &executed, speed, &wheels);
  EXPECT_EQ(path.slew_waits(), 0u);
  EXPECT_EQ(path.infeasible_ticks(), 0u);
  EXPECT_GT(executed.vx, 0.1);
  EXPECT_LE(out.commanded.residual_m, 1e-3);
  for (int i = 0; i < 4; ++i) {
    EXPECT_LE(std::fabs(wheels.left[i] - slew.left[i]), slew.step);
    EXPECT_LE(std::fabs(wheels.right[i] - slew.right[i]), slew.step);
    EXPECT_LE(std::fabs(out.beta_dot[i]), p.steer_rate_max * (1.0 + 1e-12));
  }
}

TEST(IcrPathTransient, TheLambdaRuleStaysTheDefault) {
  const htetro::RobotParams<double> p;
  EXPECT_FALSE(htetro::transient_mode_is_icr_path(p));
  htetro::ModuleController<double> mc;
  double beta[4] = {0, 0, 0, 0};
  const auto out = mc.step(BodyTwist<double>{0.1, 0.0, 0.3}, beta, kDt);
  EXPECT_NE(out.transient.mode, htetro::TransientMode::IcrPath);
}

}  // namespace
