// The firmware's door to the core: the fixed-point layer-2 ticks behind
// the interface the firmware and its parameter code use (params(),
// set_params(), set_shape(), reset()): the paper's transients
// (htetro/fixed/fixed_controller.hpp) and, with transient_mode 1, the
// ICR-path transients (htetro/fixed/fixed_icr_path.hpp, the port of
// icr_path_transient.hpp). No float on either tick. The same code runs on
// the AVR and natively (SITL, tests), so the simulated firmware computes
// what the board computes. The ICR-path mode is a build capability
// (HTETRO_FW_ICR_PATH, app/icr_path_tick.hpp): built without it the
// controller runs the paper's tick whatever transient_mode says.
//
// Conversions at the boundary: the twist [m/s, rad/s] and dt in; wheel
// rates out in integer mrad/s for the supervisor (from Q16 without float),
// steering rates in Q16 rad/s (the hinge mover's and the diagnostics' float
// only where they read them), the targets and the propulsion scale in
// telemetry's integer units (no float on the way). The steering angles come
// in as binary angles (the integer calibration's 1e-4 rad steps converted
// without float). The ICR path's slew input (the supervisor's last output
// and track step, mrad/s) goes in as Q16 rad/s, also without float.
//
// The non-concurrency of the commanded headings (telemetry's residual_rad)
// is not part of the ticks: measure_residual_e4() computes it from the last
// step, on the ticks the firmware chooses (one in ten), in fixed point
// (htetro/fixed/fixed_concurrency.hpp) after either tick.
#pragma once

#include <stdint.h>

#include "app/icr_path_tick.hpp"
#include "app/supervisor.hpp"
#include "htetro/fixed/fixed_concurrency.hpp"
#include "htetro/fixed/fixed_controller.hpp"
#include "htetro/params.hpp"
#include "htetro/shape.hpp"
#include "htetro/twist.hpp"

namespace htetro {
namespace fw {

struct CoreOutput {
  int16_t left_mrad[kModuleCount];  ///< wheel rates [mrad/s], rounded half away from zero
  int16_t right_mrad[kModuleCount];
  bool finite;  ///< always true: both ticks are integer (kept for the firmware's fault check)
  int16_t beta_d_e4[kModuleCount];  ///< steering targets [1e-4 rad] (telemetry's unit)
  int32_t beta_dot[kModuleCount];   ///< steering rates [rad/s], Q16 (x / 65536 rad/s)
  int16_t scale_e4;                 ///< propulsion scale [1e-4] (telemetry's unit)
  uint8_t transient_mode;           ///< htetro::TransientMode
};

/// A steering rate of CoreOutput (Q16 rad/s) in rad/s, for the consumers
/// that work in float (hinge mover, diagnostics, host tools).
inline float beta_dot_rad_s(int32_t q16) {
  return static_cast<float>(q16) * (1.0f / 65536.0f);
}

/// mrad/s -> Q16 rad/s (x 65.536 = x 66 - x 30409 / 2^16: one inline
/// 32 x 16 multiply, no float), within 1 + |mrad| / 200,000 Q16 units of
/// the exact value (two, 3e-5 rad/s, up to 200,000 mrad/s), odd
/// (q16_from_mrad(-m) = -q16_from_mrad(m)). For the ICR path's slew input
/// (|mrad| < 2^22).
inline int32_t q16_from_mrad(int32_t mrad) {
  const int32_t m = mrad < 0 ? -mrad : mrad;
  const int32_t q = m * 66 - fixed::mul_s16<16>(m, 30409);
  return mrad < 0 ? -q : q;
}

class CoreController {
 public:
  CoreController();

  const RobotParams<float>& params() const { return params_; }
  /// Replaces the parameters (geometry recomputed for the block side); resets.
  void set_params(const RobotParams<float>& p);
  /// Sets the active shape; resets the transient state.
  void set_shape(Shape s);
  /// Resets the transient state of both ticks.
  void reset() {
    fixed_.reset();
    icr_.reset();
  }
  const ShapeGeometry<float>& geometry() const { return geometry_; }
  /// The ICR-path mode's part (built with it: its tick is icr_path().path()).
  const IcrPathTick& icr_path() const { return icr_; }

  /// One tick: twist [m/s, rad/s], measured angles, dt = period_us x ticks [us].
  /// applied: the wheel rates the supervisor sent on the last tick and
  /// step_mrad its track step this tick [mrad/s] (nullptr: unknown); the
  /// ICR-path mode then commands only what the supervisor passes unchanged
  /// (FixedIcrPath::step's slew), the paper's tick ignores them.
  void step(const BodyTwist<float>& cmd, const fixed::Angle beta[kModuleCount], uint32_t dt_us,
            CoreOutput* out, const WheelRates* applied = nullptr, int32_t step_mrad = 0);
  /// Non-concurrency of the headings the last step commands, in
  /// telemetry's residual_e4 unit [1e-4 rad], rounded to nearest, in
  /// integers (residual_angle, e4_from_angle): after the paper's tick its
  /// moving modules, after the ICR path's the set it drives (use).
  int16_t measure_residual_e4() const;

