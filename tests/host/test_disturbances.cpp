// Each effect of the hardware-like disturbance model (sim_config.hpp) shows
// its measurable signature; the steering calibration removes the encoder
// mounting offset; the profiles and the sweep's scaling.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/tolerances.hpp"
#include "htetro_sim/plant.hpp"
#include "htetro_sim/sensors.hpp"
#include "htetro_sim/sim_robot.hpp"

using namespace htetro::host;
using htetro::Shape;

namespace {

constexpr double kDt = 0.001;
constexpr double kDeg = M_PI / 180.0;
constexpr double kLsb = 2.0 * M_PI / 4096.0;  // AMT20x count [rad]

/// Every effect off (profile ideal), motors instant.
SimConfig quiet() {
  SimConfig c = SimConfig::ideal();
  return c;
}

/// Plant in `shape` at rest, every wheel along body x at `speed` [m/s].
Plant straight_plant(Shape shape, const SimConfig& c, double speed) {
  const htetro::RobotParams<double> p;
  Plant plant(shape, p, c);
  std::array<double, 4> beta{}, w{};
  for (size_t i = 0; i < 4; ++i) {
    beta[i] = -plant.geometry().alpha[i];
    w[i] = speed / p.wheel_radius;
  }
  plant.reset(Pose2{}, beta);
  plant.set_wheel_commands(w, w);
  return plant;
}

double norm(const htetro::Vec2<double>& v) {
  return std::hypot(v.x, v.y);
}

}  // namespace

