// The typed command interface: lock, shapes, direct drive, closed loop
// through the core, parameters, telemetry.
#include "drivers/units.hpp"
#include "firmware_fixture.hpp"

using namespace fwtest;

namespace {
constexpr float kCpr = 2048.0f * 30.0f;
}

TEST_F(FirmwareTest, MotionRefusedWhileUnlocked) {
  fw.begin();
  tick();
  EXPECT_EQ(fw.set_twist({0.1f, 0.0f, 0.0f}), link::Error::WrongState);
  EXPECT_EQ(fw.set_icr({0.0f, 0.1f, 0.0f}), link::Error::WrongState);
  tick();
  EXPECT_TRUE(all_units_stopped());
}

TEST_F(FirmwareTest, LockedInAnotherShapeThanTheActiveOneIsRefused) {
  fw.begin();
  lock(Shape::I);
  ASSERT_EQ(fw.set_active_shape(Shape::O), link::Error::Ok);
  EXPECT_EQ(fw.set_twist({0.1f, 0.0f, 0.0f}), link::Error::WrongState);
}

TEST_F(FirmwareTest, ConfirmEnergisesTheShapesMagnetsOnceItsSwitchesClose) {
  fw.begin();
  const LockEntry e = fw.config().lock.shape[static_cast<uint8_t>(Shape::T)];
  fw.confirm_shape(Shape::T);
  tick();
  EXPECT_EQ(fw.lock().state(), LockState::Confirming);
  EXPECT_EQ(magnets.mask, 0);
  switches.closed = e.switches;
  tick();
  EXPECT_EQ(fw.lock().state(), LockState::Locked);
  EXPECT_EQ(magnets.mask, e.magnets);
  fw.release_lock();
  EXPECT_EQ(magnets.mask, 0);
  EXPECT_EQ(fw.lock().state(), LockState::Unlocked);
}

TEST_F(FirmwareTest, ConfirmTimeoutIsReported) {
  fw.begin();
  fw.confirm_shape(Shape::L);
  ticks_n(99);  // 1.98 s
  EXPECT_EQ(fw.lock().state(), LockState::Confirming);
  ticks_n(2);
  EXPECT_EQ(fw.lock().state(), LockState::Unlocked);
  EXPECT_TRUE(fw.faults() & link::fault::kLock);
  EXPECT_EQ(magnets.mask, 0);
}

TEST_F(FirmwareTest, DirectDriveSendsQppsWithMirroredRightMotor) {
  fw.begin();
  lock(Shape::O);
  ASSERT_EQ(fw.direct_drive(2, 1.0f, 1.0f), link::Error::Ok);
  tick();
  EXPECT_EQ(unit(2).speed_m1, 9778);   // 1 rad/s * 61440 / 2 pi = 9778.49
  EXPECT_EQ(unit(2).speed_m2, -9778);  // right motor mirrored
  EXPECT_EQ(unit(0).speed_m1, 0);
  EXPECT_EQ(fw.stop(), link::Error::Ok);
  tick();
  EXPECT_TRUE(all_units_stopped());
}

TEST_F(FirmwareTest, InvertMaskFlipsSpeedsSentAndCountsReadTogether) {
  // MotorBus is the one place the inversion is applied: a SetParam of the
  // mask flips the speed on the wire and the count read back, so above the
  // bus both stay positive forward.
  fw.begin();
  lock(Shape::O);
  ASSERT_EQ(fw.set_param(ParamId::InvertLeftMask, 4.0f), link::Error::Ok);  // module 2's left motor
  ASSERT_EQ(fw.set_param(ParamId::InvertRightMask, 0.0f), link::Error::Ok);
  unit(2).enc_m1 = -500;
  unit(2).enc_m2 = 300;
  ASSERT_EQ(fw.direct_drive(2, 1.0f, 1.0f), link::Error::Ok);
  tick();
  EXPECT_EQ(unit(2).speed_m1, -9778);
  EXPECT_EQ(unit(2).speed_m2, 9778);
  link::Telemetry t;
  fw.telemetry(&t);
  EXPECT_EQ(t.encoder[4], 500);  // wheel w = 2 module + side
  EXPECT_EQ(t.encoder[5], 300);
  EXPECT_EQ(t.wheel_mrad[4], 1000);  // the commanded rate, forward [mrad/s]
}

