// The ICR-path mode in the firmware (transient_mode 1): CoreController runs
// the fixed-point ICR path (htetro/fixed/fixed_icr_path.hpp) with the
// supervisor's slew, and the firmware adds nothing to it. Against
// FixedIcrPath driven directly with the same inputs (angles, twist, dt, the
// last applied wheel rates and the track step as CoreController documents
// them), every output field equal; every set the firmware commands with
// propulsion concurrent (<= 1 mm, normals_concurrency as the ICR path's
// core tests judge it), steering rates within steer_rate_max; switches of
// transient_mode in the middle of a transient start the new mode's tick
// afresh. The steering follows the applied wheels with a 60 ms lag (the
// plant's motors), from misaligned start angles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "all_shapes.hpp"
#include "app/core_controller.hpp"
#include "app/supervisor.hpp"
#include "drivers/units.hpp"
#include "firmware_fixture.hpp"
#include "htetro/concurrency.hpp"
#include "htetro/fixed/fixed_concurrency.hpp"
#include "htetro/fixed/fixed_icr_path.hpp"

namespace {

using namespace htetro;
using namespace htetro::fw;
using htetro::fixed::Angle;
using htetro::fw::WheelRates;

constexpr uint32_t kDtUs = 20000;
constexpr double kDt = 0.02;
const RateLimits kLimits = {15000, 3000, 600};  // 150 rad/s^2 at 20 ms

RobotParams<float> icr_params() {
  RobotParams<float> p;
  p.transient_mode = 1.0f;
  return p;
}

fixed::FixedTwist q16_twist(const BodyTwist<float>& t) {
  return {fixed::to_q16(t.vx), fixed::to_q16(t.vy), fixed::to_q16(t.omega)};
}

/// The ICR path as the firmware should run it, driven directly.
struct DirectIcrPath {
  fixed::FixedIcrPath path;
  DirectIcrPath(const RobotParams<float>& p, Shape s) {
    const fixed::FixedIcrParams ip = fixed::fixed_icr_params(p);
    path.set_params(ip);
    path.set_geometry(
        fixed::fixed_icr_geometry(fixed::fixed_geometry(shape_geometry<float>(s, p.block_side)), ip.L));
  }
  /// applied: the supervisor's last output [mrad/s]; step_mrad its track step.
  fixed::FixedIcrCommand step(const BodyTwist<float>& cmd, const Angle b[4], const WheelRates& applied,
                              int32_t step_mrad) {
    fixed::FixedSlew slew;
    for (int i = 0; i < 4; ++i) {
      slew.left[i] = q16_from_mrad(applied.left[i]);
      slew.right[i] = q16_from_mrad(applied.right[i]);
    }
    slew.step = q16_from_mrad(step_mrad - 1);  // one mrad/s for the rounding to mrad/s
    fixed::FixedIcrCommand c;
    path.step(q16_twist(cmd), b, dt_q16_from_us(kDtUs), &slew, &c);
    return c;
  }
};

/// Every field of the firmware's output against the ICR path's command.
void expect_same(const CoreOutput& out, const fixed::FixedIcrCommand& c) {
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(out.left_mrad[i], mrad_from_q16(c.wheels.left[i])) << i;
    EXPECT_EQ(out.right_mrad[i], mrad_from_q16(c.wheels.right[i])) << i;
    EXPECT_EQ(out.beta_d_e4[i], e4_from_angle(c.beta_d[i])) << i;
    EXPECT_EQ(out.beta_dot[i], c.beta_dot[i]) << i;
  }
  EXPECT_EQ(out.scale_e4, e4_from_scale_q30(c.wheels.propulsion_scale));
  EXPECT_EQ(out.transient_mode, static_cast<uint8_t>(c.mode));
  EXPECT_TRUE(out.finite);
}

/// The steering of the plant: the rate the applied wheels carry (the
/// core's plus what the supervisor changed in the wheels' difference),
/// followed with a first-order lag.
struct LaggingSteering {
  double beta[4] = {0.0061, 0.0414, 0.0015, -0.046};  // the simulation's misaligned start
  double rate[4] = {0, 0, 0, 0};
  double k = 0.0;  ///< r_w / (2 d)
  static constexpr double kTau = 0.06;

