#include "htetro_sim/plant.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "htetro/block_overlap.hpp"

namespace htetro::host {

namespace sm = htetro::sm;

namespace {
constexpr uint64_t kSlipNoiseStream = 300;  ///< Rng stream of the traction noise

/// Solves n x = b for a symmetric positive-definite 6x6 n by Cholesky
/// (n is overwritten). A hand loop: Eigen's pivoting LDLT costs several
/// times more at this size, and this runs every articulated step.
Eigen::Matrix<double, 6, 1> solve_spd6(Eigen::Matrix<double, 6, 6>& n, Eigen::Matrix<double, 6, 1> b) {
  for (int j = 0; j < 6; ++j) {
    double d = n(j, j);
    for (int k = 0; k < j; ++k) d -= n(j, k) * n(j, k);
    d = std::sqrt(d);
    n(j, j) = d;
    for (int i = j + 1; i < 6; ++i) {
      double v = n(i, j);
      for (int k = 0; k < j; ++k) v -= n(i, k) * n(j, k);
      n(i, j) = v / d;
    }
  }
  for (int i = 0; i < 6; ++i) {  // L y = b
    for (int k = 0; k < i; ++k) b(i) -= n(i, k) * b(k);
    b(i) /= n(i, i);
  }
  for (int i = 5; i >= 0; --i) {  // L^T x = y
    for (int k = i + 1; k < 6; ++k) b(i) -= n(k, i) * b(k);
    b(i) /= n(i, i);
  }
  return b;
}
}  // namespace

void WheelMotor::step(double dt, const MotorConfig& c, double rate_limit) {
  const double target = std::clamp(command_, -rate_limit, rate_limit);
  double delta = target - rate_;
  if (c.time_constant > 0.0) delta *= 1.0 - std::exp(-dt / c.time_constant);  // exact lag step
  if (c.accel_max > 0.0) delta = std::clamp(delta, -c.accel_max * dt, c.accel_max * dt);
  rate_ += delta;
}

Plant::Plant(htetro::Shape shape, const htetro::RobotParams<double>& params, const MotorConfig& motor)
    : params_(params), motor_(motor), rng_(1, kSlipNoiseStream) {
  init(shape);
}

Plant::Plant(htetro::Shape shape, const htetro::RobotParams<double>& params, const SimConfig& config)
    : params_(params),
      motor_(config.motor),
      traction_(config.traction),
      true_geometry_(config.geometry),
      play_(config.hinge.play),
      rng_(config.seed, kSlipNoiseStream) {
  init(shape);
}

void Plant::init(htetro::Shape shape) {
  block_side_ = params_.block_side * true_geometry_.block_side_scale;
  geometry_ = htetro::shape_geometry<double>(shape, block_side_);
  for (size_t i = 0; i < 4; ++i) {
    const double r = params_.wheel_radius * true_geometry_.wheel_radius_scale[i];
    radius_left_[i] = r * (1.0 - 0.5 * true_geometry_.wheel_radius_lr[i]);
    radius_right_[i] = r * (1.0 + 0.5 * true_geometry_.wheel_radius_lr[i]);
  }
  skid_threshold_ = traction_.mu > 0.0 && traction_.contact_damping > 0.0
                        ? traction_.mu * traction_.normal_force / traction_.contact_damping
                        : std::numeric_limits<double>::infinity();
  const htetro::HingeAnglesDeg h = htetro::hinge_angles_deg(shape);
  for (size_t k = 0; k < 3; ++k) hinge_[k] = latch_[k] = h.h[k] * M_PI / 180.0;
  lock_angle_ = hinge_;
  reset(Pose2{}, {0.0, 0.0, 0.0, 0.0});
}

void Plant::reset(const Pose2& pose, const std::array<double, 4>& beta) {
  pose_ = pose;
  twist_ = {0.0, 0.0, 0.0};
  collision_steps_ = 0;
  articulated_steps_ = 0;
  time_ = 0.0;
  slip_noise_.fill(0.0);
  traction_now_ = traction_.factor;
  for (size_t i = 0; i < 4; ++i) {
    modules_[i] = ModuleState{};
    modules_[i].heading = sm::wrap_pi(pose.theta + geometry_.alpha[i] + beta[i]);
    left_[i] = WheelMotor{};
    right_[i] = WheelMotor{};
  }
}

void Plant::set_locked_hinges(uint8_t mask) {
  mask = static_cast<uint8_t>(mask & 0x7);
  const uint8_t rising = static_cast<uint8_t>(mask & ~locked_);
  for (size_t k = 0; k < 3; ++k) {
    // The latch holds its hinge at the lattice angle (the magnet pulls it
    // in from where the switch closed); any play is about that angle.
    if (rising & (1u << k)) lock_angle_[k] = latch_[k];
  }
  locked_ = mask;
}

double Plant::rate_limit() const {
  if (motor_.battery_sag <= 0.0) return motor_.rate_max;
  return motor_.rate_max * std::max(0.0, 1.0 - motor_.battery_sag * time_ / 60.0);
}

void Plant::set_wheel_commands(const std::array<double, 4>& l, const std::array<double, 4>& r) {
  for (size_t i = 0; i < 4; ++i) {
    left_[i].set_command(l[i]);
    right_[i].set_command(r[i]);
  }
}

void Plant::module_motion(size_t i, double* speed, double* yaw_rate) const {
  const double f = traction_now_[i];
  const double vl = radius_left_[i] * left_[i].rate(),
               vr = radius_right_[i] * right_[i].rate();  // rim speeds
  *speed = f * 0.5 * (vl + vr);
  *yaw_rate = f * (vr - vl) / (2.0 * params_.wheel_to_centre);
}

void Plant::update_traction(double dt) {
  if (traction_.slip_noise <= 0.0) return;
  // Ornstein-Uhlenbeck, exact step: stationary sigma slip_noise, correlation time tau.
  const double tau = std::max(traction_.slip_noise_time, dt);
  const double a = std::exp(-dt / tau);
  const double b = traction_.slip_noise * std::sqrt(1.0 - a * a);
  for (size_t i = 0; i < 4; ++i) {
    slip_noise_[i] = a * slip_noise_[i] + b * rng_.normal();
    traction_now_[i] = std::max(0.0, traction_.factor[i] * (1.0 + slip_noise_[i]));
  }
}

void Plant::update_module_kinematics() {
  double phi[4], v[4];
  for (size_t i = 0; i < 4; ++i) {
    ModuleState& m = modules_[i];
    module_motion(i, &m.speed, &m.yaw_rate);
    phi[i] = m.heading - pose_.theta;  // heading in F_b
    v[i] = m.speed;
  }
  htetro::forward_kinematics(geometry_, phi, v, &twist_);
  // Slip in F_b of each module against the fitted body.
  const bool limited = std::isfinite(skid_threshold_);
  const double threshold2 = limited ? skid_threshold_ * skid_threshold_ : 0.0;
  const auto body_slips = [&](std::array<htetro::Vec2<double>, 4>* s) {
    bool any_beyond = false;
    for (size_t i = 0; i < 4; ++i) {
      const htetro::Vec2<double> vb = htetro::point_velocity(twist_, geometry_.axis[i]);
      (*s)[i] = {v[i] * std::cos(phi[i]) - vb.x, v[i] * std::sin(phi[i]) - vb.y};
      any_beyond = any_beyond || (limited && (*s)[i].x * (*s)[i].x + (*s)[i].y * (*s)[i].y > threshold2);
    }
    return any_beyond;
  };
  std::array<htetro::Vec2<double>, 4> slip;
  bool beyond = body_slips(&slip);
  // Friction limit: iteratively reweighted least squares (Huber), weights
  // from the previous fit's slips; a handful of passes converge to 1e-9 m/s.
  for (int pass = 0; beyond && pass < 8; ++pass) {
    Eigen::Matrix3d n = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < 4; ++i) {
      const double w = skid_weight(std::sqrt(slip[i].x * slip[i].x + slip[i].y * slip[i].y));
      const double ax = geometry_.axis[i].x, ay = geometry_.axis[i].y;
      const double ux = v[i] * std::cos(phi[i]), uy = v[i] * std::sin(phi[i]);
      // rows (1, 0, -ay) and (0, 1, ax)
      const Eigen::Vector3d r1(1.0, 0.0, -ay), r2(0.0, 1.0, ax);
      n += w * (r1 * r1.transpose() + r2 * r2.transpose());
      rhs += w * (r1 * ux + r2 * uy);
    }
    const Eigen::Vector3d x = n.ldlt().solve(rhs);
    const double change =
        std::fabs(x(0) - twist_.vx) + std::fabs(x(1) - twist_.vy) + std::fabs(x(2) - twist_.omega);
    twist_ = {x(0), x(1), x(2)};
    beyond = body_slips(&slip);
    if (change < 1e-12) break;
  }
  for (size_t i = 0; i < 4; ++i) {
    modules_[i].slip = htetro::rotate(slip[i], pose_.theta);  // world
    slip_body_[i] = slip[i];
    weight_[i] = limited ? skid_weight(std::sqrt(slip[i].x * slip[i].x + slip[i].y * slip[i].y)) : 1.0;
  }
}