TEST_F(FirmwareTest, DirectDriveIsRateAndSteeringLimited) {
  fw.begin();
  lock(Shape::O);
  ASSERT_EQ(fw.set_param(ParamId::WheelAccelMax, 10000.0f), link::Error::Ok);
  ASSERT_EQ(fw.direct_drive(0, -100.0f, 100.0f), link::Error::Ok);
  tick();
  // wheel limit 15 rad/s, then |R - L| <= 2 d beta_dot_max / r_w = 13.714 about the mean 0
  const float half = 0.08f * 3.0f / 0.035f;
  EXPECT_NEAR(fw.output().left[0], -half, 0.5e-3f);  // wheel rates are sent in mrad/s
  EXPECT_NEAR(fw.output().right[0], half, 0.5e-3f);
  EXPECT_EQ(fw.direct_drive(4, 0.0f, 0.0f), link::Error::OutOfRange);
  EXPECT_EQ(fw.direct_drive(0, 0.0f / 0.0f, 0.0f), link::Error::OutOfRange);
}

TEST_F(FirmwareTest, ClosedLoopSendsTheCoresWheelRates) {
  fw.begin();
  ASSERT_EQ(fw.set_param(ParamId::WheelAccelMax, 10000.0f), link::Error::Ok);
  lock(Shape::S);
  encoder.counts[0] = 100;
  encoder.counts[1] = 4000;
  encoder.counts[2] = 512;
  encoder.counts[3] = 1024;
  const BodyTwist<float> cmd = {0.15f, 0.05f, 0.2f};
  ASSERT_EQ(fw.set_twist(cmd), link::Error::Ok);
  tick();
  // The same computation with the core directly: the firmware runs the
  // fixed-point tick on the angles of its integer calibration (identity here).
  const ModuleCalibration identity = identity_calibration().module[0];
  float beta[4];
  htetro::fixed::Angle angle[4];
  for (int i = 0; i < 4; ++i) {
    const int16_t e4 = apply_calibration_counts(identity, encoder.counts[i], 12);
    beta[i] = e4 * 1e-4f;
    angle[i] = htetro::fixed::angle_from_e4(e4);
  }
  htetro::fixed::FixedController fx;
  fx.set_params(htetro::fixed::fixed_params(RobotParams<float>()));
  fx.set_geometry(htetro::fixed::fixed_geometry(shape_geometry<float>(Shape::S, 0.25f)));
  htetro::fixed::FixedCommand f;
  fx.step({htetro::fixed::to_q16(cmd.vx), htetro::fixed::to_q16(cmd.vy), htetro::fixed::to_q16(cmd.omega)},
          angle, dt_q16_from_us(20000), &f);
  // ... and within 0.1 % of full scale of the float reference.
  ModuleController<float> ref;
  ref.set_shape(Shape::S);
  const ModuleCommand<float> out = ref.step(cmd, beta, 0.02f);
  bool any = false;
  for (uint8_t m = 0; m < 4; ++m) {
    // The tick's integer path: the core's rate in mrad/s, then mrad/s -> QPPS.
    const QppsScale qs = qpps_scale(kCpr);
    EXPECT_EQ(unit(m).speed_m1, mrad_s_to_qpps(mrad_from_rad(htetro::fixed::from_q16(f.left[m])), qs))
        << int(m);
    EXPECT_EQ(unit(m).speed_m2,
              mrad_s_to_qpps(static_cast<int16_t>(-mrad_from_rad(htetro::fixed::from_q16(f.right[m]))), qs))
        << int(m);
    EXPECT_NEAR(unit(m).speed_m1, rad_s_to_qpps(out.wheels.left[m], kCpr),
                0.015 * static_cast<double>(kCpr) / (2 * M_PI))
        << int(m);
    EXPECT_NEAR(unit(m).speed_m2, rad_s_to_qpps(-out.wheels.right[m], kCpr),
                0.015 * static_cast<double>(kCpr) / (2 * M_PI))
        << int(m);
    any = any || unit(m).speed_m1 != 0;
  }
  EXPECT_TRUE(any);
  link::Telemetry t;
  fw.telemetry(&t);
  EXPECT_EQ(t.mode, link::RunMode::Twist);
  EXPECT_EQ(t.beta_e4[2], apply_calibration_counts(identity, encoder.counts[2], 12));
  EXPECT_NEAR(t.beta(2), sm::wrap_pi(encoder.counts[2] * 2.0 * M_PI / 4096.0), 0.5e-4);
  for (uint8_t m = 0; m < 4; ++m) {  // the fixed core's targets, in 1e-4 rad
    EXPECT_NEAR(t.beta_d(m), htetro::fixed::angle_to_rad(f.beta_d[m]), 0.5e-4 + 1e-7) << int(m);
  }
  Diagnostics d;
  fw.diagnostics(&d);
  EXPECT_EQ(d.beta_raw[1], 4000);
}