  void angles(Angle b[4]) const {
    for (int i = 0; i < 4; ++i) b[i] = fixed::angle_from_rad(static_cast<float>(beta[i]));
  }
  /// The rate that reaches module i's wheels [rad/s].
  double wheel_rate(const CoreOutput& out, const WheelRates& applied, int i) const {
    const double d_applied = applied.right[i] - applied.left[i];
    const double d_target = out.right_mrad[i] - out.left_mrad[i];
    return out.beta_dot[i] / 65536.0 + (d_applied - d_target) * 1e-3 * k;
  }
  void advance(const CoreOutput& out, const WheelRates& applied) {
    for (int i = 0; i < 4; ++i) {
      rate[i] += (wheel_rate(out, applied, i) - rate[i]) * kDt / kTau;
      beta[i] += rate[i] * kDt;
    }
  }
};

WheelRates rates_of(const CoreOutput& out) {
  WheelRates w;
  for (int i = 0; i < 4; ++i) {
    w.left[i] = out.left_mrad[i];
    w.right[i] = out.right_mrad[i];
  }
  return w;
}

class CoreIcrPath : public testing::TestWithParam<Shape> {};

// A course of four twists (a straight line, an arc, a turn in place, a
// diagonal), 60 ticks each: the firmware's outputs are the ICR path's, the
// residual it reports is the fixed check's on the ICR path's headings, every
// driven set is concurrent, the rates within the limit.
TEST_P(CoreIcrPath, RunsTheFixedIcrPathWithTheSlewAndCommandsConcurrentSets) {
  const Shape shape = GetParam();
  const RobotParams<float> p = icr_params();
  CoreController core;
  core.set_params(p);
  core.set_shape(shape);
  DirectIcrPath direct(p, shape);
  const ShapeGeometry<double> g = shape_geometry<double>(shape, p.block_side);
  const fixed::FixedGeometry& fg = direct.path.geometry().g;
  LaggingSteering steer;
  steer.k = static_cast<double>(p.wheel_radius) / (2.0 * static_cast<double>(p.wheel_to_centre));
  const BodyTwist<float> course[4] = {
      {0.0f, 0.2f, 0.0f}, {0.15f, 0.0f, 0.3f}, {0.0f, 0.0f, 0.5f}, {-0.1f, 0.1f, 0.0f}};
  WheelRates output = zero_rates();
  int driving_ticks = 0, icr_ticks = 0, changed_while_driving = 0, slew_waits = 0;
  double worst_m = 0.0, worst_rate = 0.0;
  for (int tick = 0; tick < 240; ++tick) {
    const BodyTwist<float>& cmd = course[tick / 60];
    Angle b[4];
    steer.angles(b);
    CoreOutput out;
    core.step(cmd, b, kDtUs, &out, &output, kLimits.track_step);
    const uint32_t waits_before = direct.path.slew_waits();
    const fixed::FixedIcrCommand c = direct.step(cmd, b, output, kLimits.track_step);
    SCOPED_TRACE(testing::Message() << "tick " << tick);
    expect_same(out, c);
    EXPECT_EQ(core.measure_residual_e4(),
              e4_from_angle(fixed::residual_angle(fg.x, fg.y, c.phi_next, c.use,
                                                  direct.path.params().parallel_tolerance)));
    icr_ticks += c.mode == TransientMode::IcrPath ? 1 : 0;

    const WheelRates target = rates_of(out);
    const WheelRates applied = limit_outputs(output, target, OutputMode::Track, kLimits);
    // A slew wait (no path point fits the slew: the body brakes within it,
    // each module keeping the steering its wheels carry) is the ICR path's
    // documented exception to its own limits; every other tick is judged.
    const bool slew_wait = direct.path.slew_waits() != waits_before;
    slew_waits += slew_wait ? 1 : 0;
    double phi[4];
    bool driving = false, changed = false;
    for (int i = 0; i < 4; ++i) {
      if (!slew_wait) worst_rate = std::max(worst_rate, std::fabs(out.beta_dot[i] / 65536.0));
      // The headings the firmware commands for the end of the tick.
      phi[i] = g.alpha[i] + static_cast<double>(fixed::angle_to_rad(b[i])) + out.beta_dot[i] / 65536.0 * kDt;
      driving = driving || c.use[i];
      changed = changed || applied.left[i] != target.left[i] || applied.right[i] != target.right[i];
    }
    if (driving && !slew_wait) {
      ++driving_ticks;
      changed_while_driving += changed ? 1 : 0;
      const Concurrency<double> conc = normals_concurrency(g, phi, c.use, 0.0);
      if (!conc.at_infinity && std::hypot(conc.icr.x, conc.icr.y) < 50)
        worst_m = std::max(worst_m, conc.residual_m);
    }
    steer.advance(out, applied);
    output = applied;
  }
  EXPECT_EQ(icr_ticks, 240);            // a moving command every tick: the ICR path's mode throughout
  EXPECT_GT(driving_ticks, 150);        // it does get going on every segment
  EXPECT_EQ(changed_while_driving, 0);  // the supervisor passes what the core commands
  EXPECT_LE(worst_m, 1e-3);
  EXPECT_LE(worst_rate, static_cast<double>(p.steer_rate_max) * (1.0 + 1e-4));
  EXPECT_GT(worst_rate, 0.5);  // the turns do steer
  EXPECT_GE(direct.path.transients_started(), 4u);
  std::printf("shape %c: %d driving ticks judged, %d slew waits, worst %.3g m, %.3f rad/s\n",
              shape_letter(shape), driving_ticks, slew_waits, worst_m, worst_rate);
}

