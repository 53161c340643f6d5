#include "app/supervisor.hpp"

#include "htetro/scalar_math.hpp"

namespace htetro {
namespace fw {

namespace {
int16_t clamp16(int32_t v, int16_t m) {
  return static_cast<int16_t>(v > m ? m : (v < -m ? -m : v));
}
}  // namespace

WheelSet zero_wheels() {
  WheelSet w;
  for (uint8_t i = 0; i < 4; ++i) w.left[i] = w.right[i] = 0.0f;
  return w;
}

int16_t mrad_from_rad(float rad_s) {
  const float m = rad_s * 1000.0f;
  if (!(m == m)) return 0;  // NaN
  if (m >= static_cast<float>(kMradMax)) return kMradMax;
  if (m <= -static_cast<float>(kMradMax)) return -kMradMax;
  return static_cast<int16_t>(m >= 0.0f ? m + 0.5f : m - 0.5f);
}

int16_t mrad_toward_zero(float rad_s) {
  const float m = rad_s * 1000.0f;
  if (!(m == m)) return 0;  // NaN
  if (m >= static_cast<float>(kMradMax)) return kMradMax;
  if (m <= -static_cast<float>(kMradMax)) return -kMradMax;
  return static_cast<int16_t>(m);  // truncation: toward zero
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
  WheelRates out = zero_rates();
  if (mode == OutputMode::HardStop) return out;
  const int32_t step = mode == OutputMode::Ramp ? lim.ramp_step : lim.track_step;
  // The eight wheels as two sides of four (one loop body: small flash).
  const int16_t* const prev[2] = {previous.left, previous.right};
  const int16_t* const goal[2] = {target.left, target.right};
  int16_t* const res[2] = {out.left, out.right};
  // Targets, clamped to the rate limit; each change as a magnitude (<= 65534:
  // 16 bits) and a sign; the largest change any wheel asks.
  uint16_t mag[2][4];
  uint8_t negative = 0;  ///< bit 4 s + i: that change is negative
  uint16_t largest = 0;
  for (uint8_t s = 0; s < 2; ++s) {
    for (uint8_t i = 0; i < 4; ++i) {
      const int16_t g = mode == OutputMode::Ramp ? 0 : clamp16(goal[s][i], lim.rate_max);
      const int32_t d = static_cast<int32_t>(g) - prev[s][i];
      if (d < 0) negative |= static_cast<uint8_t>(1u << (4 * s + i));
      mag[s][i] = static_cast<uint16_t>(d < 0 ? -d : d);
      if (mag[s][i] > largest) largest = mag[s][i];
    }
  }
  // One common fraction of the change for all eight wheels: clipping each
  // wheel on its own would change the ratios between the wheels (the
  // module speeds and steering rates the core computed together, section
  // III-C) and make the modules scrub against each other. k = step /
  // largest in Q16, rounded down (step < largest <= 65534: no overflow in
  // 32 unsigned bits); the wheels with the largest change move by exactly
  // step, the others by their change x k rounded to nearest, which is
  // below step (an integer above a smaller real never rounds past it).
  const bool slew = static_cast<int32_t>(largest) > step;
  const uint32_t k = slew ? (static_cast<uint32_t>(step) << 16) / largest : 0;
  for (uint8_t s = 0; s < 2; ++s) {
    for (uint8_t i = 0; i < 4; ++i) {
      uint16_t m = mag[s][i];
      if (slew)
        m = m == largest ? static_cast<uint16_t>(step) : static_cast<uint16_t>((m * k + 0x8000u) >> 16);
      const int32_t d = (negative & (1u << (4 * s + i))) ? -static_cast<int32_t>(m) : m;
      res[s][i] = clamp16(prev[s][i] + d, lim.rate_max);
    }
  }
  return out;
}

WheelRates stop_by_deadline(const WheelRates& previous, int32_t remaining_us, uint32_t dt_us) {
  if (remaining_us <= static_cast<int32_t>(dt_us)) return zero_rates();
  // Every wheel x (1 - dt / remaining) is the ramp toward zero with the
  // step dt / remaining of the largest rate: limit_outputs' one common
  // fraction. largest x dt <= 32767 x 100,000 (5 periods) < 2^32.
  uint16_t largest = 0;
  const int16_t* const prev[2] = {previous.left, previous.right};
  for (uint8_t s = 0; s < 2; ++s) {
    for (uint8_t i = 0; i < 4; ++i) {
      const int16_t v = prev[s][i];
      const uint16_t a = static_cast<uint16_t>(v < 0 ? -v : v);
      if (a > largest) largest = a;
    }
  }
  const uint32_t rem = static_cast<uint32_t>(remaining_us);
  const RateLimits lim = {kMradMax, 0,
                          static_cast<int32_t>((static_cast<uint32_t>(largest) * dt_us + rem / 2u) / rem)};
  return limit_outputs(previous, zero_rates(), OutputMode::Ramp, lim);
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