TEST_F(FirmwareTest, IcrCommandIsTheTwistOfToTwist) {
  fw.begin();
  lock(Shape::I);
  ASSERT_EQ(fw.set_icr({0.3f, 0.2f, 0.1f}), link::Error::Ok);
  tick();
  EXPECT_EQ(fw.mode(), link::RunMode::Twist);
  EXPECT_FALSE(all_units_stopped());
}

// State rule (docs/protocol.md): the magnets are released only at rest; a
// release under turning wheels would let the body fold.
TEST_F(FirmwareTest, ReleasingTheLockWhileMovingIsRefused) {
  start_moving();
  EXPECT_EQ(fw.release_lock(), link::Error::WrongState);
  EXPECT_EQ(fw.confirm_shape(Shape::O), link::Error::WrongState);
  EXPECT_EQ(fw.set_active_shape(Shape::O), link::Error::WrongState);
  tick();
  EXPECT_EQ(fw.mode(), link::RunMode::Twist);
  EXPECT_TRUE(fw.lock().locked_in(Shape::I));
  fw.stop();
  ticks_n(20);
  EXPECT_TRUE(all_units_stopped());
  EXPECT_EQ(fw.release_lock(), link::Error::Ok);
  EXPECT_EQ(fw.lock().state(), LockState::Unlocked);
}

// Regression (issue 9 / 11): direct drive was accepted while unlocked, with
// the magnets off. Now refused unless manual mode (manual_wheel_rate > 0)
// is asked for, which caps every wheel at that rate.
TEST_F(FirmwareTest, DirectDriveWhileUnlockedNeedsManualModeAndIsCapped) {
  fw.begin();
  ASSERT_FALSE(fw.lock().locked_in(Shape::O));
  EXPECT_EQ(fw.direct_drive(0, 5.0f, 5.0f), link::Error::WrongState);
  tick();
  EXPECT_TRUE(all_units_stopped());
  ASSERT_EQ(fw.set_param(ParamId::ManualWheelRate, 1.5f), link::Error::Ok);
  EXPECT_EQ(fw.direct_drive(0, 5.0f, 5.0f), link::Error::Ok);
  ticks_n(5);
  EXPECT_FLOAT_EQ(fw.output().left[0], 1.5f);
  EXPECT_FLOAT_EQ(fw.output().right[0], 1.5f);
  // Direct drive during closed-loop motion is refused too (Stop first).
  ASSERT_EQ(fw.stop(), link::Error::Ok);
  ticks_n(20);
  lock(Shape::I);
  ASSERT_EQ(fw.stop(), link::Error::Ok);
  ticks_n(20);
  ASSERT_EQ(fw.set_twist({0.1f, 0.0f, 0.0f}), link::Error::Ok);
  EXPECT_EQ(fw.direct_drive(0, 1.0f, 1.0f), link::Error::WrongState);
}

// Regression (found by fw_fuzz): wheel rates are sent in mrad/s, and rounding
// to the nearest mrad/s took a capped wheel past its cap (1.5156 rad/s gave
// 1.516). A cap stays a cap: the capped rates round toward zero.
TEST_F(FirmwareTest, ManualCapIsNotExceededByTheMradRounding) {
  fw.begin();
  ASSERT_EQ(fw.set_param(ParamId::ManualWheelRate, 1.5156f), link::Error::Ok);
  ASSERT_EQ(fw.set_param(ParamId::WheelAccelMax, 10000.0f), link::Error::Ok);
  ASSERT_EQ(fw.direct_drive(0, 5.0f, 5.0f), link::Error::Ok);
  ticks_n(5);
  EXPECT_LE(fw.output().left[0], 1.5156f);
  EXPECT_LE(fw.output().right[0], 1.5156f);
  EXPECT_GE(fw.output().left[0], 1.5150f);
}

