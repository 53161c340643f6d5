#include "htetro_sim/plant.hpp"

#include "htetro/block_overlap.hpp"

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
  const htetro::HingeAnglesDeg h = htetro::hinge_angles_deg(shape);
  for (size_t k = 0; k < 3; ++k) hinge_[k] = latch_[k] = h.h[k] * M_PI / 180.0;
  reset(Pose2{}, {0.0, 0.0, 0.0, 0.0});
}

void Plant::reset(const Pose2& pose, const std::array<double, 4>& beta) {
  pose_ = pose;
  twist_ = {0.0, 0.0, 0.0};
  collision_steps_ = 0;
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
  bool pulling = false;  // a held hinge short of its latch angle
  for (size_t k = 0; k < 3; ++k) pulling = pulling || ((locked_ >> k) & 1u && std::fabs(latch_[k] - hinge_[k]) > 1e-9);
  if ((locked_ | jammed_) != 0x7 || pulling) {
    articulated_step(dt);
    return;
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

Pose2 Plant::block_pose(int i) const {
  const htetro::Vec2<double> c = axis_world(i);
  return {c.x, c.y, sm::wrap_pi(pose_.theta + geometry_.alpha[static_cast<size_t>(i)])};
}

htetro::Vec2<double> Plant::hinge_point(int k) const {
  // Hinge k+1 is the upper corner of block k+1's edge towards block k+2:
  // (+l/2, +l/2) in block k+1's own axes (0-based block k).
  const Pose2 b = block_pose(k);
  const double h = 0.5 * params_.block_side;
  const double c = std::cos(b.theta), s = std::sin(b.theta);
  return {b.x + c * h - s * h, b.y + s * h + c * h};
}

void Plant::articulated_step(double dt) {
  // Unknowns x = (v_x, v_y, omega) of each block's centre, world frame.
  // Minimise sum_i |v_i - u_i|^2 + eps sum_i omega_i^2 (u_i: module i's own
  // velocity; the module sits on its block's centre), subject to, for each
  // hinge k between blocks k and k+1 with pivot p_k:
  //   v_k + omega_k x (p_k - c_k) = v_{k+1} + omega_{k+1} x (p_k - c_{k+1})
  // and, when the hinge is locked or jammed, omega_k = omega_{k+1}.
  // eps keeps the KKT system regular when a block's yaw is set only by its
  // joints (it does not bias a determined solution measurably: 1e-9).
  constexpr double kEps = 1e-9;
  std::array<Pose2, 4> block;
  std::array<htetro::Vec2<double>, 4> u;
  for (size_t i = 0; i < 4; ++i) {
    ModuleState& m = modules_[i];
    m.speed = htetro::module_speed_from_wheels(left_[i].rate(), right_[i].rate(), params_.wheel_radius);
    m.yaw_rate = htetro::module_yaw_rate_from_wheels(left_[i].rate(), right_[i].rate(), params_.wheel_radius,
                                                     params_.wheel_to_centre);
    block[i] = block_pose(static_cast<int>(i));
    u[i] = {m.speed * std::cos(m.heading), m.speed * std::sin(m.heading)};
  }
  int rows = 0;
  double a[9][12] = {};
  double b_rows[9] = {};
  for (int k = 0; k < 3; ++k) {
    const htetro::Vec2<double> p = hinge_point(k);
    const size_t i = static_cast<size_t>(k), j = static_cast<size_t>(k + 1);
    const double rix = p.x - block[i].x, riy = p.y - block[i].y;
    const double rjx = p.x - block[j].x, rjy = p.y - block[j].y;
    // omega x r = (-omega r_y, omega r_x)
    a[rows][3 * i] = 1.0;
    a[rows][3 * i + 2] = -riy;
    a[rows][3 * j] = -1.0;
    a[rows][3 * j + 2] = rjy;
    ++rows;
    a[rows][3 * i + 1] = 1.0;
    a[rows][3 * i + 2] = rix;
    a[rows][3 * j + 1] = -1.0;
    a[rows][3 * j + 2] = -rjx;
    ++rows;
    if ((locked_ | jammed_) & (1u << k)) {
      // Rigid: omega_{k+1} - omega_k = pull, the held hinge's rate toward its
      // latch angle (0 once there, or jammed).
      double pull = 0.0;
      if (((locked_ >> k) & 1u) && !((jammed_ >> k) & 1u)) {
        pull = std::clamp((latch_[i] - hinge_[i]) / kLatchPullTime, -kLatchPullRate, kLatchPullRate);
        if (std::fabs(latch_[i] - hinge_[i]) <= kLatchPullRate * dt) pull = (latch_[i] - hinge_[i]) / dt;
      }
      a[rows][3 * i + 2] = -1.0;
      a[rows][3 * j + 2] = 1.0;
      b_rows[rows] = pull;
      ++rows;
    }
  }
  const int n = 12 + rows;
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (int b = 0; b < 4; ++b) {
    kkt(3 * b, 3 * b) = 1.0;
    kkt(3 * b + 1, 3 * b + 1) = 1.0;
    kkt(3 * b + 2, 3 * b + 2) = kEps;
    rhs(3 * b) = u[static_cast<size_t>(b)].x;
    rhs(3 * b + 1) = u[static_cast<size_t>(b)].y;
  }
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < 12; ++c) {
      kkt(12 + r, c) = a[r][c];
      kkt(c, 12 + r) = a[r][c];
    }
    rhs(12 + r) = b_rows[r];
  }
  const Eigen::VectorXd x = kkt.partialPivLu().solve(rhs);

  // Slip: each module's velocity against its own block's.
  for (size_t i = 0; i < 4; ++i) {
    modules_[i].slip = {u[i].x - x(3 * static_cast<int>(i)), u[i].y - x(3 * static_cast<int>(i) + 1)};
  }
  // Integrate block 2 (the anchor of F_b's axes) and the hinge angles, then
  // rebuild every block from them, so the joints hold exactly.
  const double w2 = x(5);
  const Pose2 b2 = block[1];
  const Pose2 b2_new = {b2.x + x(3) * dt, b2.y + x(4) * dt, sm::wrap_pi(b2.theta + w2 * dt)};
  for (size_t k = 0; k < 3; ++k) {
    hinge_[k] += (x(3 * static_cast<int>(k) + 5) - x(3 * static_cast<int>(k) + 2)) * dt;
  }
  geometry_ = htetro::chain_geometry<double>(hinge_.data(), params_.block_side);
  geometry_.shape = htetro::Shape::I;  // not a named shape while it moves
  const double c = std::cos(b2_new.theta), s = std::sin(b2_new.theta);
  const htetro::Vec2<double> a2 = geometry_.axis[1];
  pose_ = {b2_new.x - (c * a2.x - s * a2.y), b2_new.y - (s * a2.x + c * a2.y), b2_new.theta};
  // Block 2's twist in F_b, for the reporting twist().
  const double ct = std::cos(pose_.theta), st = std::sin(pose_.theta);
  twist_ = {ct * x(3) + st * x(4), -st * x(3) + ct * x(4), w2};
  for (auto& m : modules_) m.heading = sm::wrap_pi(m.heading + m.yaw_rate * dt);
  count_collisions();
}

void Plant::count_collisions() {
  bool hit = false;
  for (int i = 0; i < 4 && !hit; ++i) {
    for (int j = i + 1; j < 4 && !hit; ++j) {
      const Pose2 a = block_pose(i), b = block_pose(j);
      // Touching blocks (a shared edge) have gap 0; a collision is a
      // penetration deeper than the tolerance.
      hit = htetro::square_gap<double>({{a.x, a.y}, a.theta}, {{b.x, b.y}, b.theta}, params_.block_side) <
            -kOverlapTolerance;
    }
  }
  if (hit) ++collision_steps_;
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