bool Plant::latch_pulling() const {
  for (size_t k = 0; k < 3; ++k) {
    if ((static_cast<unsigned>(locked_ & ~jammed_) >> k) & 1u &&
        std::fabs(latch_[k] - hinge_[k]) > play_ + 1e-9)
      return true;
  }
  return false;
}

double Plant::latch_pull(size_t k, double dt) const {
  if (!((locked_ >> k) & 1u) || ((jammed_ >> k) & 1u)) return 0.0;
  // Onto the latch angle, or to the edge of the play band about it.
  double gap = latch_[k] - hinge_[k];
  if (std::fabs(gap) <= play_) return 0.0;
  gap -= gap > 0.0 ? play_ : -play_;
  if (std::fabs(gap) <= kLatchPullRate * dt) return gap / dt;  // closes this step
  return std::clamp(gap / kLatchPullTime, -kLatchPullRate, kLatchPullRate);
}

bool Plant::play_hinges_held() const {
  // With every hinge locked or jammed, the rigid fit is the articulated
  // solution exactly when each hinge with play sits at a stop and is pushed
  // into it: the KKT condition of the bound-constrained least squares. The
  // push on hinge k is g_k = sum_b w_b J_bk . s_b (J_bk: block b's velocity
  // per unit hinge rate, the blocks beyond hinge k from block 2 turning about
  // its pivot; s_b: slip against the rigid fit); g_k > 0 wants the hinge
  // angle to grow.
  const double h = 0.5 * block_side_;
  for (size_t k = 0; k < 3; ++k) {
    const uint8_t bit = static_cast<uint8_t>(1u << k);
    if (jammed_ & bit) continue;
    const double dev = hinge_[k] - lock_angle_[k];
    const bool at_upper = dev >= play_ - 1e-12, at_lower = dev <= -play_ + 1e-12;
    if (!at_upper && !at_lower) return false;
    const double ca = std::cos(geometry_.alpha[k]), sa = std::sin(geometry_.alpha[k]);
    const double px = geometry_.axis[k].x + ca * h - sa * h,
                 py = geometry_.axis[k].y + sa * h + ca * h;  // F_b
    double g = 0.0;
    for (size_t b = 0; b < 4; ++b) {
      const double sign = k == 0 ? (b == 0 ? -1.0 : 0.0) : (b > k ? 1.0 : 0.0);
      if (sign == 0.0) continue;
      const double rx = geometry_.axis[b].x - px, ry = geometry_.axis[b].y - py;
      g += sign * weight_[b] * (-ry * slip_body_[b].x + rx * slip_body_[b].y);
    }
    if (!((at_upper && g > 0.0) || (at_lower && g < 0.0))) return false;
  }
  return true;
}

