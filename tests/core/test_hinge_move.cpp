// hinge_move.hpp: module targets, wheel bound, rate profile and rate estimate
// during one hinge move.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "../support/tolerances.hpp"
#include "test_support.hpp"

using htetro::Vec2;

namespace {

constexpr double kPi = 3.14159265358979323846;

htetro::RobotParams<double> params() {
  return htetro::RobotParams<double>();
}

// Velocity of block b's steering axis when hinge k turns at omega_h, by a
// central difference of anchored_chain, expressed in block b's own frame.
Vec2<double> axis_velocity_fd(const double h[3], int k, int b, double omega_h, double l) {
  const double e = 1e-6;
  double hp[3] = {h[0], h[1], h[2]}, hm[3] = {h[0], h[1], h[2]};
  hp[k] += e;
  hm[k] -= e;
  const auto ap = htetro::anchored_chain(hp, l), am = htetro::anchored_chain(hm, l);
  const auto a = htetro::anchored_chain(h, l);
  const double vx = (ap.block[b].centre.x - am.block[b].centre.x) / (2 * e) * omega_h;
  const double vy = (ap.block[b].centre.y - am.block[b].centre.y) / (2 * e) * omega_h;
  const double c = std::cos(a.block[b].heading), s = std::sin(a.block[b].heading);
  return {c * vx + s * vy, -s * vx + c * vy};
}

struct ProfileRun {
  int ticks;
  double angle;
  double rate;
  double peak_rate;
  double peak_accel;
  bool overshoot;
};

ProfileRun run_profile(double distance, double dt, double rate_max, double accel) {
  ProfileRun r{0, 0, 0, 0, 0, false};
  for (r.ticks = 0; r.ticks < 100000; ++r.ticks) {
    const double w = htetro::hinge_rate_command(distance - r.angle, r.rate, dt, rate_max, accel);
    r.peak_accel = std::max(r.peak_accel, std::abs(w - r.rate) / dt);
    r.peak_rate = std::max(r.peak_rate, std::abs(w));
    r.rate = w;
    r.angle += w * dt;
    if ((distance - r.angle) * distance < -1e-12) r.overshoot = true;
    if (w == 0.0 && std::abs(distance - r.angle) < 1e-9) break;
    if (std::abs(w) < 1e-12 && std::abs(distance - r.angle) < 1e-9) break;
  }
  return r;
}

}  // namespace

TEST(HingeMove, MovingModulesSteerPerpendicularToTheLeverSoTheirLinesMeetAtTheHinge) {
  htetro_test::Rng rng(21);
  const auto p = params();
  for (int n = 0; n < 200; ++n) {
    const double h[3] = {rng.uniform(0, kPi), rng.uniform(0, kPi), rng.uniform(0, kPi)};
    const double beta_now[4] = {rng.uniform(-kPi, kPi), rng.uniform(-kPi, kPi), rng.uniform(-kPi, kPi),
                                rng.uniform(-kPi, kPi)};
    const auto a = htetro::anchored_chain(h, p.block_side);
    for (uint8_t k = 0; k < 3; ++k) {
      const auto c = htetro::hinge_move_command(h, k, 0.4, beta_now, p);
      EXPECT_EQ(c.moving, htetro::moving_blocks_mask(k));
      for (int i = 0; i < 4; ++i) {
        if (!((c.moving >> i) & 1)) continue;
        // Own frame: heading . lever = 0.
        EXPECT_NEAR(std::cos(c.beta_d[i]) * c.lever[i].x + std::sin(c.beta_d[i]) * c.lever[i].y, 0.0,
                    htetro_test::kDoubleRoundoff);
        // Block 2's frame: the normal line through the axis contains the hinge.
        const double phi = c.beta_d[i] + a.block[i].heading;
        const double dx = a.hinge[k].x - a.block[i].centre.x, dy = a.hinge[k].y - a.block[i].centre.y;
        EXPECT_NEAR(dx * std::cos(phi) + dy * std::sin(phi), 0.0, htetro_test::kDoubleRoundoff);
        // The lever is the real hinge-to-axis vector.
        EXPECT_NEAR(std::hypot(c.lever[i].x, c.lever[i].y), std::hypot(dx, dy), htetro_test::kDoubleRoundoff);
        // Of the two headings, the one nearer the current steering angle.
        EXPECT_LE(std::abs(htetro::sm::wrap_pi(c.beta_d[i] - beta_now[i])),
                  kPi / 2 + htetro::sm::deg(10.0) + 1e-12);
      }
    }
  }
}

