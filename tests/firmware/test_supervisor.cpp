#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "app/supervisor.hpp"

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
