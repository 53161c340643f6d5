#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "app/core_controller.hpp"
#include "app/supervisor.hpp"
#include "htetro/concurrency.hpp"
#include "htetro/shape.hpp"

using namespace htetro::fw;

namespace {
// 15 rad/s, 100 rad/s^2 and 30 rad/s^2 at 20 ms ticks, in mrad/s per tick.
const RateLimits kLim = {15000, 2000, 600};

WheelRates all(int16_t v) {
  WheelRates w;
  for (int i = 0; i < 4; ++i) w.left[i] = w.right[i] = v;
  return w;
}
}  // namespace

TEST(Supervisor, TrackSlewsAtAccelMax) {
  const WheelRates out = limit_outputs(all(0), all(10000), OutputMode::Track, kLim);
  EXPECT_EQ(out.left[0], 2000);
  EXPECT_EQ(out.right[3], 2000);
}

// Regression: each wheel was slewed on its own, so a change the core
// computed for all wheels together (one module steering on the spot while
// the others speed up) reached the motors with other ratios between the
// wheels, and the modules scrubbed (in-process firmware, ideal plant: module
// slip up to 0.019 m/s on the paper's course, 0.002 m/s with one fraction).
TEST(Supervisor, TrackSlewKeepsTheRatiosOfTheWheelChanges) {
  WheelRates target = all(1000);
  target.left[0] = -8000;  // module 0 steers on the spot: its wheels change by -9 and +7 rad/s
  target.right[0] = 8000;
  const WheelRates out = limit_outputs(all(1000), target, OutputMode::Track, kLim);
  // The largest change (9 rad/s) takes the whole 2 rad/s step (to 1 LSB, never more).
  EXPECT_LE(1000 - out.left[0], 2000);
  EXPECT_GE(1000 - out.left[0], 1999);
  EXPECT_NEAR(out.right[0], 1000 + 7000.0 * 2.0 / 9.0, 1.0);
  EXPECT_EQ(out.left[1], 1000);  // the wheels asked no change keep their rate
  // The direction in wheel space is the commanded one: right/left change ratio -7/9.
  EXPECT_NEAR(static_cast<double>(out.right[0] - 1000) / (out.left[0] - 1000), -7.0 / 9.0, 1e-3);
}

TEST(Supervisor, NoWheelChangesByMoreThanTheStepWhateverTheTargets) {
  // Pseudo-random targets and starts: the largest change is exactly the
  // step or (rounded toward zero) one LSB less, every other change below it.
  uint32_t x = 12345;
  auto next = [&x]() {
    x = x * 1103515245u + 12345u;
    return static_cast<int16_t>(static_cast<int32_t>((x >> 8) % 30001u) - 15000);
  };
  for (int n = 0; n < 2000; ++n) {
    WheelRates prev, target;
    for (int i = 0; i < 4; ++i) {
      prev.left[i] = next();
      prev.right[i] = next();
      target.left[i] = next();
      target.right[i] = next();
    }
    const WheelRates out = limit_outputs(prev, target, OutputMode::Track, kLim);
    int32_t largest = 0;
    for (int i = 0; i < 4; ++i) {
      largest = std::max(largest, std::abs(out.left[i] - prev.left[i]));
      largest = std::max(largest, std::abs(out.right[i] - prev.right[i]));
    }
    EXPECT_LE(largest, kLim.track_step);
    EXPECT_GE(largest, kLim.track_step - 1);
  }
}

TEST(Supervisor, TrackClampsToRateMax) {
  WheelRates out = all(14000);
  for (int i = 0; i < 10; ++i) out = limit_outputs(out, all(30000), OutputMode::Track, kLim);
  EXPECT_EQ(out.left[1], 15000);
  out = limit_outputs(all(30000), all(30000), OutputMode::Track, kLim);  // even from outside
  EXPECT_EQ(out.right[2], 15000);
}

TEST(Supervisor, RampGoesToZeroAtTheRampRate) {
  const RateLimits lim = {15000, 2000, 500};  // 0.5 rad/s a tick
  WheelRates out = all(2500);
  out.left[0] = -2500;
  int ticks = 0;
  while (!all_zero(out) && ticks < 100) {
    out = limit_outputs(out, all(10000), OutputMode::Ramp, lim);  // target ignored
    ++ticks;
    if (ticks == 1) {
      EXPECT_EQ(out.right[0], 2000);
      EXPECT_EQ(out.left[0], -2000);
    }
  }
  EXPECT_EQ(ticks, 5);
}

TEST(Supervisor, HardStopIsImmediate) {
  EXPECT_TRUE(all_zero(limit_outputs(all(12000), all(12000), OutputMode::HardStop, kLim)));
}

