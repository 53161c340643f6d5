// PoseEstimator: latency-compensated fusion of odometry with localiser fixes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../support/tolerances.hpp"
#include "htetro_host/pose_estimator.hpp"

namespace {

using htetro::host::FusionConfig;
using htetro::host::Pose2;
using htetro::host::PoseEstimator;

// Straight line along x at 0.2 m/s; odometry reads 5 % short (wheel slip).
Pose2 truth(double t) {
  return {0.2 * t, 0.0, 0.0};
}
Pose2 odom(double t) {
  return {0.19 * t, 0.0, 0.0};
}

TEST(PoseEstimator, WithoutFixesItIsTheOdometry) {
  PoseEstimator e(FusionConfig{}, {1.0, 2.0, 0.5}, 0.0);
  e.add_odometry(0.0, {1.0, 2.0, 0.5});
  e.add_odometry(1.0, {1.3, 2.1, 0.6});
  const Pose2 p = e.estimate();
  EXPECT_NEAR(p.x, 1.3, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(p.y, 2.1, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(p.theta, 0.6, htetro_test::kDoubleRoundoff);
  EXPECT_GT(e.xy_std(), FusionConfig{}.start_xy_std);  // it grew with the travel
}

// A fix taken 150 ms ago is applied at its own time: the estimate moves by
// the correction at t_fix, and the odometry since is kept on top of it.
TEST(PoseEstimator, LateFixIsAppliedAtItsStampAndOdometryReplayed) {
  FusionConfig c;
  c.pose_xy_std = 1e-6;  // trust the fix completely: the estimate at t_fix = the fix
  PoseEstimator e(c, {0.0, 0.0, 0.0}, 0.0);
  for (int k = 0; k <= 100; ++k) e.add_odometry(0.01 * k, odom(0.01 * k));
  const double t_fix = 0.85;
  ASSERT_TRUE(e.add_fix(t_fix, truth(t_fix)));
  EXPECT_NEAR(e.estimate_at(t_fix).x, truth(t_fix).x, 1e-5);
  // now = 1.0: fix + odometry motion since the fix (0.19 * 0.15).
  EXPECT_NEAR(e.estimate().x, truth(t_fix).x + 0.19 * 0.15, 1e-5);
  // Not what applying the late fix as if it were current would give.
  EXPECT_GT(std::fabs(e.estimate().x - truth(t_fix).x), 0.02);
}

TEST(PoseEstimator, CorrectionIsARigidMotionInTheFixFrame) {
  FusionConfig c;
  c.pose_xy_std = 1e-6;
  c.pose_theta_std = 1e-6;
  c.gate_sigma = 0.0;
  PoseEstimator e(c, {0.0, 0.0, 0.0}, 0.0);
  e.add_odometry(0.0, {0.0, 0.0, 0.0});
  e.add_odometry(1.0, {1.0, 0.0, 0.0});
  e.add_odometry(2.0, {2.0, 0.0, 0.0});
  // The localiser says at t = 1 the robot was at (1, 0) heading +90 deg: the
  // metre driven since along odometry's x is along world y.
  ASSERT_TRUE(e.add_fix(1.0, {1.0, 0.0, M_PI / 2}));
  const Pose2 p = e.estimate();
  EXPECT_NEAR(p.x, 1.0, 1e-5);
  EXPECT_NEAR(p.y, 1.0, 1e-5);
  EXPECT_NEAR(p.theta, M_PI / 2, 1e-5);
}

TEST(PoseEstimator, GainsFollowTheStandardDeviations) {
  // Equal odometry and fix variance at the fix: half the innovation is taken.
  FusionConfig c;
  c.start_xy_std = 0.1;
  c.odom_xy_std = 0.0;
  c.pose_xy_std = 0.1;
  c.gate_sigma = 0.0;
  PoseEstimator e(c, {0.0, 0.0, 0.0}, 0.0);
  e.add_odometry(0.0, {0.0, 0.0, 0.0});
  e.add_odometry(1.0, {0.0, 0.0, 0.0});
  ASSERT_TRUE(e.add_fix(0.5, {0.2, -0.1, 0.0}));
  EXPECT_NEAR(e.estimate().x, 0.1, htetro_test::kDoubleAccumulated);
  EXPECT_NEAR(e.estimate().y, -0.05, htetro_test::kDoubleAccumulated);
  EXPECT_NEAR(e.xy_std(), 0.1 / std::sqrt(2.0), htetro_test::kDoubleAccumulated);  // the variance halved
}

TEST(PoseEstimator, NoisyFixesBeatBothSourcesAlone) {
  FusionConfig c;
  PoseEstimator e(c, {0.0, 0.0, 0.0}, 0.0);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.03);
  double se_fused = 0.0, se_fix = 0.0, se_odom = 0.0;
  int n = 0;
  for (int k = 0; k <= 3000; ++k) {  // 30 s at 100 Hz
    const double t = 0.01 * k;
    e.add_odometry(t, odom(t));
    if (k % 20 == 0 && t >= 0.15) {  // 5 Hz, 150 ms late
      const double tf = t - 0.15;
      const Pose2 z{truth(tf).x + noise(rng), noise(rng), 0.0};
      e.add_fix(tf, z);
      if (t > 5.0) {
        se_fix += std::pow(z.x - truth(tf).x, 2) + z.y * z.y;  // the newest fix, at its stamp
        ++n;
      }
    }
    if (t > 5.0 && k % 20 == 10) {
      const Pose2 p = e.estimate();
      se_fused += std::pow(p.x - truth(t).x, 2) + p.y * p.y;
      se_odom += std::pow(odom(t).x - truth(t).x, 2);
    }
  }
  const double rms_fused = std::sqrt(se_fused / n), rms_fix = std::sqrt(se_fix / n),
               rms_odom = std::sqrt(se_odom / n);
  std::printf("rms: fused %.4f m, fixes %.4f m, odometry %.4f m\n", rms_fused, rms_fix, rms_odom);
  EXPECT_LT(rms_fused, rms_fix);
  EXPECT_LT(rms_fused, rms_odom);
}

TEST(PoseEstimator, JumpIsGatedAndAPersistentOneAccepted) {
  FusionConfig c;
  PoseEstimator e(c, {0.0, 0.0, 0.0}, 0.0);
  for (int k = 0; k <= 200; ++k) {
    e.add_odometry(0.01 * k, {0.0, 0.0, 0.0});
    if (k % 20 == 0) {
      ASSERT_TRUE(e.add_fix(0.01 * k, {0.0, 0.0, 0.0}));
    }
  }
  EXPECT_FALSE(e.add_fix(2.0 + 1e-3, {0.6, 0.0, 0.0}));  // one 0.6 m jump: refused
  EXPECT_EQ(e.counts().gated, 1);
  EXPECT_NEAR(e.estimate().x, 0.0, htetro_test::kDoubleAccumulated);
  // The localiser insists (the estimate was wrong): after gate_reset refusals the next is taken.
  for (int i = 0; i < c.gate_reset - 1; ++i) EXPECT_FALSE(e.add_fix(2.0 + 0.001 * (i + 2), {0.6, 0.0, 0.0}));
  EXPECT_TRUE(e.add_fix(2.01, {0.6, 0.0, 0.0}));
  EXPECT_NEAR(e.estimate().x, 0.6, htetro_test::kDoubleAccumulated);
}

TEST(PoseEstimator, FixesOlderThanTheHistoryOrTheLastFixAreRefused) {
  FusionConfig c;
  PoseEstimator e(c, {0.0, 0.0, 0.0}, 0.0);
  for (int k = 0; k <= 300; ++k) e.add_odometry(0.01 * k, {0.0, 0.0, 0.0});
  EXPECT_FALSE(e.add_fix(3.0 - c.history - 0.1, {0.0, 0.0, 0.0}));
  EXPECT_TRUE(e.add_fix(2.5, {0.0, 0.0, 0.0}));
  EXPECT_FALSE(e.add_fix(2.5, {0.0, 0.0, 0.0}));
  EXPECT_FALSE(e.add_fix(2.4, {0.0, 0.0, 0.0}));
  EXPECT_FALSE(e.add_fix(2.6, {NAN, 0.0, 0.0}));
  EXPECT_EQ(e.counts().too_old, 4);
  EXPECT_EQ(e.counts().accepted, 1);
}

}  // namespace
