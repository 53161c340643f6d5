#include "htetro_sim/plant.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace htetro::host {

namespace sm = htetro::sm;

void WheelMotor::step(double dt, const MotorConfig& c) {
  const double target = std::clamp(command_, -c.rate_max, c.rate_max);
  double delta = target - rate_;
  if (c.time_constant > 0.0) delta *= 1.0 - std::exp(-dt / c.time_constant);  // exact lag step
  if (c.accel_max > 0.0) delta = std::clamp(delta, -c.accel_max * dt, c.accel_max * dt);
  rate_ += delta;
}

Plant::Plant(htetro::Shape shape, const htetro::RobotParams<double>& params, const MotorConfig& motor)
    : params_(params), motor_(motor), geometry_(htetro::shape_geometry<double>(shape, params.block_side)) {
  reset(Pose2{}, {0.0, 0.0, 0.0, 0.0});
}

void Plant::reset(const Pose2& pose, const std::array<double, 4>& beta) {
  pose_ = pose;
  twist_ = {0.0, 0.0, 0.0};
  for (size_t i = 0; i < 4; ++i) {
    modules_[i] = ModuleState{};
    modules_[i].heading = sm::wrap_pi(pose.theta + geometry_.alpha[i] + beta[i]);
    left_[i] = WheelMotor{};
    right_[i] = WheelMotor{};
  }
}

void Plant::set_wheel_commands(const std::array<double, 4>& l, const std::array<double, 4>& r) {
  for (size_t i = 0; i < 4; ++i) {
    left_[i].set_command(l[i]);
    right_[i].set_command(r[i]);
  }
}

void Plant::update_module_kinematics() {
  double phi[4], v[4];
  for (size_t i = 0; i < 4; ++i) {
    ModuleState& m = modules_[i];
    m.speed = htetro::module_speed_from_wheels(left_[i].rate(), right_[i].rate(), params_.wheel_radius);
    m.yaw_rate = htetro::module_yaw_rate_from_wheels(left_[i].rate(), right_[i].rate(),
                                                     params_.wheel_radius, params_.wheel_to_centre);
    phi[i] = m.heading - pose_.theta;  // heading in F_b
    v[i] = m.speed;
  }
  htetro::forward_kinematics(geometry_, phi, v, &twist_);
  const double c = std::cos(pose_.theta), s = std::sin(pose_.theta);
  for (size_t i = 0; i < 4; ++i) {
    const htetro::Vec2<double> vb = htetro::point_velocity(twist_, geometry_.axis[i]);
    const double bx = c * vb.x - s * vb.y, by = s * vb.x + c * vb.y;  // world
    ModuleState& m = modules_[i];
    m.slip = {m.speed * std::cos(m.heading) - bx, m.speed * std::sin(m.heading) - by};
  }
}

void Plant::step(double dt) {
  for (size_t i = 0; i < 4; ++i) {
    left_[i].step(dt, motor_);
    right_[i].step(dt, motor_);
  }
  update_module_kinematics();
  const double mid = pose_.theta + 0.5 * twist_.omega * dt;
  const double c = std::cos(mid), s = std::sin(mid);
  pose_.x += (c * twist_.vx - s * twist_.vy) * dt;
  pose_.y += (s * twist_.vx + c * twist_.vy) * dt;
  pose_.theta = sm::wrap_pi(pose_.theta + twist_.omega * dt);
  for (auto& m : modules_) m.heading = sm::wrap_pi(m.heading + m.yaw_rate * dt);
}

double Plant::beta(int i) const {
  const size_t k = static_cast<size_t>(i);
  return sm::wrap_pi(modules_[k].heading - pose_.theta - geometry_.alpha[k]);
}

htetro::Vec2<double> Plant::axis_world(int i) const {
  const htetro::Vec2<double> a = geometry_.axis[static_cast<size_t>(i)];
  const double c = std::cos(pose_.theta), s = std::sin(pose_.theta);
  return {pose_.x + c * a.x - s * a.y, pose_.y + s * a.x + c * a.y};
}

htetro::BodyTwist<double> fit_twist_eigen(const htetro::ShapeGeometry<double>& g,
                                          const std::array<double, 4>& phi,
                                          const std::array<double, 4>& v) {
  Eigen::Matrix<double, 8, 3> a;
  Eigen::Matrix<double, 8, 1> b;
  for (int i = 0; i < 4; ++i) {
    const size_t k = static_cast<size_t>(i);
    a.row(2 * i) << 1.0, 0.0, -g.axis[k].y;
    a.row(2 * i + 1) << 0.0, 1.0, g.axis[k].x;
    b(2 * i) = v[k] * std::cos(phi[k]);
    b(2 * i + 1) = v[k] * std::sin(phi[k]);
  }
  const Eigen::Vector3d xi = a.colPivHouseholderQr().solve(b);
  return {xi(0), xi(1), xi(2)};
}

}  // namespace htetro::host