void Plant::step(double dt) {
  const double limit = rate_limit();
  for (size_t i = 0; i < 4; ++i) {
    left_[i].step(dt, motor_, limit);
    right_[i].step(dt, motor_, limit);
  }
  update_traction(dt);
  time_ += dt;
  if ((locked_ | jammed_) != 0x7 || latch_pulling()) {
    articulated_step(dt);
    return;
  }
  update_module_kinematics();
  if (play_ > 0.0 && !play_hinges_held()) {  // a hinge turns within its play
    articulated_step(dt);
    return;
  }
  pose_ = htetro::integrate_twist(pose_, twist_, dt);
  for (auto& m : modules_) m.heading = sm::wrap_pi(m.heading + m.yaw_rate * dt);
}

double Plant::beta(int i) const {
  const size_t k = static_cast<size_t>(i);
  return sm::wrap_pi(modules_[k].heading - pose_.theta - geometry_.alpha[k]);
}

htetro::Vec2<double> Plant::axis_world(int i) const {
  return htetro::body_to_world(pose_, geometry_.axis[static_cast<size_t>(i)]);
}

Pose2 Plant::block_pose(int i) const {
  const htetro::Vec2<double> c = axis_world(i);
  return {c.x, c.y, sm::wrap_pi(pose_.theta + geometry_.alpha[static_cast<size_t>(i)])};
}