INSTANTIATE_TEST_SUITE_P(AllShapes, CoreIcrPath, testing::ValuesIn(htetro_test::kAllShapes),
                         htetro_test::shape_name);

// Regression guard for the two ticks behind one door: a switch of
// transient_mode (set_params) in the middle of a transient starts the new
// mode's tick afresh from the measured angles: the paper's tick as a fresh
// FixedController, the ICR path as a fresh FixedIcrPath (not one continuing
// the state of its last run: the flip's sign, the last commanded ICR it
// falls back to when the lines are not within a step of a concurrent set),
// and the residual and the reported mode follow the tick that ran. One run:
// the ICR path 6 ticks toward `arc`, the paper's rule `lambda_ticks` toward
// `other`, the ICR path 20 ticks toward `arc` again.
void switch_mid_transient(const BodyTwist<float>& other, int lambda_ticks) {
  const Shape shape = Shape::Z;
  RobotParams<float> lambda_p;  // transient_mode 0
  const RobotParams<float> icr_p = icr_params();
  CoreController core;
  core.set_params(icr_p);
  core.set_shape(shape);
  LaggingSteering steer;
  steer.k = static_cast<double>(icr_p.wheel_radius) / (2.0 * static_cast<double>(icr_p.wheel_to_centre));
  const BodyTwist<float> arc = {0.15f, 0.0f, 0.3f};
  WheelRates output = zero_rates();
  CoreOutput out;
  auto advance = [&]() {
    const WheelRates applied = limit_outputs(output, rates_of(out), OutputMode::Track, kLimits);
    steer.advance(out, applied);
    output = applied;
  };
  // The ICR path well into a transient toward the arc (its flip and ICR memory set).
  for (int k = 0; k < 6; ++k) {
    Angle b[4];
    steer.angles(b);
    core.step(arc, b, kDtUs, &out, &output, kLimits.track_step);
    advance();
  }
  ASSERT_EQ(out.transient_mode, static_cast<uint8_t>(TransientMode::IcrPath));
  // Mid-transient to the paper's rule, toward another twist: a fresh FixedController.
  core.set_params(lambda_p);
  fixed::FixedController fresh_lambda;
  fresh_lambda.set_params(fixed::fixed_params(lambda_p));
  fresh_lambda.set_geometry(fixed::fixed_geometry(shape_geometry<float>(shape, lambda_p.block_side)));
  for (int k = 0; k < lambda_ticks; ++k) {
    Angle b[4];
    steer.angles(b);
    core.step(other, b, kDtUs, &out, &output, kLimits.track_step);
    fixed::FixedCommand f;
    fresh_lambda.step(q16_twist(other), b, dt_q16_from_us(kDtUs), &f);
    SCOPED_TRACE(testing::Message() << "lambda tick " << k);
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(out.left_mrad[i], mrad_from_q16(f.left[i])) << i;
      ASSERT_EQ(out.right_mrad[i], mrad_from_q16(f.right[i])) << i;
      ASSERT_EQ(out.beta_dot[i], f.beta_dot[i]) << i;
      ASSERT_EQ(out.beta_d_e4[i], e4_from_angle(f.beta_d[i])) << i;
    }
    ASSERT_EQ(out.transient_mode, static_cast<uint8_t>(f.mode));
    ASSERT_NE(out.transient_mode, static_cast<uint8_t>(TransientMode::IcrPath));
    advance();
  }
  // Back to the ICR path toward the arc again: the arc's ICR is still the
  // last one the path ran toward, but the lines have moved: a fresh
  // FixedIcrPath from here.
  const uint32_t started = core.icr_path().path().transients_started();
  core.set_params(icr_p);
  DirectIcrPath fresh(icr_p, shape);
  for (int k = 0; k < 20; ++k) {
    Angle b[4];
    steer.angles(b);
    core.step(arc, b, kDtUs, &out, &output, kLimits.track_step);
    const fixed::FixedIcrCommand c = fresh.step(arc, b, output, kLimits.track_step);
    SCOPED_TRACE(testing::Message() << "icr tick " << k);
    expect_same(out, c);
    if (testing::Test::HasFailure()) return;
    // A new transient on the first tick (the old run's target is the same
    // arc: only the reset makes it one), none after.
    ASSERT_EQ(core.icr_path().path().transients_started(), started + 1);
    const fixed::FixedGeometry& fg = fresh.path.geometry().g;
    ASSERT_EQ(core.measure_residual_e4(),
              e4_from_angle(fixed::residual_angle(fg.x, fg.y, c.phi_next, c.use,
                                                  fresh.path.params().parallel_tolerance)));
    advance();
  }
}

