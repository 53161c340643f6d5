#include "htetro_host/sim_robot.hpp"

#include <cmath>

namespace htetro::host {

SimRobot::SimRobot(htetro::Shape shape, const htetro::RobotParams<double>& params, const SimConfig& config,
                   const Pose2& start)
    : config_(config), plant_(shape, params, config.motor), pose_sensor_(config.pose, config.seed) {
  plant_.reset(start, {0.0, 0.0, 0.0, 0.0});
  for (int i = 0; i < 4; ++i) encoders_.emplace_back(config.encoder, i, config.seed);
  controller_.set_params(htetro::params_cast<float>(params));
  controller_.set_shape(shape);
  firmware_period_steps_ = std::lround(1.0 / (config.firmware_rate_hz * config.physics_dt));
  if (firmware_period_steps_ < 1) firmware_period_steps_ = 1;
  pose_sensor_.update(0.0, plant_.pose());
}

LinkStatus SimRobot::set_shape(htetro::Shape shape) {
  if (command_.vx != 0.0f || command_.vy != 0.0f || command_.omega != 0.0f) return LinkStatus::Rejected;
  plant_ = Plant(shape, plant_.params(), config_.motor);
  controller_.set_shape(shape);
  return LinkStatus::Ok;
}

LinkStatus SimRobot::send_twist(const htetro::BodyTwist<double>& t) {
  command_ = {static_cast<float>(t.vx), static_cast<float>(t.vy), static_cast<float>(t.omega)};
  return LinkStatus::Ok;
}

std::optional<PoseMeasurement> SimRobot::receive_pose() { return pose_sensor_.take(); }

std::optional<ModuleTelemetry> SimRobot::receive_telemetry() {
  std::optional<ModuleTelemetry> t = telemetry_;
  telemetry_.reset();
  return t;
}

void SimRobot::firmware_tick() {
  float beta[4];
  for (int i = 0; i < 4; ++i) {
    beta[i] = static_cast<float>(encoders_[static_cast<size_t>(i)].read(plant_.beta(i)));
  }
  const float dt = static_cast<float>(firmware_period_steps_ * config_.physics_dt);
  last_ = controller_.step(command_, beta, dt);
  std::array<double, 4> l{}, r{};
  ModuleTelemetry t;
  t.stamp = now();
  for (size_t i = 0; i < 4; ++i) {
    l[i] = last_.wheels.left[i];
    r[i] = last_.wheels.right[i];
    t.beta[i] = beta[i];
    t.beta_d[i] = last_.target[i].beta_d;
    t.speed[i] = last_.speed[i];
    t.wheel_left[i] = l[i];
    t.wheel_right[i] = r[i];
  }
  t.mode = static_cast<uint8_t>(last_.transient.mode);
  t.residual_m = last_.transient.commanded.residual_m;
  t.residual_rad = last_.transient.commanded.residual_rad;
  t.propulsion_scale = last_.wheels.propulsion_scale;
  plant_.set_wheel_commands(l, r);
  telemetry_ = t;
}

LinkStatus SimRobot::wait_for(double seconds) {
  const long steps = std::lround(seconds / config_.physics_dt);
  for (long k = 0; k < steps; ++k) {
    if (step_ % firmware_period_steps_ == 0) firmware_tick();
    plant_.step(config_.physics_dt);
    ++step_;
    pose_sensor_.update(now(), plant_.pose());
  }
  return LinkStatus::Ok;
}

}  // namespace htetro::host
