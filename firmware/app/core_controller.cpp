#include "app/core_controller.hpp"

namespace htetro {
namespace fw {

CoreController::CoreController()
    : geometry_(shape_geometry<float>(Shape::O, params_.block_side)),
      icr_path_(IcrPathTick::kBuilt && transient_mode_is_icr_path(params_)) {
  fixed_.set_params(fixed::fixed_params(params_));
  fixed_.set_geometry(fixed::fixed_geometry(geometry_));
  icr_.set_params(params_, fixed_.geometry());
  last_ = fixed::FixedCommand();
}

// Both ticks get the new parameters and start afresh (set_params and
// set_geometry reset their transients), so a switch of transient_mode in the
// middle of a transient starts the new mode's from the measured angles.
void CoreController::set_params(const RobotParams<float>& p) {
  params_ = p;
  geometry_ = shape_geometry<float>(geometry_.shape, params_.block_side);
  icr_path_ = IcrPathTick::kBuilt && transient_mode_is_icr_path(params_);
  fixed_.set_params(fixed::fixed_params(params_));
  fixed_.set_geometry(fixed::fixed_geometry(geometry_));
  icr_.set_params(params_, fixed_.geometry());
}

void CoreController::set_shape(Shape s) {
  geometry_ = shape_geometry<float>(s, params_.block_side);
  fixed_.set_geometry(fixed::fixed_geometry(geometry_));
  set_icr_geometry();
}

void CoreController::step(const BodyTwist<float>& cmd, const fixed::Angle beta[kModuleCount], uint32_t dt_us,
                          CoreOutput* out, const WheelRates* applied, int32_t step_mrad) {
  last_was_icr_ = icr_path_;
  if (last_was_icr_) {
    icr_.step(cmd, beta, dt_us, out, applied, step_mrad);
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
  if (last_was_icr_) return icr_.measure_residual_e4(g);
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
