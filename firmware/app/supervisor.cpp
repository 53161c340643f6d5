#include "app/supervisor.hpp"

#include "htetro/fixed/fixed_math.hpp"  // mul16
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

namespace {
/// floor(num x 2^16 / den) for num < den (the result fits 16 bits): a
/// 16-step restoring division, ~4x cheaper on the AVR than libgcc's 32-bit
/// __udivmodsi4 (which would run 32 steps).
uint16_t q16_ratio(uint16_t num, uint16_t den) {
  uint32_t r = num;  // < den: r << 1 < 2^17
  uint16_t q = 0;
  for (uint8_t b = 0; b < 16; ++b) {
    r <<= 1;
    q = static_cast<uint16_t>(q << 1);
    if (r >= den) {
      r -= den;
      q = static_cast<uint16_t>(q | 1u);
    }
  }
  return q;
}

/// |goal - prev| (< 2^16) and its sign into bit `bit` of *negative.
inline uint16_t change_of(int16_t prev, int16_t goal, uint8_t bit, uint8_t* negative) {
  if (goal >= prev) return static_cast<uint16_t>(static_cast<uint16_t>(goal) - static_cast<uint16_t>(prev));
  *negative = static_cast<uint8_t>(*negative | bit);
  return static_cast<uint16_t>(static_cast<uint16_t>(prev) - static_cast<uint16_t>(goal));
}

inline int16_t clamp_rate(int16_t v, int16_t m) {
  return v > m ? m : (v < -m ? static_cast<int16_t>(-m) : v);
}

/// prev moved by m (negative when `neg`), clamped to +-m_max.
inline int16_t moved(int16_t prev, uint16_t m, bool neg, int16_t m_max) {
  const int32_t v = neg ? static_cast<int32_t>(prev) - m : static_cast<int32_t>(prev) + m;
  return clamp16(v, m_max);
}
}  // namespace

WheelRates limit_outputs(const WheelRates& previous, const WheelRates& target, OutputMode mode,
                         const RateLimits& lim) {
  WheelRates out = zero_rates();
  if (mode == OutputMode::HardStop) return out;
  const bool ramp = mode == OutputMode::Ramp;
  const int32_t step = ramp ? lim.ramp_step : lim.track_step;
  const int16_t rate_max = lim.rate_max;
  // Targets, clamped to the rate limit; each change as a magnitude (<= 65534:
  // 16 bits) and a sign (bit i: left wheel i, bit 4 + i: right wheel i); the
  // largest change any wheel asks. Left and right side by side in one loop
  // (16-bit arithmetic: the AVR's native width).
  uint16_t mag_l[4], mag_r[4];
  uint8_t negative = 0;
  uint16_t largest = 0;
  uint8_t bit = 1;  // 1 << i (a variable shift is a loop on the AVR)
  for (uint8_t i = 0; i < 4; ++i, bit = static_cast<uint8_t>(bit << 1)) {
    const int16_t gl = ramp ? 0 : clamp_rate(target.left[i], rate_max);
    const int16_t gr = ramp ? 0 : clamp_rate(target.right[i], rate_max);
    mag_l[i] = change_of(previous.left[i], gl, bit, &negative);
    mag_r[i] = change_of(previous.right[i], gr, static_cast<uint8_t>(bit << 4), &negative);
    if (mag_l[i] > largest) largest = mag_l[i];
    if (mag_r[i] > largest) largest = mag_r[i];
  }
  // One common fraction of the change for all eight wheels: clipping each
  // wheel on its own would change the ratios between the wheels (the
  // module speeds and steering rates the core computed together, section
  // III-C) and make the modules scrub against each other. k = step /
  // largest in Q16, rounded down (0 <= step < largest <= 65534: k < 2^16);
  // the wheels with the largest change move by exactly step, the others by
  // their change x k rounded to nearest (m x k + 2^15 < step x 2^16 + 2^15
  // < 2^32: one inline 16 x 16 multiply), which is below step (an integer
  // above a smaller real never rounds past it). A negative step (outside
  // the contract) holds every wheel.
  const int32_t held_step = step < 0 ? 0 : step;
  const bool slew = static_cast<int32_t>(largest) > held_step;
  const uint16_t k = slew ? q16_ratio(static_cast<uint16_t>(held_step), largest) : 0;
  for (uint8_t i = 0; i < 4; ++i) {
    uint16_t ml = mag_l[i], mr = mag_r[i];
    if (slew) {
      ml = ml == largest ? static_cast<uint16_t>(held_step)
                         : static_cast<uint16_t>((fixed::mul16(ml, k) + 0x8000u) >> 16);
      mr = mr == largest ? static_cast<uint16_t>(held_step)
                         : static_cast<uint16_t>((fixed::mul16(mr, k) + 0x8000u) >> 16);
    }
    out.left[i] = moved(previous.left[i], ml, (negative & 0x01u) != 0, rate_max);
    out.right[i] = moved(previous.right[i], mr, (negative & 0x10u) != 0, rate_max);
    negative = static_cast<uint8_t>(negative >> 1);  // wheel i + 1's signs to bits 0 and 4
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