TEST(CoreModeSwitch, ASwitchMidTransientStartsTheNewModesTickAfresh) {
  const BodyTwist<float> line = {0.0f, 0.2f, 0.0f}, back = {0.0f, -0.2f, 0.0f}, spin = {0.0f, 0.0f, -0.5f};
  {
    SCOPED_TRACE("a line, 4 ticks");
    switch_mid_transient(line, 4);
  }
  {
    SCOPED_TRACE("back along the line, 15 ticks");
    switch_mid_transient(back, 15);
  }
  {
    SCOPED_TRACE("a spin in place, 30 ticks");
    switch_mid_transient(spin, 30);
  }
}

// The boundary's slew conversion: mrad/s -> Q16 rad/s within
// 1 + |mrad| / 200,000 units of the exact value (x 65.536) over the int16
// rates and the track steps (up to the parameter table's 10,000 rad/s^2 x
// 20 ms): two units at most, against the core's one-mrad/s (65.5 units)
// margin for the rounding.
TEST(CoreIcrBoundary, Q16FromMradIsWithinTwoUnitsOfExact) {
  for (int32_t m = -200000; m <= 200000; ++m) {
    const double exact = m * 65.536;
    ASSERT_LE(std::fabs(q16_from_mrad(m) - exact), 1.0 + std::abs(m) / 200000.0) << m;
    ASSERT_EQ(q16_from_mrad(-m), -q16_from_mrad(m)) << m;
  }
  EXPECT_EQ(q16_from_mrad(0), 0);
  EXPECT_EQ(q16_from_mrad(1000), 65536);
  EXPECT_EQ(q16_from_mrad(-1000), -65536);
}

}  // namespace