TEST(HingeMove, ModuleVelocityIsTheRigidMotionOfTheMovingSide) {
  htetro_test::Rng rng(22);
  const auto p = params();
  for (int n = 0; n < 100; ++n) {
    const double h[3] = {rng.uniform(0, kPi), rng.uniform(0, kPi), rng.uniform(0, kPi)};
    const double beta_now[4] = {0, 0, 0, 0};
    const double omega_h = rng.uniform(-1, 1);
    for (uint8_t k = 0; k < 3; ++k) {
      const auto c = htetro::hinge_move_command(h, k, omega_h, beta_now, p);
      for (int i = 0; i < 4; ++i) {
        if (!((c.moving >> i) & 1)) continue;
        const Vec2<double> want = axis_velocity_fd(h, k, i, omega_h, p.block_side);
        EXPECT_NEAR(c.speed[i] * std::cos(c.beta_d[i]), want.x, 1e-8)
            << "hinge " << k + 1 << " module " << i + 1;
        EXPECT_NEAR(c.speed[i] * std::sin(c.beta_d[i]), want.y, 1e-8)
            << "hinge " << k + 1 << " module " << i + 1;
        EXPECT_NEAR(std::abs(c.speed[i]), std::abs(omega_h) * std::hypot(c.lever[i].x, c.lever[i].y),
                    htetro_test::kDoubleRoundoff);
        EXPECT_DOUBLE_EQ(c.block_rate[i], htetro::moving_side_sign(k) * omega_h);
      }
    }
  }
}

TEST(HingeMove, AnchoredModulesGetZeroAndHoldTheirAngle) {
  const auto p = params();
  const double h[3] = {0.3, 1.0, 2.0};
  const double beta_now[4] = {0.1, -0.2, 0.3, -0.4};
  for (uint8_t k = 0; k < 4; ++k) {  // k = 3: no hinge, everything anchored
    const auto c = htetro::hinge_move_command(h, k, 0.7, beta_now, p);
    for (int i = 0; i < 4; ++i) {
      if ((c.moving >> i) & 1) continue;
      EXPECT_EQ(c.speed[i], 0.0);
      EXPECT_EQ(c.left[i], 0.0);
      EXPECT_EQ(c.right[i], 0.0);
      EXPECT_EQ(c.block_rate[i], 0.0);
      EXPECT_DOUBLE_EQ(c.beta_d[i], beta_now[i]);
    }
    // Block 2 never moves.
    EXPECT_EQ((c.moving >> htetro::kAnchorBlock) & 1, 0);
  }
}

TEST(HingeMove, SteeringTargetDoesNotDependOnTheRateSoModulesSteerBeforeMoving) {
  const auto p = params();
  const double h[3] = {0.0, 0.5, 0.0};
  const double beta_now[4] = {0, 0, 0, 0};
  const auto c0 = htetro::hinge_move_command(h, 1, 0.0, beta_now, p);
  const auto cp = htetro::hinge_move_command(h, 1, 0.3, beta_now, p);
  const auto cn = htetro::hinge_move_command(h, 1, -0.3, beta_now, p);
  for (int i = 2; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(c0.beta_d[i], cp.beta_d[i]);
    EXPECT_DOUBLE_EQ(cn.beta_d[i], cp.beta_d[i]);
    EXPECT_EQ(c0.speed[i], 0.0);
    EXPECT_DOUBLE_EQ(cn.speed[i], -cp.speed[i]);
  }
  // Block 3 about hinge 2: the hinge is its upper-left corner, lever (l/2, -l/2),
  // heading perpendicular: 45 deg (or -135 deg).
  EXPECT_NEAR(htetro::sm::wrap_half_pi(cp.beta_d[2]), kPi / 4, htetro_test::kDoubleRoundoff);
}

