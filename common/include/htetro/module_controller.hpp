// The module-level controller: one tick of layer 2, its steering transients
// and the constrained velocity controller, for all four modules. This is the
// one implementation the firmware, the simulator and every test run.
//
// Per tick (dt [s]):
//   1. targets beta_i,d and speeds from the commanded body twist (layer 2);
//   2. steering rates from SteeringTransient (parallel PID or lambda), or,
//      with transient_mode = 1, from IcrPathTransient (every commanded set
//      from one ICR; the wheels then drive the path point's twist);
//   3. propulsion: each module's target speed projected on its current
//      heading, v_i = v_i,d cos(beta_i,e), so a module that still points the
//      wrong way does not push across its wheels;
//   4. wheel rates with the common propulsion scale (section III-C).
#pragma once

#include "htetro/icr_path_transient.hpp"
#include "htetro/module_targets.hpp"
#include "htetro/params.hpp"
#include "htetro/shape.hpp"
#include "htetro/steering_transient.hpp"
#include "htetro/twist.hpp"
#include "htetro/wheel_rates.hpp"

namespace htetro {

template <typename T>
struct ModuleCommand {
  WheelRates<T> wheels;                  ///< the output to the motors [rad/s]
  TransientOutput<T> transient;          ///< steering rates, errors, mode, residual
  ModuleTarget<T> target[kModuleCount];  ///< beta_i,d and v_i,d
  T speed[kModuleCount];                 ///< commanded module speeds after projection and scale [m/s]
  /// The body twist the wheels drive (before the common scale): the command
  /// (lambda rule), or the ICR path's current point (ICR path).
  BodyTwist<T> executed;
};

template <typename T>
class ModuleController {
 public:
  ModuleController() : geometry_(shape_geometry<T>(Shape::O, params_.block_side)) {}

  /// Sets the active shape; resets the transient state.
  void set_shape(Shape s) {
    geometry_ = shape_geometry<T>(s, params_.block_side);
    transient_.reset();
    icr_path_.reset();
  }
  /// Replaces the parameters (geometry is recomputed for the new block side).
  void set_params(const RobotParams<T>& p) {
    params_ = p;
    geometry_ = shape_geometry<T>(geometry_.shape, params_.block_side);
    transient_.reset();
    icr_path_.reset();
  }
  void reset() {
    transient_.reset();
    icr_path_.reset();
  }
  /// See SteeringTransient::set_measure_concurrency.
  void set_measure_concurrency(bool on) {
    transient_.set_measure_concurrency(on);
    icr_path_.set_measure_concurrency(on);
  }
  /// The ICR-path transient state (counters for tests and studies).
  const IcrPathTransient<T>& icr_path() const { return icr_path_; }

  const RobotParams<T>& params() const { return params_; }
  const ShapeGeometry<T>& geometry() const { return geometry_; }

  /// One tick toward the commanded twist from the measured steering angles
  /// beta[i] [rad]; dt [s] > 0. slew: the supervisor's wheel slew limit
  /// after this tick (nullptr: none, ideal steering); the ICR path then
  /// commands only wheel rates the supervisor passes unchanged (the lambda
  /// rule does not use it).
  ModuleCommand<T> step(const BodyTwist<T>& command, const T beta[kModuleCount], T dt,
                        const WheelSlew<T>* slew = nullptr) {
    ModuleCommand<T> out;
    if (transient_mode_is_icr_path(params_)) {
      T v[kModuleCount];
      icr_path_.step(command, geometry_, beta, dt, params_, slew, &out.transient, out.target, &out.executed,
                     v, &out.wheels);
      for (uint8_t i = 0; i < kModuleCount; ++i) out.speed[i] = v[i] * out.wheels.propulsion_scale;
      return out;
    }
    out.executed = command;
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
  IcrPathTransient<T> icr_path_;
};

}  // namespace htetro