namespace fwtest {
namespace {

using htetro::fw::WheelRates;

// The whole firmware against the mocked HAL in icr-path mode (set by its
// parameter): each tick's wheel speeds on the bus, the targets in
// telemetry and the steering rates in the diagnostics are FixedIcrPath's,
// driven directly with the angles of the firmware's integer calibration
// and the firmware's own slew (the supervisor's limits reproduced here).
TEST_F(FirmwareTest, IcrPathModeSendsTheFixedIcrPathsWheelRates) {
  fw.begin();
  ASSERT_EQ(fw.set_param(ParamId::TransientMode, 1.0f), link::Error::Ok);
  float mode = 0.0f;
  ASSERT_EQ(fw.get_param(ParamId::TransientMode, &mode), link::Error::Ok);
  ASSERT_EQ(mode, 1.0f);
  lock(Shape::Z);
  const RobotParams<float> p = icr_params();  // the defaults, transient_mode 1
  DirectIcrPath direct(p, Shape::Z);
  const ModuleCalibration identity = identity_calibration().module[0];
  const RateLimits lim = {mrad_toward_zero(p.wheel_rate_max),
                          static_cast<int32_t>(fw.config().safety.wheel_accel_max * 20.0f + 0.5f),
                          static_cast<int32_t>(fw.config().safety.watchdog_ramp * 20.0f + 0.5f)};
  const QppsScale qs = qpps_scale(2048.0f * 30.0f);  // the fixture's counts per wheel turn
  const BodyTwist<float> cmd = {0.1f, 0.15f, 0.2f};
  double beta[4] = {0.3, -0.2, 1.0, 2.5};
  WheelRates output = zero_rates();
  int icr_ticks = 0, moving_ticks = 0;
  for (int tick_n = 0; tick_n < 40; ++tick_n) {
    for (int i = 0; i < 4; ++i) {
      const double counts = std::remainder(beta[i], 2.0 * M_PI) * 4096.0 / (2.0 * M_PI);
      encoder.counts[i] = static_cast<uint16_t>((static_cast<long>(std::lround(counts)) + 4096) % 4096);
    }
    Angle b[4];
    for (int i = 0; i < 4; ++i)
      b[i] = fixed::angle_from_e4(apply_calibration_counts(identity, encoder.counts[i], 12));
    ASSERT_EQ(fw.set_twist(cmd), link::Error::Ok);
    tick();
    const fixed::FixedIcrCommand c = direct.step(cmd, b, output, lim.track_step);
    WheelRates target;
    for (int i = 0; i < 4; ++i) {
      target.left[i] = mrad_from_q16(c.wheels.left[i]);
      target.right[i] = mrad_from_q16(c.wheels.right[i]);
    }
    const WheelRates applied = limit_outputs(output, target, OutputMode::Track, lim);
    SCOPED_TRACE(testing::Message() << "tick " << tick_n);
    link::Telemetry t;
    fw.telemetry(&t);
    Diagnostics d;
    fw.diagnostics(&d);
    EXPECT_EQ(t.transient, static_cast<uint8_t>(c.mode));
    for (uint8_t m = 0; m < 4; ++m) {
      EXPECT_EQ(unit(m).speed_m1, mrad_s_to_qpps(applied.left[m], qs)) << int(m);
      EXPECT_EQ(unit(m).speed_m2, mrad_s_to_qpps(static_cast<int16_t>(-applied.right[m]), qs)) << int(m);
      EXPECT_EQ(t.beta_d_e4[m], e4_from_angle(c.beta_d[m])) << int(m);
      EXPECT_EQ(d.beta_dot[m], static_cast<float>(c.beta_dot[m]) / 65536.0f) << int(m);
      beta[m] += c.beta_dot[m] / 65536.0 * kDt;  // ideal steering
    }
    icr_ticks += c.mode == TransientMode::IcrPath ? 1 : 0;
    moving_ticks += all_units_stopped() ? 0 : 1;
    output = applied;
  }
  EXPECT_EQ(icr_ticks, 40);
  EXPECT_GT(moving_ticks, 20);
}

}  // namespace
}  // namespace fwtest