TEST(Supervisor, MradConversionRoundsSaturatesAndDropsNan) {
  EXPECT_EQ(mrad_from_rad(1.2345f), 1235);
  EXPECT_EQ(mrad_from_rad(-1.2345f), -1235);
  EXPECT_EQ(mrad_from_rad(1e9f), kMradMax);
  EXPECT_EQ(mrad_from_rad(-1e9f), -kMradMax);
  EXPECT_EQ(mrad_from_rad(0.0f / 0.0f), 0);
  WheelRates r = all(1500);
  EXPECT_EQ(wheels_from(r).left[2], 1.5f);
}

TEST(Supervisor, DifferentialLimitKeepsTheMean) {
  float l = -5.0f, r = 7.0f;
  limit_differential(&l, &r, 4.0f);
  EXPECT_NEAR(l, -1.0f, 1e-5f);
  EXPECT_NEAR(r, 3.0f, 1e-5f);
  l = 1.0f;
  r = 2.0f;
  limit_differential(&l, &r, 4.0f);
  EXPECT_NEAR(l, 1.0f, 1e-5f);
  EXPECT_NEAR(r, 2.0f, 1e-5f);
}

TEST(Supervisor, StopByDeadlineFallsLinearlyToZeroAtTheDeadline) {
  WheelRates w = zero_rates();
  for (uint8_t i = 0; i < 4; ++i) {
    w.left[i] = 8000;
    w.right[i] = -4000;
  }
  // 100 ms to go at 20 ms ticks: 8 -> 6.4 -> 4.8 -> 3.2 -> 1.6 -> 0 rad/s.
  int32_t remaining = 100000;
  const int16_t expect[5] = {6400, 4800, 3200, 1600, 0};
  for (int k = 0; k < 5; ++k) {
    w = stop_by_deadline(w, remaining, 20000);
    remaining -= 20000;
    EXPECT_NEAR(w.left[0], expect[k], 2) << "tick " << k;
    EXPECT_NEAR(w.right[3], -expect[k] / 2, 2) << "tick " << k;
  }
  EXPECT_TRUE(all_zero(w));
}

// The ICR path under the supervisor's slew (issue 13): the core is told the
// last output and this tick's track step, so on every tick the body drives
// the supervisor passes the core's wheel rates unchanged and the steering set
// that reaches the wheels is the commanded, concurrent one. Shape Z from the
// simulation's misaligned start angles to the paper's first segment (+y),
// with steering lagging the wheels (first order, 60 ms) as the plant's
// motors do. Before the core knew the slew, the supervisor changed the
// core's wheel rates on driving ticks and the set that reached the wheels
// was up to 0.06 m from concurrent (htetro sim, first Align of Z).
TEST(Supervisor, IcrPathCommandsPassTheSlewUnchangedWhileDriving) {
  CoreController core;
  htetro::RobotParams<float> p = core.params();
  p.transient_mode = 1.0f;
  core.set_params(p);
  core.set_shape(htetro::Shape::Z);
  const htetro::ShapeGeometry<double> g = htetro::shape_geometry<double>(htetro::Shape::Z, p.block_side);
  const RateLimits lim = {15000, 3000, 600};  // 150 rad/s^2 at 20 ms
  const double dt = 0.02, tau = 0.06;
  const double k = static_cast<double>(p.wheel_radius) / (2.0 * static_cast<double>(p.wheel_to_centre));
  double beta[4] = {0.0061, 0.0414, 0.0015, -0.046};
  double rate[4] = {0, 0, 0, 0};
  WheelRates output = zero_rates();
  int driving_ticks = 0, changed_while_driving = 0;
  double worst_m = 0.0;
  for (int tick = 0; tick < 400; ++tick) {
    htetro::fixed::Angle b[4];
    for (int i = 0; i < 4; ++i) b[i] = htetro::fixed::angle_from_rad(static_cast<float>(beta[i]));
    CoreOutput out;
    core.step(htetro::BodyTwist<float>{0.0f, 0.2f, 0.0f}, b, 20000, &out, &output, lim.track_step);
    WheelRates target;  // the core's rates in mrad/s, as the firmware takes them
    for (int i = 0; i < 4; ++i) {
      target.left[i] = out.left_mrad[i];
      target.right[i] = out.right_mrad[i];
    }
    const WheelRates applied = limit_outputs(output, target, OutputMode::Track, lim);
    double phi[4];
    bool use[4];
    bool driving = false, changed = false;
    for (int i = 0; i < 4; ++i) {
      // The steering rate the applied wheels carry: the core's plus what the
      // supervisor changed in the wheels' difference.
      const double d_applied = applied.right[i] - applied.left[i],
                   d_target = target.right[i] - target.left[i];
      const double r = out.beta_dot[i] / 65536.0 + (d_applied - d_target) * 1e-3 * k;  // Q16 rad/s
      const double a = htetro::fixed::angle_to_rad(b[i]);
      phi[i] = g.alpha[i] + a + r * dt;
      use[i] = applied.left[i] + applied.right[i] != 0;
      driving = driving || use[i];
      changed = changed || applied.left[i] != target.left[i] || applied.right[i] != target.right[i];
      rate[i] += (r - rate[i]) * dt / tau;
      beta[i] += rate[i] * dt;
    }
    if (driving) {
      ++driving_ticks;
      if (changed) ++changed_while_driving;
      const htetro::Concurrency<double> c = htetro::normals_concurrency(g, phi, use, 0.0);
      if (!c.at_infinity) worst_m = std::max(worst_m, c.residual_m);
    }
    output = applied;
  }
  EXPECT_GT(driving_ticks, 200);  // it does get going
  EXPECT_EQ(changed_while_driving, 0);
  EXPECT_LE(worst_m, 1e-3);
}