 private:
  /// The ICR path's geometry from the paper's tick's (set-up time).
  void set_icr_geometry() { icr_.set_geometry(fixed_.geometry()); }

  RobotParams<float> params_;
  ShapeGeometry<float> geometry_;
  bool icr_path_;  ///< transient_mode_is_icr_path(params_) and the mode built, kept with params_
  fixed::FixedController fixed_;
  fixed::FixedCommand last_;
  fixed::Angle last_beta_[kModuleCount] = {0, 0, 0, 0};
  IcrPathTick icr_;  ///< the ICR-path mode's tick (empty when not built)
  bool last_was_icr_ = false;
};

/// Q16 rad/s -> mrad/s rounded half away from zero (mrad_from_rad's
/// rounding, exact: q16 x 1000 / 2^16 = q16 x 125 / 2^13), saturated to
/// +-kMradMax. No float: one inline 32 x 16 multiply (inline: eight a tick,
/// the call and its register saves cost more than the body).
HTETRO_FIXED_INLINE int16_t mrad_from_q16(int32_t q16) {
  const int32_t m = q16 < 0 ? -q16 : q16;  // |q16| < 2^31 (the core clamps to +-wheel_rate_max)
  // floor(2 x) by one 32 x 16 multiply (x = m x 1000 / 2^16), then floor(x + 1/2).
  const int32_t r = (fixed::mul_s16<15>(m, 1000) + 1) >> 1;
  const int32_t c = r > 32767 ? 32767 : r;
  return static_cast<int16_t>(q16 < 0 ? -c : c);
}
/// hi x b for a signed 16-bit hi and an unsigned 16-bit b, exact (the
/// product fits int32 for |hi| < 2^15, b < 2^16): one inline 16 x 16
/// multiply and the sign's correction (avr-gcc calls __mulsi3 or
/// __muluhisi3 for the plain expression).
HTETRO_FIXED_INLINE int32_t mul_s16_u16(int16_t hi, uint16_t b) {
  const uint32_t p = fixed::mul16(static_cast<uint16_t>(hi), b);
  return static_cast<int32_t>(hi < 0 ? p - (static_cast<uint32_t>(b) << 16) : p);
}
/// Binary angle (2^32 a turn) -> 1e-4 rad, rounded to nearest, in integers:
/// a x 2 pi 1e4 / 2^32 with a = hi 2^16 + lo, 2 pi 1e4 = 62832 - 9629 / 2^16.
HTETRO_FIXED_INLINE int16_t e4_from_angle(fixed::Angle a) {
  const uint32_t u = static_cast<uint32_t>(a);
  const int16_t hi = static_cast<int16_t>(static_cast<uint16_t>(u >> 16));  // -32768 .. 32767
  const uint16_t lo = static_cast<uint16_t>(u);
  const int32_t scaled = mul_s16_u16(hi, 62832u) + static_cast<int32_t>(fixed::mul16(lo, 62832u) >> 16) -
                         (mul_s16_u16(hi, 9629u) >> 16);
  return static_cast<int16_t>((scaled + int32_t{0x8000}) >> 16);
}
/// Q30 propulsion scale in [0, 1] -> 1e-4, rounded: s x 1e4 / 2^30 as
/// floor(s x 10000 / 2^16) (one inline 32 x 16 multiply), then / 2^14
/// rounded half up from its bytes (no library multiply, no shift loop).
/// Inline, and the common scale 1 without the multiply (a call of ~120
/// cycles a tick before).
HTETRO_FIXED_INLINE int16_t e4_from_scale_q30(int32_t s) {
  if (s == fixed::kQ30One) return 10000;
  const int32_t x = fixed::mul_s16<16>(s, 10000);  // 0 .. 163840000
  return static_cast<int16_t>(fixed::bits16<14>(static_cast<uint32_t>(x) + 8192u));
}
/// dt [us] -> Q16 s, rounded (no division).
inline int32_t dt_q16_from_us(uint32_t dt_us) {
  // 2^16 / 1e6 = 0.065536 = 4295 / 65536 (+0.0001 %); dt_us <= 10^6.
  // floor((dt_us 4295 + 2^15) / 2^16) = (floor(dt_us 4295 / 2^15) + 1) >> 1:
  // one inline 32 x 16 multiply (the plain product called __muluhisi3).
  return (fixed::mul_s16<15>(static_cast<int32_t>(dt_us), 4295) + 1) >> 1;
}

}  // namespace fw
}  // namespace htetro
