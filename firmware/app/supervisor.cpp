#include "app/supervisor.hpp"

#include "htetro/scalar_math.hpp"

namespace htetro {
namespace fw {

WheelSet zero_wheels() {
  WheelSet w;
  for (uint8_t i = 0; i < 4; ++i) w.left[i] = w.right[i] = 0.0f;
  return w;
}

static float toward(float from, float to, float max_step) {
  if (to > from + max_step) return from + max_step;
  if (to < from - max_step) return from - max_step;
  return to;
}

WheelSet limit_outputs(const WheelSet& previous, const WheelSet& target, OutputMode mode, const OutputLimits& lim,
                       float dt) {
  if (mode == OutputMode::HardStop) return zero_wheels();
  WheelSet out;
  const float step = (mode == OutputMode::Ramp ? lim.ramp : lim.accel_max) * dt;
  for (uint8_t i = 0; i < 4; ++i) {
    const float tl = mode == OutputMode::Ramp ? 0.0f : sm::clamp(target.left[i], -lim.rate_max, lim.rate_max);
    const float tr = mode == OutputMode::Ramp ? 0.0f : sm::clamp(target.right[i], -lim.rate_max, lim.rate_max);
    out.left[i] = sm::clamp(toward(previous.left[i], tl, step), -lim.rate_max, lim.rate_max);
    out.right[i] = sm::clamp(toward(previous.right[i], tr, step), -lim.rate_max, lim.rate_max);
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
