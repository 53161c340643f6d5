// IcrPathTick's tick (app/icr_path_tick.hpp): compiled only with
// HTETRO_FW_ICR_PATH = 1; the class is empty and inline otherwise.
#include "app/icr_path_tick.hpp"

#if HTETRO_FW_ICR_PATH
#include "app/core_controller.hpp"

namespace htetro {
namespace fw {

void IcrPathTick::step(const BodyTwist<float>& cmd, const fixed::Angle beta[kModuleCount], uint32_t dt_us,
                       CoreOutput* out, const WheelRates* applied, int32_t step_mrad) {
  // The supervisor's slew as the core sees it: one mrad/s less than its
  // step, for the rounding of the Q16 rates to mrad/s (half a mrad/s) and of
  // the applied rates to Q16 (below 0.02 mrad/s).
  fixed::FixedSlew slew;
  if (applied != nullptr) {
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      slew.left[i] = q16_from_mrad(applied->left[i]);
      slew.right[i] = q16_from_mrad(applied->right[i]);
    }
    slew.step = q16_from_mrad(step_mrad > 1 ? step_mrad - 1 : 0);
  }
  const fixed::FixedTwist t = {fixed::to_q16(cmd.vx), fixed::to_q16(cmd.vy), fixed::to_q16(cmd.omega)};
  icr_.step(t, beta, dt_q16_from_us(dt_us), applied != nullptr ? &slew : nullptr, &last_);
  const fixed::FixedIcrCommand& c = last_;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    out->left_mrad[i] = mrad_from_q16(c.wheels.left[i]);
    out->right_mrad[i] = mrad_from_q16(c.wheels.right[i]);
    out->beta_d_e4[i] = e4_from_angle(c.beta_d[i]);
    out->beta_dot[i] = c.beta_dot[i];
  }
  out->finite = true;  // integers
  out->scale_e4 = e4_from_scale_q30(c.wheels.propulsion_scale);
  out->transient_mode = static_cast<uint8_t>(c.mode);
}

int16_t IcrPathTick::measure_residual_e4(const fixed::FixedGeometry& g) const {
  return e4_from_angle(
      fixed::residual_angle(g.x, g.y, last_.phi_next, last_.use, icr_.params().parallel_tolerance));
}

}  // namespace fw
}  // namespace htetro
#endif
