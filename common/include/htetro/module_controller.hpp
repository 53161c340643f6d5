// The module-level controller: one tick of layer 2, its steering transients
// and the constrained velocity controller, for all four modules. This is the
// one implementation the firmware, the simulator and every test run.
//
// Per tick (dt [s]):
//   1. targets beta_i,d and speeds from the commanded body twist (layer 2);
//   2. steering rates from SteeringTransient (parallel PID or lambda);
//   3. propulsion: each module's target speed projected on its current
//      heading, v_i = v_i,d cos(beta_i,e), so a module that still points the
//      wrong way does not push across its wheels;
//   4. wheel rates with the common propulsion scale (section III-C).
#pragma once

#include "htetro/module_targets.hpp"
#include "htetro/params.hpp"
#include "htetro/shape.hpp"
#include "htetro/steering_transient.hpp"
#include "htetro/twist.hpp"
#include "htetro/wheel_rates.hpp"

namespace htetro {

template <typename T>
struct ModuleCommand {
  WheelRates<T> wheels;          ///< the output to the motors [rad/s]
  TransientOutput<T> transient;  ///< steering rates, errors, mode, residual
  ModuleTarget<T> target[kModuleCount];  ///< beta_i,d and v_i,d
  T speed[kModuleCount];         ///< commanded module speeds after projection and scale [m/s]
};

template <typename T>
class ModuleController {
 public:
  ModuleController() : geometry_(shape_geometry<T>(Shape::O, params_.block_side)) {}

  /// Sets the active shape; resets the transient state.
  void set_shape(Shape s) {
    geometry_ = shape_geometry<T>(s, params_.block_side);
    transient_.reset();
  }
  /// Replaces the parameters (geometry is recomputed for the new block side).
  void set_params(const RobotParams<T>& p) {
    params_ = p;
    geometry_ = shape_geometry<T>(geometry_.shape, params_.block_side);
    transient_.reset();
  }
  void reset() { transient_.reset(); }
  /// See SteeringTransient::set_measure_concurrency.
  void set_measure_concurrency(bool on) { transient_.set_measure_concurrency(on); }

  const RobotParams<T>& params() const { return params_; }
  const ShapeGeometry<T>& geometry() const { return geometry_; }

  /// One tick toward the commanded twist from the measured steering angles
  /// beta[i] [rad]; dt [s] > 0.
  ModuleCommand<T> step(const BodyTwist<T>& command, const T beta[kModuleCount], T dt) {
    ModuleCommand<T> out;
    // Hysteresis on the forward/reverse choice (flip_hysteresis, 10 deg by
    // default) keeps a module from flipping back and forth when its target
    // sits near +-90 deg of it.
    module_targets(command, geometry_, beta, params_.speed_epsilon, params_.flip_hysteresis, out.target);
    out.transient = transient_.step(geometry_, beta, out.target, dt, params_);
    T v[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      v[i] = out.target[i].speed * out.transient.alignment[i];
    }
    out.wheels = constrained_wheel_rates(v, out.transient.beta_dot, command.omega, params_);
    for (uint8_t i = 0; i < kModuleCount; ++i) out.speed[i] = v[i] * out.wheels.propulsion_scale;
    return out;
  }

 private:
  RobotParams<T> params_;
  ShapeGeometry<T> geometry_;
  SteeringTransient<T> transient_;
};

}  // namespace htetro
