#include "app/supervisor.hpp"

#include "htetro/scalar_math.hpp"

namespace htetro {
namespace fw {

WheelSet zero_wheels() {
  WheelSet w;
  for (uint8_t i = 0; i < 4; ++i) w.left[i] = w.right[i] = 0.0f;
  return w;
}

WheelSet limit_outputs(const WheelSet& previous, const WheelSet& target, OutputMode mode, const OutputLimits& lim,
                       float dt) {
  if (mode == OutputMode::HardStop) return zero_wheels();
  const float step = (mode == OutputMode::Ramp ? lim.ramp : lim.accel_max) * dt;
  // Targets, clamped to the rate limit, and the largest change any wheel asks.
  WheelSet goal;
  float largest = 0.0f;
  for (uint8_t i = 0; i < 4; ++i) {
    goal.left[i] = mode == OutputMode::Ramp ? 0.0f : sm::clamp(target.left[i], -lim.rate_max, lim.rate_max);
    goal.right[i] = mode == OutputMode::Ramp ? 0.0f : sm::clamp(target.right[i], -lim.rate_max, lim.rate_max);
    largest = sm::max(largest, sm::abs(goal.left[i] - previous.left[i]));
    largest = sm::max(largest, sm::abs(goal.right[i] - previous.right[i]));
  }
  // One common fraction of the change for all eight wheels: clipping each
  // wheel on its own would change the ratios between the wheels (the
  // module speeds and steering rates the core computed together, section
  // III-C) and make the modules scrub against each other.
  const float k = largest > step ? step / largest : 1.0f;
  WheelSet out;
  for (uint8_t i = 0; i < 4; ++i) {
    out.left[i] = sm::clamp(previous.left[i] + k * (goal.left[i] - previous.left[i]), -lim.rate_max, lim.rate_max);
    out.right[i] = sm::clamp(previous.right[i] + k * (goal.right[i] - previous.right[i]), -lim.rate_max, lim.rate_max);
  }
  return out;
}

WheelSet stop_by_deadline(const WheelSet& previous, float remaining, float dt) {
  if (remaining <= dt) return zero_wheels();
  const float keep = 1.0f - dt / remaining;
  WheelSet out;
  for (uint8_t i = 0; i < 4; ++i) {
    out.left[i] = previous.left[i] * keep;
    out.right[i] = previous.right[i] * keep;
  }
  return out;
}

void limit_differential(float* left, float* right, float max_difference) {
  const float diff = *right - *left;
  if (sm::abs(diff) <= max_difference) return;
  const float mean = 0.5f * (*left + *right);
  const float half = 0.5f * (diff > 0.0f ? max_difference : -max_difference);
  *left = mean - half;
  *right = mean + half;
}

bool all_zero(const WheelSet& w) {
  for (uint8_t i = 0; i < 4; ++i) {
    if (w.left[i] != 0.0f || w.right[i] != 0.0f) return false;
  }
  return true;
}

}  // namespace fw
}  // namespace htetro