// Regression (found by fw_fuzz): the wheel-rate limit in mrad/s was rounded
// to nearest, so with wheel_rate_max = 4.00574 rad/s the supervisor let the
// core's saturated wheels out at 4.006 rad/s. The limit rounds toward zero.
TEST_F(FirmwareTest, WheelRateMaxIsNotExceededByTheMradRounding) {
  fw.begin();
  const float limit = 4.00574f;  // 4005.74 mrad/s: nearest rounds up
  ASSERT_EQ(fw.set_param(ParamId::WheelRateMax, limit), link::Error::Ok);
  ASSERT_EQ(fw.set_param(ParamId::WheelAccelMax, 10000.0f), link::Error::Ok);
  lock(Shape::I);
  float peak = 0.0f;
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(fw.set_twist({1.0f, 0.0f, 0.0f}), link::Error::Ok);  // far past the limit: saturated
    tick();
    for (int m = 0; m < 4; ++m) {
      EXPECT_LE(std::fabs(fw.output().left[m]), limit) << "tick " << i << " module " << m;
      EXPECT_LE(std::fabs(fw.output().right[m]), limit) << "tick " << i << " module " << m;
      peak = std::fmax(peak, std::fmax(std::fabs(fw.output().left[m]), std::fabs(fw.output().right[m])));
    }
  }
  EXPECT_GE(peak, limit - 0.002f);  // saturated at the limit, not short of it
}

TEST_F(FirmwareTest, ParametersAreRangeCheckedAndOnlyChangedAtRest) {
  fw.begin();
  float v = 0;
  ASSERT_EQ(fw.get_param(ParamId::WheelRateMax, &v), link::Error::Ok);
  EXPECT_FLOAT_EQ(v, 15.0f);
  EXPECT_EQ(fw.set_param(ParamId::WheelRateMax, 100.0f), link::Error::OutOfRange);  // past the hard cap
  EXPECT_EQ(fw.set_param(ParamId::SteerRateMax, -1.0f), link::Error::OutOfRange);
  EXPECT_EQ(fw.set_param(ParamId::WheelRateMax, 10.0f), link::Error::Ok);
  ASSERT_EQ(fw.get_param(ParamId::WheelRateMax, &v), link::Error::Ok);
  EXPECT_FLOAT_EQ(v, 10.0f);
  EXPECT_EQ(fw.set_param(static_cast<ParamId>(60), 1.0f), link::Error::OutOfRange);
  const uint8_t z = static_cast<uint8_t>(ParamId::LockSwitches) + static_cast<uint8_t>(Shape::Z);
  EXPECT_EQ(fw.set_param(static_cast<ParamId>(z), 0x7F), link::Error::Ok);
  EXPECT_EQ(fw.config().lock.shape[static_cast<uint8_t>(Shape::Z)].switches, 0x7F);
  EXPECT_EQ(fw.set_param(static_cast<ParamId>(z), 200.0f), link::Error::OutOfRange);
  EXPECT_EQ(fw.set_param(ParamId::SerialTimeoutTenths, 7.0f), link::Error::Ok);
  tick();
  EXPECT_EQ(unit(3).serial_timeout, 7);
  lock(Shape::O);
  ASSERT_EQ(fw.direct_drive(0, 1.0f, 1.0f), link::Error::Ok);
  tick();
  EXPECT_EQ(fw.set_param(ParamId::WheelRateMax, 12.0f), link::Error::WrongState);
}