htetro::Vec2<double> Plant::hinge_point(int k) const {
  // Hinge k+1 is the upper corner of block k+1's edge towards block k+2:
  // (+l/2, +l/2) in block k+1's own axes (0-based block k).
  const double h = 0.5 * block_side_;
  return htetro::body_to_world(block_pose(k), htetro::Vec2<double>{h, h});
}

void Plant::articulated_step(double dt) {
  // Generalised velocities q = (V_x, V_y, Omega) of block 2 (index 1, the
  // anchor of F_b's axes) in the world, then the rates hdot_k of hinges
  // 1..3. Each block's centre velocity v_b and yaw rate omega_b are linear in
  // q (rows of J), built outward from block 2 through the joints: across
  // hinge k between blocks i and j (pivot p_k), omega_j = omega_i +- hdot_k
  // and the pivot's velocity is shared,
  //   v_j = v_i + omega_i x (p_k - c_i) - omega_j x (p_k - c_j).
  // A hinge held this step (locked without play, jammed, or at a stop of its
  // play and pushed outward) has hdot = 0. The step minimises
  //   sum_b w_b |v_b - u_b|^2 + eps sum_b omega_b^2
  // (u_b: module b's own velocity, the module sits on its block's centre;
  // w_b its Huber weight, 1 below the friction limit): the joints'
  // equality-constrained least squares, solved in their null space as a
  // 6-unknown normal system. eps keeps it regular when a block's yaw is set
  // only by its joints (1e-9: no measurable bias on a determined solution).
  constexpr double kEps = 1e-9;
  ++articulated_steps_;
  using Row = Eigen::Matrix<double, 1, 6>;
  // Everything in F_b as it is at the start of the step: block b's centre is
  // its module's axis, its pivot towards block k+1 the corner (+l/2, +l/2)
  // of block k in block k's own axes (alpha_k).
  const double ct = std::cos(pose_.theta), st = std::sin(pose_.theta);
  const double h = 0.5 * block_side_;
  std::array<htetro::Vec2<double>, 4> u;  // module velocities, F_b
  for (size_t i = 0; i < 4; ++i) {
    ModuleState& m = modules_[i];
    module_motion(i, &m.speed, &m.yaw_rate);
    const double phi = m.heading - pose_.theta;
    u[i] = {m.speed * std::cos(phi), m.speed * std::sin(phi)};
  }
  std::array<Row, 4> jx, jy, jw;
  jx[1] = Row::Unit(0);
  jy[1] = Row::Unit(1);
  jw[1] = Row::Unit(2);
  // omega x r = (-omega r_y, omega r_x)
  const auto across = [&](size_t i, size_t j, int k, double sign) {
    const htetro::Vec2<double>& ck = geometry_.axis[static_cast<size_t>(k)];
    const double ca = std::cos(geometry_.alpha[static_cast<size_t>(k)]),
                 sa = std::sin(geometry_.alpha[static_cast<size_t>(k)]);
    const double px = ck.x + ca * h - sa * h, py = ck.y + sa * h + ca * h;
    const double rix = px - geometry_.axis[i].x, riy = py - geometry_.axis[i].y;
    const double rjx = px - geometry_.axis[j].x, rjy = py - geometry_.axis[j].y;
    jw[j] = jw[i] + sign * Row::Unit(3 + k);
    jx[j] = jx[i] - riy * jw[i] + rjy * jw[j];
    jy[j] = jy[i] + rix * jw[i] - rjx * jw[j];
  };
  across(1, 2, 1, 1.0);
  across(2, 3, 2, 1.0);
  across(1, 0, 0, -1.0);

  // Hinges free within their play band this step (a held hinge outside its
  // band is pulled in by its latch at a prescribed rate, like a rigid one).
  uint8_t play_hinges = 0;
  if (play_ > 0.0) {
    for (size_t k = 0; k < 3; ++k) {
      const bool inside = std::fabs(hinge_[k] - lock_angle_[k]) <= play_ + 1e-12;
      if ((static_cast<unsigned>(locked_ & ~jammed_) >> k) & 1u && inside)
        play_hinges = static_cast<uint8_t>(play_hinges | (1u << k));
    }
  }
  uint8_t held = static_cast<uint8_t>((locked_ | jammed_) & ~play_hinges);
  std::array<double, 4> w = {1.0, 1.0, 1.0, 1.0};
  const bool limited = std::isfinite(skid_threshold_);
  Eigen::Matrix<double, 6, 1> q;
  for (int pass = 0; pass < 10; ++pass) {
    Eigen::Matrix<double, 6, 6> n = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t b = 0; b < 4; ++b) {
      n += w[b] * (jx[b].transpose() * jx[b] + jy[b].transpose() * jy[b]) + kEps * jw[b].transpose() * jw[b];
      rhs += w[b] * (jx[b].transpose() * u[b].x + jy[b].transpose() * u[b].y);
    }
    for (int k = 0; k < 3; ++k) {
      if (!(held & (1u << k))) continue;
      n.row(3 + k).setZero();
      n.col(3 + k).setZero();
      n(3 + k, 3 + k) = 1.0;
      rhs(3 + k) = latch_pull(static_cast<size_t>(k), dt);
    }
    q = solve_spd6(n, rhs);
    bool again = false;
    for (size_t k = 0; k < 3; ++k) {  // a play hinge at a stop, pushed outward, holds
      const uint8_t bit = static_cast<uint8_t>(1u << k);
      if (!(play_hinges & bit) || (held & bit)) continue;
      const double dev = hinge_[k] - lock_angle_[k];
      const double rate = q(3 + static_cast<int>(k));
      if ((dev >= play_ && rate > 0.0) || (dev <= -play_ && rate < 0.0)) {
        held = static_cast<uint8_t>(held | bit);
        again = true;
      }
    }
    if (limited) {  // friction limit: reweight from this solution's slips
      for (size_t b = 0; b < 4; ++b) {
        const double sx = u[b].x - jx[b] * q, sy = u[b].y - jy[b] * q;
        const double wb = skid_weight(std::sqrt(sx * sx + sy * sy));
        again = again || std::fabs(wb - w[b]) > 1e-9;
        w[b] = wb;
      }
    }
    if (!again) break;
  }

  // Slip: each module's velocity against its own block's (world).
  for (size_t i = 0; i < 4; ++i) {
    const double sx = u[i].x - jx[i] * q, sy = u[i].y - jy[i] * q;
    modules_[i].slip = {ct * sx - st * sy, st * sx + ct * sy};
  }
  // Integrate block 2 (the anchor of F_b's axes) and the hinge angles, then
  // rebuild every block from them, so the joints hold exactly.
  const double w2 = q(2);
  const htetro::Vec2<double> a2_old = geometry_.axis[1];
  const Pose2 b2_new = {pose_.x + ct * a2_old.x - st * a2_old.y + (ct * q(0) - st * q(1)) * dt,
                        pose_.y + st * a2_old.x + ct * a2_old.y + (st * q(0) + ct * q(1)) * dt,
                        sm::wrap_pi(pose_.theta + w2 * dt)};
  for (size_t k = 0; k < 3; ++k) {
    hinge_[k] += q(3 + static_cast<int>(k)) * dt;
    if (play_hinges & (1u << k)) {
      hinge_[k] = lock_angle_[k] + std::clamp(hinge_[k] - lock_angle_[k], -play_, play_);
    }
  }
  const htetro::Shape named = geometry_.shape;
  geometry_ = htetro::chain_geometry<double>(hinge_.data(), block_side_);
  const bool released = (locked_ | jammed_) != 0x7;
  geometry_.shape = released ? htetro::Shape::I : named;  // not a named shape while it moves
  const double c = std::cos(b2_new.theta), s = std::sin(b2_new.theta);
  const htetro::Vec2<double> a2 = geometry_.axis[1];
  pose_ = {b2_new.x - (c * a2.x - s * a2.y), b2_new.y - (s * a2.x + c * a2.y), b2_new.theta};
  twist_ = {q(0), q(1), w2};  // block 2's twist in F_b, for the reporting twist()
  for (auto& m : modules_) m.heading = sm::wrap_pi(m.heading + m.yaw_rate * dt);
  // Play is taken up inside the joint (the model has no contact between
  // blocks); overlap is checked only while a hinge is released.
  if (released) count_collisions();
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
                                          const std::array<double, 4>& phi, const std::array<double, 4>& v) {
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