TEST(HingeMove, WheelsFollowTheDifferentialModelAndStayWithinTheLimitAtTheRateBound) {
  const auto p = params();
  htetro_test::Rng rng(23);
  for (int n = 0; n < 100; ++n) {
    const double h[3] = {rng.uniform(0, kPi), rng.uniform(0, kPi), rng.uniform(0, kPi)};
    const double beta_now[4] = {0, 0, 0, 0};
    for (uint8_t k = 0; k < 3; ++k) {
      const double w_max = htetro::hinge_rate_limit(h, k, p, 100.0);
      ASSERT_GT(w_max, 0.0);
      double peak = 0;
      for (double sgn : {1.0, -1.0}) {
        const auto c = htetro::hinge_move_command(h, k, sgn * w_max, beta_now, p);
        for (int i = 0; i < 4; ++i) {
          if (!((c.moving >> i) & 1)) continue;
          EXPECT_NEAR(c.left[i], (c.speed[i] - p.wheel_to_centre * c.block_rate[i]) / p.wheel_radius,
                      htetro_test::kDoubleRoundoff);
          EXPECT_NEAR(c.right[i], (c.speed[i] + p.wheel_to_centre * c.block_rate[i]) / p.wheel_radius,
                      htetro_test::kDoubleRoundoff);
          peak = std::max({peak, std::abs(c.left[i]), std::abs(c.right[i])});
        }
      }
      EXPECT_LE(peak, p.wheel_rate_max * (1 + 1e-12));
      // The bound is tight: the worst wheel reaches the limit...
      EXPECT_GT(peak, p.wheel_rate_max * (1 - 1e-9)) << "hinge " << k + 1;
      // ...and 1 % more rate exceeds it.
      const auto over = htetro::hinge_move_command(h, k, 1.01 * w_max, beta_now, p);
      double peak_over = 0;
      for (int i = 0; i < 4; ++i)
        peak_over = std::max({peak_over, std::abs(over.left[i]), std::abs(over.right[i])});
      EXPECT_GT(peak_over, p.wheel_rate_max);
      // The cap applies.
      EXPECT_DOUBLE_EQ(htetro::hinge_rate_limit(h, k, p, 0.1), std::min(0.1, w_max));
    }
  }
}

TEST(HingeRateProfile, EndsOnTheTargetAtRestWithinTheRateAndAccelerationLimits) {
  const double accel = 0.5, rate_max = 0.6;
  for (double dt : {0.02, 0.01, 0.0333}) {
    for (double distance : {kPi, kPi / 2, -kPi / 2, 0.05, -1e-3, 1e-5}) {
      const ProfileRun r = run_profile(distance, dt, rate_max, accel);
      EXPECT_LT(r.ticks, 100000);
      EXPECT_NEAR(r.angle, distance, htetro_test::kDoubleAccumulated)
          << "dt " << dt << " distance " << distance;
      EXPECT_LT(std::abs(r.rate), 1e-9);
      EXPECT_LE(r.peak_rate, rate_max * (1 + 1e-12));
      EXPECT_LE(r.peak_accel, accel * (1 + 1e-9)) << "dt " << dt << " distance " << distance;
      EXPECT_FALSE(r.overshoot);
      // Close to the continuous trapezoid's duration (a few ticks more at most).
      const double d = std::abs(distance);
      const double t =
          d >= rate_max * rate_max / accel ? d / rate_max + rate_max / accel : 2 * std::sqrt(d / accel);
      EXPECT_LE(r.ticks * dt, t + 3 * dt) << "dt " << dt << " distance " << distance;
      EXPECT_GE(r.ticks * dt, t - 3 * dt) << "dt " << dt << " distance " << distance;
    }
  }
  // A long move reaches the cap.
  EXPECT_NEAR(run_profile(kPi, 0.02, rate_max, accel).peak_rate, rate_max, htetro_test::kDoubleRoundoff);
}

