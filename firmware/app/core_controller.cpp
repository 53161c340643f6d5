#include "app/core_controller.hpp"

#include "app/supervisor.hpp"  // mrad_from_rad
#include "htetro/link/telemetry.hpp"

namespace htetro {
namespace fw {

CoreController::CoreController()
    : geometry_(shape_geometry<float>(Shape::O, params_.block_side)),
      icr_path_(transient_mode_is_icr_path(params_)) {
  fixed_.set_params(fixed::fixed_params(params_));
  fixed_.set_geometry(fixed::fixed_geometry(geometry_));
  float_.set_params(params_);
  float_.set_shape(Shape::O);
  last_ = fixed::FixedCommand();
}

void CoreController::set_params(const RobotParams<float>& p) {
  params_ = p;
  geometry_ = shape_geometry<float>(geometry_.shape, params_.block_side);
  icr_path_ = transient_mode_is_icr_path(params_);
  fixed_.set_params(fixed::fixed_params(params_));
  fixed_.set_geometry(fixed::fixed_geometry(geometry_));
  float_.set_params(params_);
  float_.set_shape(geometry_.shape);
}

void CoreController::set_shape(Shape s) {
  geometry_ = shape_geometry<float>(s, params_.block_side);
  fixed_.set_geometry(fixed::fixed_geometry(geometry_));
  float_.set_shape(s);
}

// The ICR-path mode's float tick (out of line: its frame, ModuleCommand and
// the float conversions, would otherwise widen the fixed tick's).
void CoreController::step_icr_path(const BodyTwist<float>& cmd, const fixed::Angle beta[kModuleCount],
                                   uint32_t dt_us, CoreOutput* out, const WheelRates* applied,
                                   int32_t step_mrad) {
  float b[kModuleCount];
  for (uint8_t i = 0; i < kModuleCount; ++i) b[i] = fixed::angle_to_rad(beta[i]);
  const float dt = static_cast<float>(dt_us) * 1e-6f;
  // The supervisor's slew as the core sees it: one mrad/s less than its
  // step, for the rounding of the float rates to mrad/s.
  WheelSlew<float> slew;
  if (applied != nullptr) {
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      slew.left[i] = static_cast<float>(applied->left[i]) * 1e-3f;
      slew.right[i] = static_cast<float>(applied->right[i]) * 1e-3f;
    }
    slew.step = static_cast<float>(step_mrad > 1 ? step_mrad - 1 : 0) * 1e-3f;
  }
  const ModuleCommand<float> c = float_.step(cmd, b, dt, applied != nullptr ? &slew : nullptr);
  out->finite = true;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    out->finite = out->finite && sm::is_finite(c.wheels.left[i]) && sm::is_finite(c.wheels.right[i]);
    out->left_mrad[i] = mrad_from_rad(c.wheels.left[i]);
    out->right_mrad[i] = mrad_from_rad(c.wheels.right[i]);
    out->beta_d_e4[i] = link::quantize(c.target[i].beta_d, link::kSteerPerLsb);
    out->beta_dot[i] = c.transient.beta_dot[i];
    last_phi_[i] = geometry_.alpha[i] + b[i] + c.transient.beta_dot[i] * dt;
    last_moving_[i] = c.speed[i] != 0.0f || c.transient.beta_dot[i] != 0.0f;
  }
  out->scale_e4 = link::quantize(c.wheels.propulsion_scale, link::kScalePerLsb);
  out->transient_mode = static_cast<uint8_t>(c.transient.mode);
  if (!out->finite) {
    for (uint8_t i = 0; i < kModuleCount; ++i) out->left_mrad[i] = out->right_mrad[i] = 0;
  }
}

void CoreController::step(const BodyTwist<float>& cmd, const fixed::Angle beta[kModuleCount], uint32_t dt_us,
                          CoreOutput* out, const WheelRates* applied, int32_t step_mrad) {
  last_was_float_ = icr_path_;
  if (last_was_float_) {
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
  for (uint8_t i = 0; i < kModuleCount; ++i) out->beta_dot[i] = fixed::from_q16(last_.beta_dot[i]);
  out->finite = true;  // integers
  out->scale_e4 = e4_from_scale_q30(last_.propulsion_scale);
  out->transient_mode = static_cast<uint8_t>(last_.mode);
}

int16_t CoreController::measure_residual_e4() const {
  if (last_was_float_) {
    return link::quantize(
        normals_concurrency(geometry_, last_phi_, last_moving_, params_.parallel_tolerance).residual_rad,
        link::kScalePerLsb);
  }
  fixed::Angle phi_next[kModuleCount];
  const fixed::FixedGeometry& g = fixed_.geometry();
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    phi_next[i] = fixed::angle_add(fixed::angle_add(last_beta_[i], g.alpha[i]), last_.delta[i]);
  }
  // An Angle in [0, pi/2]: at most 15708 e4.
  return e4_from_angle(
      fixed::residual_angle(g.x, g.y, phi_next, last_.moving, fixed_.params().parallel_tolerance));
}

}  // namespace fw
}  // namespace htetro
