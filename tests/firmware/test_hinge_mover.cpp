// HingeMover caches the wheel rates per unit hinge rate at the start of a
// turn (and the wheel limit's rate at the start of the move) instead of
// recomputing the chain's levers every tick. That rests on two properties
// tested here: hinge_move_command is linear in the rate, and it does not
// depend on the moving hinge's own angle (the levers are module positions
// from the hinge in each moving block's own frame); and the mover's turning
// wheels are that cached unit command times the commanded rate.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "app/hinge_mover.hpp"
#include "htetro/shape.hpp"

namespace {

using namespace htetro;

constexpr float kDeg = 0.017453292519943295f;

/// Uniform doubles from a fixed seed.
class Rng {
 public:
  explicit Rng(uint64_t seed) : gen_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }

 private:
  std::mt19937_64 gen_;
};

TEST(HingeMoverCache, TheMoveCommandIsLinearInTheRateAndIndependentOfTheMovingHingeAngle) {
  Rng rng(42);
  const RobotParams<float> p;
  for (int n = 0; n < 2000; ++n) {
    float h0[kHingeCount];
    for (uint8_t k = 0; k < kHingeCount; ++k) h0[k] = static_cast<float>(rng.uniform(-3.1, 3.1));
    const uint8_t hinge = static_cast<uint8_t>(n % kHingeCount);
    float beta[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) beta[i] = static_cast<float>(rng.uniform(-3.1, 3.1));
    // The steering the move holds: the unit command's own headings.
    const HingeMoveCommand<float> unit = hinge_move_command(h0, hinge, 1.0f, beta, p, p.flip_hysteresis);
    for (uint8_t i = 0; i < kModuleCount; ++i) beta[i] = unit.beta_d[i];
    float h[kHingeCount] = {h0[0], h0[1], h0[2]};
    h[hinge] += static_cast<float>(rng.uniform(-1.5, 1.5));  // the hinge has turned
    const float w = static_cast<float>(rng.uniform(-0.6, 0.6));
    const HingeMoveCommand<float> now = hinge_move_command(h, hinge, w, beta, p, p.flip_hysteresis);
    ASSERT_EQ(now.moving, unit.moving);
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const float tol = 1e-5f * (1.0f + std::fabs(now.left[i]) + std::fabs(now.right[i]));
      ASSERT_NEAR(now.left[i], unit.left[i] * w, tol) << "case " << n << " module " << int(i);
      ASSERT_NEAR(now.right[i], unit.right[i] * w, tol) << "case " << n << " module " << int(i);
    }
    EXPECT_NEAR(hinge_rate_limit(h, hinge, p, 0.6f), hinge_rate_limit(h0, hinge, p, 0.6f), 1e-6f);
  }
}

TEST(HingeMoverCache, TurningWheelsAreTheUnitCommandTimesTheRate) {
  const RobotParams<float> p;
  const HingeAnglesDeg from = hinge_angles_deg(Shape::O);
  const uint8_t hinge = 0;
  const int16_t to = static_cast<int16_t>(from.h[hinge] + 90);
  fw::HingeMover m;
  m.start(from, hinge, to, 0u, p);
  float h[kHingeCount];
  for (uint8_t k = 0; k < kHingeCount; ++k) h[k] = static_cast<float>(from.h[k]) * kDeg;
  float beta[kModuleCount] = {0.3f, -0.2f, 1.0f, 2.0f};
  const HingeMoveCommand<float> unit = hinge_move_command(h, hinge, 1.0f, beta, p, p.flip_hysteresis);
  for (uint8_t i = 0; i < kModuleCount; ++i) beta[i] = unit.beta_d[i];  // aligned: no hold term
  float wl[kModuleCount] = {0, 0, 0, 0}, wr[kModuleCount] = {0, 0, 0, 0};
  fw::MoveInputs in;
  in.beta = beta;
  in.wheel_left = wl;
  in.wheel_right = wr;
  in.switches = lock_mask(from);
  in.opened_since = 0;
  in.dt = 0.02f;
  fw::WheelSet wheels;
  int turning_ticks = 0;
  for (int tick = 0; tick < 100; ++tick) {
    in.now_us = static_cast<uint32_t>(tick) * 20000u;
    ASSERT_EQ(m.update(in, p, &wheels), fw::MoveEnd::None) << "tick " << tick;
    if (m.phase() != fw::MovePhase::Turning || tick == 0) continue;
    // Every moving module's wheels are one rate times the unit command.
    float rate = 0.0f;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!((unit.moving >> i) & 1u)) {
        EXPECT_EQ(wheels.left[i], 0.0f);
        continue;
      }
      if (rate == 0.0f && std::fabs(unit.left[i]) > 1e-3f) rate = wheels.left[i] / unit.left[i];
    }
    ASSERT_NE(rate, 0.0f) << "tick " << tick;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      EXPECT_NEAR(wheels.left[i], unit.left[i] * rate, 1e-5f);
      EXPECT_NEAR(wheels.right[i], unit.right[i] * rate, 1e-5f);
      wl[i] = wheels.left[i];  // the wheels follow: the estimate integrates the move
      wr[i] = wheels.right[i];
    }
    ++turning_ticks;
  }
  EXPECT_GT(turning_ticks, 50);
  EXPECT_GT(std::fabs(m.estimate_rad() - h[hinge]), 0.05f);  // the hinge moved
}

}  // namespace
