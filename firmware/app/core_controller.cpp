#include "app/core_controller.hpp"

namespace htetro {
namespace fw {

CoreController::CoreController()
    : geometry_(shape_geometry<float>(Shape::O, params_.block_side)),
      icr_path_(transient_mode_is_icr_path(params_)),
      last_icr_() {
  fixed_.set_params(fixed::fixed_params(params_));
  fixed_.set_geometry(fixed::fixed_geometry(geometry_));
  icr_.set_params(fixed::fixed_icr_params(params_));
  set_icr_geometry();
  last_ = fixed::FixedCommand();
}

// Both ticks get the new parameters and start afresh (set_params and
// set_geometry reset their transients), so a switch of transient_mode in the
// middle of a transient starts the new mode's from the measured angles.
void CoreController::set_params(const RobotParams<float>& p) {
  params_ = p;
  geometry_ = shape_geometry<float>(geometry_.shape, params_.block_side);
  icr_path_ = transient_mode_is_icr_path(params_);
  fixed_.set_params(fixed::fixed_params(params_));
  fixed_.set_geometry(fixed::fixed_geometry(geometry_));
  icr_.set_params(fixed::fixed_icr_params(params_));
  set_icr_geometry();
}

void CoreController::set_shape(Shape s) {
  geometry_ = shape_geometry<float>(s, params_.block_side);
  fixed_.set_geometry(fixed::fixed_geometry(geometry_));
  set_icr_geometry();
}

void CoreController::step_icr_path(const BodyTwist<float>& cmd, const fixed::Angle beta[kModuleCount],
                                   uint32_t dt_us, CoreOutput* out, const WheelRates* applied,
                                   int32_t step_mrad) {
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
  icr_.step(t, beta, dt_q16_from_us(dt_us), applied != nullptr ? &slew : nullptr, &last_icr_);
  const fixed::FixedIcrCommand& c = last_icr_;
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

void CoreController::step(const BodyTwist<float>& cmd, const fixed::Angle beta[kModuleCount], uint32_t dt_us,
                          CoreOutput* out, const WheelRates* applied, int32_t step_mrad) {
  last_was_icr_ = icr_path_;
  if (last_was_icr_) {
    step_icr_path(cmd, beta, dt_us, out, applied, step_mrad);
    return;
  }
  const fixed::FixedTwist t = {fixed::to_q16(cmd.vx), fixed::to_q16(cmd.vy), fixed::to_q16(cmd.omega)};
  fixed_.step(t, beta, dt_q16_from_us(dt_us), &last_);
  // One conversion a loop: few values live at once (no stack spills on the AVR).
  for (uint8_t i = 0; i < kModuleCount; ++i) last_beta_[i] = beta[i];
  for (uint8_t i = 0; i < kModuleCount; ++i) out->left_mrad[i] = mrad_from_q16(last_.left[i]);
  for (uint8_t i = 0; i < kModuleCount; ++i) out->right_mrad[i] = mrad_from_q16(last_.right[i]);
  for (uint8_t i = 0; i < kModuleCount; ++i) out->beta_d_e4[i] = e4_from_angle(last_.beta_d[i]);
  for (uint8_t i = 0; i < kModuleCount; ++i) out->beta_dot[i] = last_.beta_dot[i];
  out->finite = true;  // integers
  out->scale_e4 = e4_from_scale_q30(last_.propulsion_scale);
  out->transient_mode = static_cast<uint8_t>(last_.mode);
}

int16_t CoreController::measure_residual_e4() const {
  const fixed::FixedGeometry& g = fixed_.geometry();
  if (last_was_icr_) {  // the headings the ICR path commands for the end of the tick
    return e4_from_angle(
        fixed::residual_angle(g.x, g.y, last_icr_.phi_next, last_icr_.use, icr_.params().parallel_tolerance));
  }
  fixed::Angle phi_next[kModuleCount];
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    phi_next[i] = fixed::angle_add(fixed::angle_add(last_beta_[i], g.alpha[i]), last_.delta[i]);
  }
  // An Angle in [0, pi/2]: at most 15708 e4.
  return e4_from_angle(
      fixed::residual_angle(g.x, g.y, phi_next, last_.moving, fixed_.params().parallel_tolerance));
}

}  // namespace fw
}  // namespace htetro