namespace {
/// The slew in plain 64-bit arithmetic with a true division: the contract
/// of limit_outputs (one common Q16 fraction, rounded down; each change
/// times it rounded to nearest; the largest change moves by the step).
WheelRates reference_limit(const WheelRates& prev, const WheelRates& goal, OutputMode mode,
                           const RateLimits& lim) {
  WheelRates out = zero_rates();
  if (mode == OutputMode::HardStop) return out;
  const int64_t step = mode == OutputMode::Ramp ? lim.ramp_step : lim.track_step;
  const int64_t rmax = lim.rate_max;
  auto clamp = [rmax](int64_t v) { return std::max<int64_t>(-rmax, std::min<int64_t>(rmax, v)); };
  const int16_t* const p[2] = {prev.left, prev.right};
  const int16_t* const g[2] = {goal.left, goal.right};
  int16_t* const o[2] = {out.left, out.right};
  int64_t d[2][4];
  int64_t largest = 0;
  for (int s = 0; s < 2; ++s) {
    for (int i = 0; i < 4; ++i) {
      d[s][i] = (mode == OutputMode::Ramp ? 0 : clamp(g[s][i])) - p[s][i];
      largest = std::max<int64_t>(largest, d[s][i] < 0 ? -d[s][i] : d[s][i]);
    }
  }
  const bool slew = largest > step;
  const int64_t k = slew ? (step << 16) / largest : 0;
  for (int s = 0; s < 2; ++s) {
    for (int i = 0; i < 4; ++i) {
      int64_t m = d[s][i] < 0 ? -d[s][i] : d[s][i];
      if (slew) m = m == largest ? step : (m * k + 0x8000) >> 16;
      o[s][i] = static_cast<int16_t>(clamp(p[s][i] + (d[s][i] < 0 ? -m : m)));
    }
  }
  return out;
}
}  // namespace

TEST(Supervisor, IntegerSlewEqualsTheExactReferenceOverTheFullRange) {
  // Full int16 starts and targets (outside the limits too), steps from 0 to
  // past any change, every rate limit: the 16-step division and the 16 x 16
  // multiplies give exactly the reference's wheels.
  uint32_t x = 987654321u;
  auto next = [&x]() {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return x;
  };
  auto near = [](int16_t v, uint32_t r) {  // v moved by -64 .. 64, within int16
    const int32_t t = v + static_cast<int32_t>(r % 129u) - 64;
    return static_cast<int16_t>(std::max<int32_t>(-32768, std::min<int32_t>(32767, t)));
  };
  for (int n = 0; n < 200000; ++n) {
    WheelRates prev, target;
    const bool small = (n & 3) == 0;  // a quarter with small changes: few slews, many ties
    for (int i = 0; i < 4; ++i) {
      prev.left[i] = static_cast<int16_t>(next());
      prev.right[i] = static_cast<int16_t>(next());
      target.left[i] = small ? near(prev.left[i], next()) : static_cast<int16_t>(next());
      target.right[i] = small ? near(prev.right[i], next()) : static_cast<int16_t>(next());
    }
    RateLimits lim;
    lim.rate_max = static_cast<int16_t>(next() % 32768u);
    lim.track_step = static_cast<int32_t>(next() % 70000u);
    lim.ramp_step = static_cast<int32_t>(next() % 70000u);
    const OutputMode mode = (n % 3) == 0 ? OutputMode::Ramp : OutputMode::Track;
    const WheelRates got = limit_outputs(prev, target, mode, lim);
    const WheelRates want = reference_limit(prev, target, mode, lim);
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(got.left[i], want.left[i]) << "case " << n << " wheel L" << i;
      ASSERT_EQ(got.right[i], want.right[i]) << "case " << n << " wheel R" << i;
    }
  }
}