TEST_F(FirmwareTest, LockSwitchMaskMustMonitorEveryHinge) {
  fw.begin();
  const uint8_t i = static_cast<uint8_t>(ParamId::LockSwitches) + static_cast<uint8_t>(Shape::I);
  const uint8_t before = fw.config().lock.shape[static_cast<uint8_t>(Shape::I)].switches;
  EXPECT_EQ(fw.set_param(static_cast<ParamId>(i), 0.0f), link::Error::OutOfRange);  // no monitoring
  EXPECT_EQ(fw.set_param(static_cast<ParamId>(i), 0x01), link::Error::OutOfRange);  // hinges 2, 3 unwatched
  EXPECT_EQ(fw.set_param(static_cast<ParamId>(i), 0x1D), link::Error::OutOfRange);  // hinge 3 unwatched
  EXPECT_EQ(fw.set_param(static_cast<ParamId>(i), 0x60), link::Error::OutOfRange);  // hinges 1, 2 unwatched
  EXPECT_EQ(fw.config().lock.shape[static_cast<uint8_t>(Shape::I)].switches, before);  // unchanged
  EXPECT_EQ(fw.set_param(static_cast<ParamId>(i), 0x25), link::Error::Ok);             // one switch per hinge
  EXPECT_EQ(fw.config().lock.shape[static_cast<uint8_t>(Shape::I)].switches, 0x25);
  // With the mask refused, the lock cannot confirm with no switch closed.
  switches.closed = 0;
  tick();
  ASSERT_EQ(fw.set_param(static_cast<ParamId>(i), 0.0f), link::Error::OutOfRange);
  ASSERT_EQ(fw.confirm_shape(Shape::I), link::Error::Ok);
  ticks_n(3);
  EXPECT_FALSE(fw.lock().locked_in(Shape::I));
}

TEST_F(FirmwareTest, WheelRateLimitParameterIsEnforced) {
  fw.begin();
  ASSERT_EQ(fw.set_param(ParamId::WheelRateMax, 2.0f), link::Error::Ok);
  lock(Shape::O);
  ASSERT_EQ(fw.direct_drive(1, 5.0f, 5.0f), link::Error::Ok);
  ticks_n(3);
  EXPECT_FLOAT_EQ(fw.output().left[1], 2.0f);
  EXPECT_EQ(unit(1).speed_m1, rad_s_to_qpps(2.0f, kCpr));
}

TEST_F(FirmwareTest, CalibrationCommandsStoreAValidTable) {
  storage.bytes[kCalEepromAddress] = 0;  // corrupt
  fw.begin();
  ModuleCalibration c = identity_calibration().module[0];
  c.offset = 5000;  // 0.5 rad
  ASSERT_EQ(fw.set_calibration(1, c), link::Error::Ok);
  ASSERT_EQ(fw.store_calibration(), link::Error::Ok);
  CalibrationTable t;
  ASSERT_EQ(load_calibration(storage, &t), CalStatus::Ok);
  EXPECT_EQ(t.module[1].offset, 5000);
  fw.clear_faults();
  tick();
  EXPECT_FALSE(fw.faults() & link::fault::kCalibration);
  encoder.counts[1] = 1024;  // pi/2
  tick();
  link::Telemetry tel;
  fw.telemetry(&tel);
  EXPECT_NEAR(tel.beta(1), 1.5707963 - 0.5, 1e-4);
}

TEST_F(FirmwareTest, TelemetryReportsTimingAndBus) {
  start_moving();
  fw.set_twist({0.2f, 0.0f, 0.0f});
  unit(2).enc_m1 = 1234;
  unit(2).enc_m2 = -77;
  unit(2).battery_dv = 118;
  ticks_n(40);
  link::Telemetry t;
  fw.telemetry(&t);
  Diagnostics d;
  fw.diagnostics(&d);
  EXPECT_GT(d.tick_count, 40u);
  // Counts positive forward: the right motors are mirrored by default
  // (invert_right_mask 15), so M2's -77 is 77 forward.
  EXPECT_EQ(t.encoder[4], 1234);
  EXPECT_EQ(t.encoder[5], 77);
  EXPECT_EQ(d.battery_dv[2], 118);
  EXPECT_EQ(d.lock_state, static_cast<uint8_t>(LockState::Locked));
  EXPECT_EQ(t.shape, Shape::I);
  EXPECT_TRUE(t.flags & link::flag::kLocked);
  EXPECT_EQ(t.overruns, 0);
  EXPECT_EQ(d.bus_failures, 0);
}
