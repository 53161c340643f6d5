#include "app/supervisor.hpp"

#include <gtest/gtest.h>

using namespace htetro::fw;

namespace {
const OutputLimits kLim = {15.0f, 100.0f, 30.0f};
constexpr float kDt = 0.02f;
constexpr float kTol = 1e-5f;

WheelSet all(float v) {
  WheelSet w;
  for (int i = 0; i < 4; ++i) w.left[i] = w.right[i] = v;
  return w;
}
}  // namespace

TEST(Supervisor, TrackSlewsAtAccelMax) {
  const WheelSet out = limit_outputs(all(0.0f), all(10.0f), OutputMode::Track, kLim, kDt);
  EXPECT_NEAR(out.left[0], 2.0f, kTol);
  EXPECT_NEAR(out.right[3], 2.0f, kTol);
}

// Regression: each wheel was slewed on its own, so a change the core
// computed for all wheels together (one module steering on the spot while
// the others speed up) reached the motors with other ratios between the
// wheels, and the modules scrubbed (in-process firmware, ideal plant: module
// slip up to 0.019 m/s on the paper's course, 0.002 m/s with one fraction).
TEST(Supervisor, TrackSlewKeepsTheRatiosOfTheWheelChanges) {
  WheelSet target = all(1.0f);
  target.left[0] = -8.0f;  // module 0 steers on the spot: its wheels change by -9 and +7
  target.right[0] = 8.0f;
  const WheelSet out = limit_outputs(all(1.0f), target, OutputMode::Track, kLim, kDt);
  const float k = 2.0f / 9.0f;  // the largest change (9 rad/s) takes the whole 2 rad/s step
  EXPECT_NEAR(out.left[0], 1.0f - 9.0f * k, kTol);
  EXPECT_NEAR(out.right[0], 1.0f + 7.0f * k, kTol);
  EXPECT_NEAR(out.left[1], 1.0f, kTol);  // the wheels asked no change keep their rate
  // The direction in wheel space is the commanded one: right/left change ratio -7/9.
  EXPECT_NEAR((out.right[0] - 1.0f) / (out.left[0] - 1.0f), -7.0f / 9.0f, kTol);
}

TEST(Supervisor, TrackClampsToRateMax) {
  WheelSet out = all(14.0f);
  for (int i = 0; i < 10; ++i) out = limit_outputs(out, all(40.0f), OutputMode::Track, kLim, kDt);
  EXPECT_NEAR(out.left[1], 15.0f, kTol);
  out = limit_outputs(all(40.0f), all(40.0f), OutputMode::Track, kLim, kDt);  // even from outside
  EXPECT_NEAR(out.right[2], 15.0f, kTol);
}

TEST(Supervisor, RampGoesToZeroAtTheRampRate) {
  // Binary-exact numbers: 32 rad/s^2 x 1/64 s = 0.5 rad/s a tick.
  const OutputLimits lim = {15.0f, 100.0f, 32.0f};
  WheelSet out = all(2.5f);
  out.left[0] = -2.5f;
  int ticks = 0;
  while (!all_zero(out) && ticks < 100) {
    out = limit_outputs(out, all(10.0f), OutputMode::Ramp, lim, 1.0f / 64.0f);  // target ignored
    ++ticks;
    if (ticks == 1) {
      EXPECT_EQ(out.right[0], 2.0f);
      EXPECT_EQ(out.left[0], -2.0f);
    }
  }
  EXPECT_EQ(ticks, 5);
}

TEST(Supervisor, HardStopIsImmediate) {
  EXPECT_TRUE(all_zero(limit_outputs(all(12.0f), all(12.0f), OutputMode::HardStop, kLim, kDt)));
}

TEST(Supervisor, DifferentialLimitKeepsTheMean) {
  float l = -5.0f, r = 7.0f;
  limit_differential(&l, &r, 4.0f);
  EXPECT_NEAR(l, -1.0f, kTol);
  EXPECT_NEAR(r, 3.0f, kTol);
  l = 1.0f;
  r = 2.0f;
  limit_differential(&l, &r, 4.0f);
  EXPECT_NEAR(l, 1.0f, kTol);
  EXPECT_NEAR(r, 2.0f, kTol);
}

TEST(Supervisor, StopByDeadlineFallsLinearlyToZeroAtTheDeadline) {
  WheelSet w = zero_wheels();
  for (uint8_t i = 0; i < 4; ++i) {
    w.left[i] = 8.0f;
    w.right[i] = -4.0f;
  }
  // 100 ms to go at 20 ms ticks: 8 -> 6.4 -> 4.8 -> 3.2 -> 1.6 -> 0.
  float remaining = 0.1f;
  const float expect[5] = {6.4f, 4.8f, 3.2f, 1.6f, 0.0f};
  for (int k = 0; k < 5; ++k) {
    w = stop_by_deadline(w, remaining, 0.02f);
    remaining -= 0.02f;
    EXPECT_NEAR(w.left[0], expect[k], 1e-4f) << "tick " << k;
    EXPECT_NEAR(w.right[3], -expect[k] / 2, 1e-4f) << "tick " << k;
  }
  EXPECT_TRUE(all_zero(w));
}