TEST(Traction, FactorPointNineMakesThatModuleTenPercentSlow) {
  SimConfig c = quiet();
  c.traction.factor = {1.0, 0.9, 1.0, 1.0};
  Plant plant = straight_plant(Shape::O, c, 0.2);
  plant.step(kDt);
  EXPECT_NEAR(plant.module(0).speed, 0.2, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(plant.module(1).speed, 0.18, htetro_test::kDoubleRoundoff);
  EXPECT_GT(norm(plant.module(1).slip), 0.01);  // the body goes at the others' pace: module 2 slips
}

TEST(Traction, SlipNoiseHasItsSigmaAndCorrelationTime) {
  SimConfig c = quiet();
  c.traction.slip_noise = 0.05;
  c.traction.slip_noise_time = 0.2;
  Plant plant = straight_plant(Shape::I, c, 0.0);
  const long n = 400000;  // 400 s, 2000 correlation times
  double s2 = 0.0, lag = 0.0;
  std::vector<double> x(static_cast<size_t>(n));
  for (long k = 0; k < n; ++k) {
    plant.step(kDt);
    x[static_cast<size_t>(k)] = plant.traction(2) - 1.0;
    s2 += x[static_cast<size_t>(k)] * x[static_cast<size_t>(k)];
  }
  const long tau_steps = 200;
  for (long k = tau_steps; k < n; ++k)
    lag += x[static_cast<size_t>(k)] * x[static_cast<size_t>(k - tau_steps)];
  const double var = s2 / static_cast<double>(n);
  EXPECT_NEAR(std::sqrt(var), 0.05, 0.005);
  EXPECT_NEAR(lag / static_cast<double>(n - tau_steps) / var, std::exp(-1.0), 0.08);  // OU: e^-1 at tau
}

TEST(Skid, BelowTheFrictionLimitTheFitIsUnchangedAboveItTheModuleSlides) {
  // Module 1 of O turned 90 deg against the others: it pushes sideways.
  const auto crossed = [](double mu) {
    SimConfig c = quiet();
    c.traction.mu = mu;
    Plant plant = straight_plant(Shape::O, c, 0.2);
    std::array<double, 4> beta{};
    for (size_t i = 0; i < 4; ++i) beta[i] = -plant.geometry().alpha[i];
    beta[0] += M_PI / 2;
    plant.reset(Pose2{}, beta);  // (reset stops the wheels)
    const std::array<double, 4> w = {0.2 / 0.035, 0.2 / 0.035, 0.2 / 0.035, 0.2 / 0.035};
    plant.set_wheel_commands(w, w);
    plant.step(kDt);
    return plant;
  };
  const Plant free = crossed(0.0);
  const double slip0 = norm(free.module(0).slip);  // LS fit: 0.15 m/s for this case
  // Limit above the slip: identical to no limit.
  const double mu_high = 1.2 * slip0 * 750.0 / 14.7;
  const Plant high = crossed(mu_high);
  EXPECT_GT(high.skid_threshold(), slip0);
  EXPECT_NEAR(high.twist().vx, free.twist().vx, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(high.twist().vy, free.twist().vy, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(high.twist().omega, free.twist().omega, htetro_test::kDoubleRoundoff);
  // Limit below: the module slides, its force capped at mu N; the body
  // follows the three others (vy of the body closer to 0).
  const Plant low = crossed(0.3 * mu_high);
  EXPECT_LT(low.skid_threshold(), slip0);
  EXPECT_GT(norm(low.module(0).slip), slip0 + 0.01);
  EXPECT_LT(std::fabs(low.twist().vy), 0.5 * std::fabs(free.twist().vy));
  // The others stay below the limit.
  for (int i = 1; i < 4; ++i) EXPECT_LT(norm(low.module(i).slip), low.skid_threshold() + 1e-9);
}

TEST(Geometry, RightLeftRadiusDifferenceTurnsAStraightDrivingModule) {
  SimConfig c = quiet();
  c.geometry.wheel_radius_lr = {0.0, 0.0, 0.02, 0.0};
  c.geometry.wheel_radius_scale = {1.0, 1.0, 1.0, 1.05};
  Plant plant = straight_plant(Shape::I, c, 0.2);
  plant.step(kDt);
  const htetro::RobotParams<double> p;
  const double w = 0.2 / p.wheel_radius;
  EXPECT_NEAR(plant.module(2).yaw_rate, p.wheel_radius * 0.02 * w / (2.0 * p.wheel_to_centre),
              htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(plant.module(0).yaw_rate, 0.0, htetro_test::kDoubleOneRounding);
  EXPECT_NEAR(plant.module(3).speed, 0.21, htetro_test::kDoubleRoundoff);
}

TEST(Geometry, BlockSideScaleStretchesTheTrueBody) {
  SimConfig c = quiet();
  c.geometry.block_side_scale = 1.02;
  const htetro::RobotParams<double> p;
  const Plant scaled(Shape::I, p, c), nominal(Shape::I, p, quiet());
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(scaled.geometry().axis[i].x, 1.02 * nominal.geometry().axis[i].x,
                htetro_test::kDoubleRoundoff);
    EXPECT_NEAR(scaled.geometry().axis[i].y, 1.02 * nominal.geometry().axis[i].y,
                htetro_test::kDoubleRoundoff);
  }
  EXPECT_DOUBLE_EQ(scaled.params().block_side, p.block_side);  // the controller's value
}

TEST(Battery, SagLowersTheReachableWheelRateOverTheRun) {
  SimConfig c = quiet();
  c.motor.battery_sag = 0.1;                                // 10 % per minute
  Plant plant = straight_plant(Shape::O, c, 20.0 * 0.035);  // command 20 rad/s > rate_max 16
  plant.step(kDt);
  EXPECT_NEAR(plant.left(0).rate(), 16.0, htetro_test::kDoubleRoundoff);  // full battery at t = 0
  for (int k = 1; k < 30000; ++k) plant.step(kDt);
  EXPECT_NEAR(plant.time(), 30.0, 1e-6);
  EXPECT_NEAR(plant.rate_limit(), 16.0 * 0.95, htetro_test::kDoubleAccumulated);   // 30 s: 5 % lost
  EXPECT_NEAR(plant.left(0).rate(), 16.0 * 0.95, 16.0 * 0.1 * kDt / 60.0 + 1e-9);  // the limit one step ago
}

TEST(HingePlay, ALockedHingeMovesWithinItsPlayAndStopsThere) {
  SimConfig c = quiet();
  c.hinge.play = 0.5 * kDeg;
  const htetro::RobotParams<double> p;
  Plant plant(Shape::I, p, c);
  // Module 4 (the chain's end) drives sideways, the others stand: it bends hinge 3.
  std::array<double, 4> beta{}, l{}, r{};
  for (size_t i = 0; i < 4; ++i) beta[i] = -plant.geometry().alpha[i];
  beta[3] += M_PI / 2;
  plant.reset(Pose2{}, beta);
  l[3] = r[3] = 0.05 / p.wheel_radius;
  plant.set_wheel_commands(l, r);
  double dev_max = 0.0;
  for (int k = 0; k < 2000; ++k) {
    plant.step(kDt);
    for (int h = 0; h < 3; ++h)
      dev_max = std::max(dev_max, std::fabs(plant.hinge(h) - plant.hinge_lock_angle(h)));
  }
  EXPECT_NEAR(std::fabs(plant.hinge(2) - plant.hinge_lock_angle(2)), 0.5 * kDeg,
              htetro_test::kDoubleRoundoff);  // at its stop
  EXPECT_LE(dev_max, 0.5 * kDeg + 1e-12);
  // Held at the stop, the rigid fast path takes over (the KKT check).
  EXPECT_LT(plant.articulated_steps(), 1000u);
  // No play: the hinges do not move and the fast path runs every step.
  Plant rigid(Shape::I, p, quiet());
  rigid.reset(Pose2{}, beta);
  rigid.set_wheel_commands(l, r);
  for (int k = 0; k < 2000; ++k) rigid.step(kDt);
  for (int h = 0; h < 3; ++h) EXPECT_EQ(rigid.hinge(h), rigid.hinge_lock_angle(h));
  EXPECT_EQ(rigid.articulated_steps(), 0u);
}

TEST(Encoder, MountOffsetShiftsTheReading) {
  EncoderConfig c;
  c.bits = 0;
  c.noise_sigma = 0.0;
  c.nonlinearity_amp = 0.0;
  c.mount_offset = {0.0, 0.05, 0.0, 0.0};
  SteeringEncoder e0(c, 0, 1), e1(c, 1, 1);
  EXPECT_NEAR(e1.read(0.2), 0.25, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(e0.read(0.2), 0.2, htetro_test::kDoubleRoundoff);
}

TEST(PoseSensor, AJumpDecaysWithItsTimeConstant) {
  PoseSensorConfig c;
  c.latency = 0.0;
  c.noise_xy_sigma = 0.0;
  c.noise_theta_sigma = 0.0;
  c.jump_rate = 0.2;
  c.jump_xy_sigma = 0.05;
  c.jump_theta_sigma = 0.02;
  c.jump_decay = 0.7;
  PoseSensor s(c, 4);
  const double ratio = std::exp(-0.1 / c.jump_decay);  // per 10 Hz sample
  long checked = 0, jumps = 0;
  double prev = 0.0;
  for (int k = 0; k <= 2000; ++k) {  // 200 s
    s.update(k * 0.1, Pose2{});
    const std::optional<PoseMeasurement> m = s.take();
    ASSERT_TRUE(m.has_value());
    EXPECT_NEAR(m->pose.x, s.jump_offset().x,
                htetro_test::kDoubleOneRounding);  // the error is the offset (no noise)
    if (s.jumps() == jumps && prev != 0.0) {
      EXPECT_NEAR(m->pose.x / prev, ratio, htetro_test::kDoubleAccumulated);
      ++checked;
    }
    jumps = s.jumps();
    prev = m->pose.x;
  }
  EXPECT_GT(jumps, 20);  // 0.2/s over 200 s: ~40
  EXPECT_GT(checked, 1000);
}

TEST(PoseSensor, ADropoutDeliversNoPoseForItsDuration) {
  PoseSensorConfig c;
  c.latency = 0.05;
  c.dropout_rate = 0.2;
  c.dropout_duration = 0.35;
  PoseSensor s(c, 5);
  double last = -1.0;
  int gaps = 0;
  for (int k = 0; k <= 300000; ++k) {  // 300 s at 1 ms
    s.update(k * 0.001, Pose2{});
    if (const std::optional<PoseMeasurement> m = s.take()) {
      if (last >= 0.0) {
        const double gap = m->stamp - last;
        if (gap > 0.1 + 1e-9) {
          ++gaps;
          EXPECT_GE(gap, c.dropout_duration + 0.1 - 1e-9);        // every sample within the dropout lost
          EXPECT_LE(gap, 2 * (c.dropout_duration + 0.1) + 1e-9);  // at most two back to back
        } else {
          EXPECT_NEAR(gap, 0.1, htetro_test::kDoubleAccumulated);
        }
      }
      last = m->stamp;
    }
  }
  EXPECT_GT(s.dropouts(), 30);  // 0.2/s over 300 s: ~60
  EXPECT_GT(gaps, 0);
  EXPECT_LE(gaps, s.dropouts());
}

TEST(Calibration, RemovesTheMountingOffsetToWithinOneCount) {
  SimConfig c = SimConfig::disturbed();
  c.encoder.nonlinearity_amp = 0.0;  // a one-point calibration folds it into the offset
  c.encoder.noise_sigma = 0.1 * kDeg;
  c.encoder.mount_offset = {3.0 * kDeg, -2.0 * kDeg, 1.5 * kDeg, -4.0 * kDeg};
  const htetro::RobotParams<double> p;
  for (bool calibrate : {false, true}) {
    c.encoder.calibrate = calibrate;
    SimRobot robot(Shape::O, p, c, Pose2{});
    ASSERT_TRUE(robot.error().empty()) << robot.error();
    double sum[4] = {0, 0, 0, 0};
    const int ticks = 50;
    for (int n = 0; n < ticks; ++n) {
      ASSERT_EQ(robot.wait_for(0.02), LinkStatus::Ok);
      const htetro::link::Telemetry t = robot.link_telemetry();
      for (uint8_t i = 0; i < 4; ++i) sum[i] += htetro::sm::wrap_pi(t.beta(i) - robot.plant().beta(i));
    }
    for (size_t i = 0; i < 4; ++i) {
      const double error = sum[i] / ticks;  // calibrated reading minus truth [rad]
      htetro::fw::ModuleCalibration cal{};
      ASSERT_EQ(robot.firmware().get_calibration(static_cast<uint8_t>(i), &cal), htetro::link::Error::Ok);
      const double stored = cal.offset * 1e-4;
      if (calibrate) {
        EXPECT_NEAR(stored, c.encoder.mount_offset[i], kLsb) << "module " << i;
        EXPECT_NEAR(error, 0.0, kLsb) << "module " << i;
      } else {
        EXPECT_EQ(cal.offset, 0);
        EXPECT_NEAR(error, c.encoder.mount_offset[i], kLsb) << "module " << i;
      }
    }
  }
}

TEST(Profiles, HardwareSwitchesEveryEffectOnAndScalingMultipliesMagnitudes) {
  bool ok = false;
  const SimConfig h = profile_by_name("hardware", &ok);
  ASSERT_TRUE(ok);
  EXPECT_GT(h.motor.battery_sag, 0.0);
  EXPECT_GT(h.pose.jump_rate, 0.0);
  EXPECT_GT(h.pose.dropout_rate, 0.0);
  EXPECT_GT(h.traction.mu, 0.0);
  EXPECT_GT(h.traction.slip_noise, 0.0);
  EXPECT_GT(h.hinge.play, 0.0);
  EXPECT_TRUE(h.encoder.calibrate);
  const SimConfig d = SimConfig::disturbed();  // default keeps the new effects off
  EXPECT_EQ(d.motor.battery_sag, 0.0);
  EXPECT_EQ(d.pose.jump_rate, 0.0);
  EXPECT_EQ(d.traction.mu, 0.0);
  EXPECT_EQ(d.hinge.play, 0.0);
  EXPECT_FALSE(d.encoder.calibrate);
  const SimConfig h3 = scaled_disturbances(h, 3.0);
  EXPECT_DOUBLE_EQ(h3.pose.latency, 3.0 * h.pose.latency);
  EXPECT_DOUBLE_EQ(h3.pose.jump_xy_sigma, 3.0 * h.pose.jump_xy_sigma);
  EXPECT_DOUBLE_EQ(h3.hinge.play, 3.0 * h.hinge.play);
  EXPECT_DOUBLE_EQ(h3.traction.factor[3], 1.0 - 3.0 * (1.0 - h.traction.factor[3]));
  EXPECT_DOUBLE_EQ(h3.traction.mu, h.traction.mu / 3.0);
  EXPECT_DOUBLE_EQ(h3.motor.accel_max, h.motor.accel_max / 3.0);
  EXPECT_DOUBLE_EQ(h3.pose.rate_hz, h.pose.rate_hz);  // rates stay
  EXPECT_DOUBLE_EQ(h3.geometry.block_side_scale, 1.0 + 3.0 * (h.geometry.block_side_scale - 1.0));
}