TEST(HingeRateProfile, ClosedLoopOnAMeasuredAngleRecoversFromASlowPlant) {
  // The hinge achieves only 80 % of the commanded rate, with a one-tick lag;
  // the loop closes on the true angle and still ends near the target.
  const double dt = 0.02, target = kPi / 2;
  double angle = 0, rate_cmd = 0, rate_true = 0;
  int t = 0;
  for (; t < 5000; ++t) {
    rate_cmd = htetro::hinge_rate_command(target - angle, rate_cmd, dt, 0.6, 0.5);
    angle += rate_true * dt;
    rate_true = 0.8 * rate_cmd;
    if (std::abs(target - angle) < 1e-4 && std::abs(rate_cmd) < 1e-3) break;
  }
  EXPECT_LT(t, 5000);
  EXPECT_NEAR(angle, target, 1e-3);
}

TEST(HingeRateProfile, BadInputsGiveZero) {
  EXPECT_EQ(htetro::hinge_rate_command(1.0, 0.0, 0.0, 0.6, 0.5), 0.0);
  EXPECT_EQ(htetro::hinge_rate_command(1.0, 0.0, 0.02, 0.0, 0.5), 0.0);
  EXPECT_EQ(htetro::hinge_rate_command(1.0, 0.0, 0.02, 0.6, -1.0), 0.0);
  EXPECT_EQ(htetro::hinge_rate_command(std::nan(""), 0.0, 0.02, 0.6, 0.5), 0.0);
  // From rest, the first tick accelerates by exactly a dt.
  EXPECT_DOUBLE_EQ(htetro::hinge_rate_command(1.0, 0.0, 0.02, 0.6, 0.5), 0.01);
  EXPECT_DOUBLE_EQ(htetro::hinge_rate_command(-1.0, 0.0, 0.02, 0.6, 0.5), -0.01);
}

TEST(HingeRateEstimate, RecoversTheRateFromTheCommandedWheels) {
  const auto p = params();
  htetro_test::Rng rng(24);
  for (int n = 0; n < 100; ++n) {
    const double h[3] = {rng.uniform(0, kPi), rng.uniform(0, kPi), rng.uniform(0, kPi)};
    const double beta_now[4] = {rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3),
                                rng.uniform(-3, 3)};
    const double omega_h = rng.uniform(-1, 1);
    for (uint8_t k = 0; k < 3; ++k) {
      const auto c = htetro::hinge_move_command(h, k, omega_h, beta_now, p);
      EXPECT_NEAR(htetro::estimate_hinge_rate(h, k, c.beta_d, c.left, c.right, p), omega_h,
                  htetro_test::kDoubleRoundoff);
    }
  }
}

TEST(HingeRateEstimate, IsTheLeastSquaresFitOfInconsistentVelocities) {
  // Two levers, |r1| = 1, |r2| = 2, velocities for block rates 1.0 and 0.5:
  // w = (1 * 1 + 2 * 2 * 0.5) / (1 + 4) = 0.6.
  const Vec2<double> lever[2] = {{1, 0}, {0, 2}};
  const Vec2<double> vel[2] = {{0, 1.0}, {-1.0, 0}};
  EXPECT_NEAR(htetro::block_rate_least_squares(lever, vel, 2), 0.6, htetro_test::kDoubleRoundoff);
  // A velocity along the lever carries no rate.
  const Vec2<double> radial[2] = {{3, 0}, {0, -1}};
  EXPECT_NEAR(htetro::block_rate_least_squares(lever, radial, 2), 0.0, htetro_test::kDoubleRoundoff);
  EXPECT_EQ(htetro::block_rate_least_squares(lever, vel, 0), 0.0);
  // Hinge 1 (block 1 turns by -h1): wheels of a block-1 rate +0.2 read as omega_h = -0.2.
  const auto p = params();
  const double h[3] = {0.4, 0, 0};
  const double beta[4] = {0, 0, 0, 0};
  const auto c = htetro::hinge_move_command(h, 0, -0.2, beta, p);
  EXPECT_NEAR(c.block_rate[0], 0.2, htetro_test::kDoubleOneRounding);
  EXPECT_NEAR(htetro::estimate_hinge_rate(h, 0, c.beta_d, c.left, c.right, p), -0.2,
              htetro_test::kDoubleRoundoff);
}
