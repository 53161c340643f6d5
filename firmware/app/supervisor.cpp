#include "app/supervisor.hpp"

#include "htetro/scalar_math.hpp"

namespace htetro {
namespace fw {

namespace {
int32_t abs32(int32_t v) { return v < 0 ? -v : v; }
int16_t clamp16(int32_t v, int16_t m) { return static_cast<int16_t>(v > m ? m : (v < -m ? -m : v)); }
/// v x k / 2^15 rounded to nearest (half away from zero); 0 <= k <= 2^15.
int16_t scale_q15(int16_t v, int32_t k) {
  const int32_t a = ((v < 0 ? -static_cast<int32_t>(v) : v) * k + 0x4000) >> 15;
  return static_cast<int16_t>(v < 0 ? -a : a);
}
}  // namespace

WheelSet zero_wheels() {
  WheelSet w;
  for (uint8_t i = 0; i < 4; ++i) w.left[i] = w.right[i] = 0.0f;
  return w;
}

WheelRates zero_rates() {
  WheelRates w;
  for (uint8_t i = 0; i < 4; ++i) w.left[i] = w.right[i] = 0;
  return w;
}

int16_t mrad_from_rad(float rad_s) {
  const float m = rad_s * 1000.0f;
  if (!(m == m)) return 0;  // NaN
  if (m >= static_cast<float>(kMradMax)) return kMradMax;
  if (m <= -static_cast<float>(kMradMax)) return -kMradMax;
  return static_cast<int16_t>(m >= 0.0f ? m + 0.5f : m - 0.5f);
}

WheelRates rates_from(const WheelSet& w) {
  WheelRates r;
  for (uint8_t i = 0; i < 4; ++i) {
    r.left[i] = mrad_from_rad(w.left[i]);
    r.right[i] = mrad_from_rad(w.right[i]);
  }
  return r;
}

WheelSet wheels_from(const WheelRates& r) {
  WheelSet w;
  for (uint8_t i = 0; i < 4; ++i) {
    w.left[i] = static_cast<float>(r.left[i]) / 1000.0f;
    w.right[i] = static_cast<float>(r.right[i]) / 1000.0f;
  }
  return w;
}

WheelRates limit_outputs(const WheelRates& previous, const WheelRates& target, OutputMode mode,
                         const RateLimits& lim) {
  if (mode == OutputMode::HardStop) return zero_rates();
  const int32_t step = mode == OutputMode::Ramp ? lim.ramp_step : lim.track_step;
  // Targets, clamped to the rate limit, their changes, and the largest change any wheel asks.
  int32_t delta[8];
  int32_t largest = 0;
  for (uint8_t i = 0; i < 4; ++i) {
    const int16_t gl = mode == OutputMode::Ramp ? 0 : clamp16(target.left[i], lim.rate_max);
    const int16_t gr = mode == OutputMode::Ramp ? 0 : clamp16(target.right[i], lim.rate_max);
    delta[i] = static_cast<int32_t>(gl) - previous.left[i];
    delta[4 + i] = static_cast<int32_t>(gr) - previous.right[i];
    if (abs32(delta[i]) > largest) largest = abs32(delta[i]);
    if (abs32(delta[4 + i]) > largest) largest = abs32(delta[4 + i]);
  }
  // One common fraction of the change for all eight wheels: clipping each
  // wheel on its own would change the ratios between the wheels (the
  // module speeds and steering rates the core computed together, section
  // III-C) and make the modules scrub against each other. k = step /
  // largest in Q16, rounded down (step < largest <= 65534: no overflow in
  // 32 unsigned bits); the wheels with the largest change move by exactly
  // step, the others by their change x k rounded to nearest, which is
  // below step (an integer above a smaller real never rounds past it).
  if (largest > step) {
    const uint32_t k = (static_cast<uint32_t>(step) << 16) / static_cast<uint32_t>(largest);
    for (uint8_t j = 0; j < 8; ++j) {
      const uint32_t a = static_cast<uint32_t>(abs32(delta[j]));
      const int32_t scaled =
          a == static_cast<uint32_t>(largest) ? step : static_cast<int32_t>((a * k + 0x8000u) >> 16);
      delta[j] = delta[j] < 0 ? -scaled : scaled;
    }
  }
  WheelRates out;
  for (uint8_t i = 0; i < 4; ++i) {
    out.left[i] = clamp16(previous.left[i] + delta[i], lim.rate_max);
    out.right[i] = clamp16(previous.right[i] + delta[4 + i], lim.rate_max);
  }
  return out;
}

WheelRates stop_by_deadline(const WheelRates& previous, int32_t remaining_us, uint32_t dt_us) {
  if (remaining_us <= static_cast<int32_t>(dt_us)) return zero_rates();
  // keep = 1 - dt / remaining in Q15 (dt <= 5 periods = 100,000 us: the
  // shifted dt stays below 2^32); products rounded to nearest.
  const int32_t keep =
      32768 - static_cast<int32_t>((dt_us << 15) / static_cast<uint32_t>(remaining_us));
  WheelRates out;
  for (uint8_t i = 0; i < 4; ++i) {
    out.left[i] = scale_q15(previous.left[i], keep);
    out.right[i] = scale_q15(previous.right[i], keep);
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

bool all_zero(const WheelRates& w) {
  for (uint8_t i = 0; i < 4; ++i) {
    if (w.left[i] != 0 || w.right[i] != 0) return false;
  }
  return true;
}

bool all_zero(const WheelSet& w) {
  for (uint8_t i = 0; i < 4; ++i) {
    if (w.left[i] != 0.0f || w.right[i] != 0.0f) return false;
  }
  return true;
}

}  // namespace fw
}  // namespace htetro
