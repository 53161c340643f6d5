// ICR-path steering transients: every commanded steering set is exactly
// concurrent, by construction (docs/kinematics.md, "ICR-path transients").
//
// The ICR is kept projectively, as the direction of the scaled twist
//   X = (v_x, v_y, omega L) / |(v_x, v_y, omega L)|,   L = block_side [m],
// a point on the unit sphere: omega = 0 (ICR at infinity, translation) and
// v = 0 (rotation in place) are ordinary points. Module i's axis velocity is
// linear in X, u_i(X) = (X0 - X2 y_i / L, X1 + X2 x_i / L), and its wheel
// line is the line of u_i. Every set of lines taken from ONE X meets in that
// X's ICR (or is parallel), so a command built from one X is concurrent.
//
// Per tick, from the measured steering angles beta_i and the commanded twist:
//   1. the start X_s: the ICR the measured lines agree on, the least-squares
//      null vector of the 4x3 line matrix (rows n_i . u_i(X) = 0), by inverse
//      iteration from the target (so a family of exact solutions, e.g. shape
//      I's collinear modules driving sideways, resolves to the member nearest
//      the target) - the path restarts from where the modules ARE, so a
//      steering lag never winds up;
//   2. the target X_1 from the command;
//   3. the path X(t) = (1 - t) X_s + t X_1, t in [0, 1], a great-circle arc;
//      u_i(X(t)) = (1 - t) u_i(X_s) + t u_i(X_1) is linear in t, so no
//      trigonometry is needed along it;
//   4. time scaling: t is the largest value such that, for every module,
//      the line of u_i(X(t')) stays within steer_rate_max dt of the measured
//      line for all t' in [0, t] (a quadratic inequality per module, solved in
//      closed form), and at most steer_kp dt (the steering PID's proportional
//      approach, as the lambda rule's reference module; integral and
//      derivative terms are not used); once every measured line is within
//      steer_settle of its target, t = 1;
//   5. the commanded lines are those of X(t); beta_dot_i is the angle from
//      the measured line to it over dt;
//   6. the body keeps moving: the twist driven is the one of the path point,
//      |command| kappa X(t)/|X(t)| with kappa = max(0, cos of the remaining
//      arc) (where the commanded lines leave a family of twists - collinear
//      modules - the member nearest X_1), so a transient that starts far from the target does not push
//      the body along an ICR the command did not ask for; each module's
//      speed is that twist's axis velocity projected on its measured heading.
//      The common propulsion scale (wheel_rates.hpp) then lets the slowest
//      wheel set the speed of all.
//
// The 180-degree flip. A differential module drives either way; which way it
// ends up pointing follows from continuity along the path. The only choice is
// the sign of X_s (X_s and -X_s are the same lines, but the arcs to X_1
// differ): module i turns through angle(u_i(X_s), u_i(X_1)) on one arc and pi
// minus that on the other. At the start of a transient the arc with the
// smaller largest turn is taken; for the rest of the transient the sign
// follows continuity with the previous commanded X, so the path never swaps
// mid-way. A transient starts on the first moving command after a stop (or a
// reset) and when the target jumps by more than kRestartCos (about 6 degrees
// on the sphere) in one tick; a target that drifts is followed by continuity.
//
// Lagging modules. The path starts from the measured lines' ICR; when some
// module is farther than one rate-limited step from it (the measured set is
// not concurrent: modules lag their commands by different amounts, or start
// misaligned), it starts from the last commanded ICR instead if every module
// is within a step of that (the time scaling then lets the path advance only
// by what the most lagging module has left of its step). When neither is
// within a step of every module, no concurrent set can be commanded within
// the rate limit: the body waits - no propulsion, every speed exactly 0 -
// while the modules turn toward the measured ICR's lines at the limit
// (counted in infeasible_ticks). A module at the ICR (1e-4 L from it) does
// not drive either. So every set of lines commanded WITH propulsion is
// exactly concurrent.
//
// C++14, no standard library, no heap: compiles for the ATmega2560.
#pragma once

#include "htetro/concurrency.hpp"
#include "htetro/module_targets.hpp"
#include "htetro/params.hpp"
#include "htetro/scalar_math.hpp"
#include "htetro/shape.hpp"
#include "htetro/steering_transient.hpp"
#include "htetro/twist.hpp"

namespace htetro {

template <typename T>
struct Vec3 {
  T x;
  T y;
  T z;
};

template <typename T>
class IcrPathTransient {
 public:
  /// See SteeringTransient::set_measure_concurrency.
  void set_measure_concurrency(bool on) { measure_ = on; }

  void reset() { have_prev_ = false; }

  /// Transients started since construction (a new transient chooses the
  /// flip; see the header comment).
  uint32_t transients_started() const { return started_; }
  /// Ticks on which the body waited: no concurrent set was within one
  /// rate-limited step of every measured line.
  uint32_t infeasible_ticks() const { return infeasible_; }
  /// The ICR of the lines commanded on the last tick, X(t), as a unit vector
  /// (v_x, v_y, omega L): every commanded line is exactly that ICR's.
  Vec3<T> commanded_icr() const { return lines_icr_; }
  /// The direction of the twist driven on the last tick: X(t), or where the
  /// lines leave a family of twists the member nearest the target (its lines
  /// within 1 mrad of the commanded ones).
  Vec3<T> executed_icr() const { return prev_; }

  /// One tick. command: the body twist asked for; beta[i]: measured steering
  /// angles [rad]; dt [s] > 0. Writes the steering rates etc. into *out, the
  /// targets (end headings of this transient, beta_d and signed speed at the
  /// command) into target[], the twist the wheels are to drive into
  /// *executed and each module's speed along its measured heading [m/s]
  /// into speed[].
  void step(const BodyTwist<T>& command, const ShapeGeometry<T>& g, const T beta[kModuleCount], T dt,
            const RobotParams<T>& p, TransientOutput<T>* out, ModuleTarget<T> target[kModuleCount],
            BodyTwist<T>* executed, T speed[kModuleCount]) {
    const T zero = static_cast<T>(0);
    const T one = static_cast<T>(1);
    const T L = p.block_side;
    const T inv_L = one / L;
    // Measured headings and the idle outputs.
    Vec2<T> h[kModuleCount];
    T phi[kModuleCount];
    bool use[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      phi[i] = beta[i] + g.alpha[i];
      sm::sincos(phi[i], &h[i].y, &h[i].x);
      out->beta_dot[i] = zero;
      out->beta_error[i] = zero;
      out->alignment[i] = one;
      speed[i] = zero;
      use[i] = false;
      target[i].beta_d = sm::is_finite(beta[i]) ? sm::wrap_pi(beta[i]) : zero;
      target[i].speed = zero;
      target[i].dir = h[i];
      target[i].moving = false;
    }
    out->mode = TransientMode::Idle;
    out->reference = 0;
    out->progress = zero;
    out->commanded = Concurrency<T>{{zero, zero}, zero, zero, true, 0};
    *executed = BodyTwist<T>{zero, zero, zero};

    const Vec3<T> raw = {command.vx, command.vy, command.omega * L};
    const T norm = sm::sqrt(raw.x * raw.x + raw.y * raw.y + raw.z * raw.z);
    if (!(norm >= p.speed_epsilon && sm::is_finite(norm))) {
      reset();
      return;
    }
    const Vec3<T> x1 = {raw.x / norm, raw.y / norm, raw.z / norm};

    // 1. Where the path starts: the commanded ICR of the last tick (the
    // modules were sent to its lines; a lagging module is waited for by the
    // time scaling below), or, at a transient from rest, the ICR the
    // measured lines agree on. From X_1: where the measured lines leave a
    // family of twists (shape I's collinear modules driving sideways: every
    // ICR on their axis), the member nearest the target, so the path is the
    // shortest; its sign is settled below.
    Vec3<T> xs = fit_start(g, h, inv_L, x1);

    // Module velocities at the target, per unit X.
    Vec2<T> a[kModuleCount], b[kModuleCount];
    T b_norm[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      b[i] = axis_velocity(x1, g.axis[i], inv_L);
      b_norm[i] = sm::hypot(b[i].x, b[i].y);
    }

    // 2. The flip: a new transient picks the sign of X_s, else continuity.
    const bool jumped = have_prev_ && dot(x1, target_) < kRestartCos();
    const bool fresh = !have_prev_ || jumped;
    if (!fresh && dot(xs, prev_) < zero) xs = neg(xs);
    if (fresh) {
      xs = choose_flip(g, xs, x1, b, b_norm, inv_L);
      ++started_;
    }

    // 3./4. Time scaling from the measured lines. t is limited so that the
    // line of X(t) stays within one rate-limited step of each measured line
    // (a lagging module, already part of a step behind, lets the path advance
    // only by what is left); when some module is more than a step from the
    // start's lines, the path restarts from the measured lines' own ICR if
    // every module is within a step of that; otherwise the body waits
    // (no propulsion) while every module steers toward that ICR's lines.
    const T step_max = p.steer_rate_max * dt;
    const T s_max = sm::sin(step_max);
    const T sin_settle = sm::sin(p.steer_settle);
    bool settled = true;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (b_norm[i] < kAtIcr()) continue;
      if (sm::abs(cross(h[i], b[i])) > sin_settle * b_norm[i]) settled = false;
    }
    T t_cap = one;
    if (!settled && p.steer_kp > zero) t_cap = sm::min(one, p.steer_kp * dt);
    uint8_t limiting = 0;
    T t = path_step(g, h, xs, b, inv_L, s_max, t_cap, &limiting);
    bool wait = false;
    if (t < zero && have_prev_) {
      Vec3<T> xm = lines_icr_;
      if (dot(xm, xs) < zero) xm = neg(xm);
      const T tm = path_step(g, h, xm, b, inv_L, s_max, t_cap, &limiting);
      if (tm >= zero) {
        xs = xm;
        t = tm;
      }
    }
    if (t < zero) {
      wait = true;
      t = zero;
      ++infeasible_;
    }
    for (uint8_t i = 0; i < kModuleCount; ++i) a[i] = axis_velocity(xs, g.axis[i], inv_L);
    const T at_icr = kAtIcr();

    // 5. The commanded lines: those of X(t).
    const Vec3<T> xn = {(one - t) * xs.x + t * x1.x, (one - t) * xs.y + t * x1.y,
                        (one - t) * xs.z + t * x1.z};
    const T xn_norm = sm::sqrt(xn.x * xn.x + xn.y * xn.y + xn.z * xn.z);
    T phi_next[kModuleCount];
    Vec2<T> h_next[kModuleCount];
    bool held[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      phi_next[i] = phi[i];
      h_next[i] = h[i];
      Vec2<T> u = {(one - t) * a[i].x + t * b[i].x, (one - t) * a[i].y + t * b[i].y};
      T un = sm::hypot(u.x, u.y);
      held[i] = !(un >= at_icr * xn_norm) || !sm::is_finite(un);
      if (held[i]) {
        // At the ICR its line is free and it does not drive: it turns
        // toward the line it leaves the ICR along (b - a), or holds.
        u = {b[i].x - a[i].x, b[i].y - a[i].y};
        un = sm::hypot(u.x, u.y);
        if (!(un >= at_icr) || !sm::is_finite(un)) continue;
      } else {
        use[i] = !wait;
      }
      T cr = cross(h[i], u);
      T dt_ = h[i].x * u.x + h[i].y * u.y;
      if (dt_ < zero) {  // the line, not the direction
        cr = -cr;
        dt_ = -dt_;
      }
      T delta = sm::atan2(cr, dt_);
      // Driving modules are within step_max by construction (the clamp only
      // removes rounding at the boundary); while the body waits, or for a
      // module at the ICR, a module is turned at the limit.
      delta = sm::clamp(delta, -step_max, step_max);
      out->beta_dot[i] = delta / dt;
      phi_next[i] = phi[i] + delta;
      if (!held[i]) h_next[i] = {u.x / un, u.y / un};
    }

    // 6. The twist driven: the path point, at the command's speed times the
    // agreement with the target; none while the body waits.
    if (xn_norm > zero && sm::is_finite(xn_norm)) {
      // The twist of the commanded lines nearest the target: X(t) itself
      // when the lines fix the ICR; when they do not (collinear modules on
      // their common normal, e.g. shape I driving sideways), the member of
      // the family nearest X_1, so noise in the measured lines never turns
      // into motion the command did not ask for.
      Vec3<T> xh = {xn.x / xn_norm, xn.y / xn_norm, xn.z / xn_norm};
      Vec3<T> xf = fit_start(g, h_next, inv_L, x1);
      if (dot(xf, xn) < zero) xf = neg(xf);
      // xf replaces X(t) only where the lines do not tell them apart (1 mrad).
      const T tol = static_cast<T>(1e-3);
      bool same_lines = true;
      for (uint8_t i = 0; i < kModuleCount && same_lines; ++i) {
        if (held[i]) continue;
        const Vec2<T> uf = axis_velocity(xf, g.axis[i], inv_L);
        same_lines = sm::abs(cross(h_next[i], uf)) <= tol * sm::hypot(uf.x, uf.y);
      }
      if (same_lines) xh = xf;
      lines_icr_ = {xn.x / xn_norm, xn.y / xn_norm, xn.z / xn_norm};
      const T kappa = wait ? zero : sm::max(zero, dot(xh, x1));
      const T scale = norm * kappa;
      *executed = BodyTwist<T>{scale * xh.x, scale * xh.y, scale * xh.z * inv_L};
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        if (held[i] || wait) continue;  // exactly 0: a module at the ICR, or waiting, does not drive
        const Vec2<T> v = point_velocity(*executed, g.axis[i]);
        speed[i] = v.x * h[i].x + v.y * h[i].y;
      }
      prev_ = xh;
      have_prev_ = true;
    }
    target_ = x1;

    // Targets: the end lines, pointing the way continuity along the arc leads.
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (b_norm[i] < at_icr) continue;
      const T sgn = (a[i].x * h[i].x + a[i].y * h[i].y) < zero ? -one : one;
      const Vec2<T> dir = {sgn * b[i].x / b_norm[i], sgn * b[i].y / b_norm[i]};
      target[i].dir = dir;
      target[i].beta_d = sm::wrap_pi(sm::atan2(dir.y, dir.x) - g.alpha[i]);
      target[i].speed = sgn * b_norm[i] * norm;
      target[i].moving = true;
      out->beta_error[i] = sm::wrap_pi(target[i].beta_d - beta[i]);
      out->alignment[i] = h[i].x * dir.x + h[i].y * dir.y;
    }
    out->mode = TransientMode::IcrPath;
    out->reference = limiting;
    out->progress = t;
    if (measure_) out->commanded = normals_concurrency(g, phi_next, use, p.parallel_tolerance);
  }

 private:
  /// cos of the target jump that starts a new transient (0.1 rad).
  static T kRestartCos() { return static_cast<T>(0.995); }

  static T dot(const Vec3<T>& u, const Vec3<T>& v) { return u.x * v.x + u.y * v.y + u.z * v.z; }
  static Vec3<T> neg(const Vec3<T>& u) { return {-u.x, -u.y, -u.z}; }
  static T cross(Vec2<T> u, Vec2<T> v) { return u.x * v.y - u.y * v.x; }

  /// Below this |u| per unit X a module's axis is at the ICR (1e-4 L away):
  /// its line is free, it does not drive.
  static T kAtIcr() { return static_cast<T>(1e-4); }

  /// The sign of X_s for a new transient: the arc with the smaller largest
  /// module turn (X_s and -X_s are the same lines); ties go to the shorter arc.
  static Vec3<T> choose_flip(const ShapeGeometry<T>& g, Vec3<T> xs, const Vec3<T>& x1,
                             const Vec2<T> b[kModuleCount], const T b_norm[kModuleCount], T inv_L) {
    const T zero = static_cast<T>(0);
    const T one = static_cast<T>(1);
    if (dot(xs, x1) < zero) xs = neg(xs);  // tie-break: the shorter arc
    T cmin = one, cmax = -one;
    bool any = false;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const Vec2<T> ai = axis_velocity(xs, g.axis[i], inv_L);
      const T an = sm::hypot(ai.x, ai.y);
      if (an < kAtIcr() || b_norm[i] < kAtIcr()) continue;
      const T c = (ai.x * b[i].x + ai.y * b[i].y) / (an * b_norm[i]);
      cmin = sm::min(cmin, c);
      cmax = sm::max(cmax, c);
      any = true;
    }
    if (any && cmin + cmax < zero) xs = neg(xs);
    return xs;
  }

  /// The largest t in [0, t_cap] such that, for every module not at the
  /// ICR of X_s, the line of u_i(X(t')) stays within asin(s) of the measured
  /// line h_i for all t' in [0, t]; *limiting is the module that sets it.
  /// A module at the start's ICR constrains nothing (its line is free; it
  /// does not drive until it leaves the ICR within a step of its line).
  /// -1 when some module is farther than asin(s) from its line at X_s.
  static T path_step(const ShapeGeometry<T>& g, const Vec2<T> h[kModuleCount], const Vec3<T>& xs,
                     const Vec2<T> b[kModuleCount], T inv_L, T s, T t_cap, uint8_t* limiting) {
    T t = t_cap;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const Vec2<T> a = axis_velocity(xs, g.axis[i], inv_L);
      const Vec2<T> d = {b[i].x - a.x, b[i].y - a.y};
      if (sm::hypot(a.x, a.y) < kAtIcr()) {
        // Leaving the ICR: its line tends to that of d; until it is within a
        // step of it, the path waits at the start (t = 0).
        const T dn = sm::hypot(d.x, d.y);
        if (dn >= kAtIcr() && sm::abs(cross(h[i], d)) > s * dn && t > static_cast<T>(0)) {
          t = static_cast<T>(0);
          *limiting = i;
        }
        continue;
      }
      const T ti = largest_step(h[i], a, d, s);
      if (ti < static_cast<T>(0)) return static_cast<T>(-1);
      if (ti < t) {
        t = ti;
        *limiting = i;
      }
    }
    return t;
  }

  /// u_i(X): the velocity of an axis at p for the scaled twist X.
  static Vec2<T> axis_velocity(const Vec3<T>& x, Vec2<T> p, T inv_L) {
    return {x.x - x.z * p.y * inv_L, x.y + x.z * p.x * inv_L};
  }

  /// Largest t in [0, 1] such that the line of a + t' d stays within asin(s)
  /// of the line h for every t' in [0, t]; 1 if it always does; -1 when it
  /// is not within at t = 0. (cross(h, a + t d))^2 <= s^2 |a + t d|^2 is the
  /// quadratic A t^2 + B t + C <= 0.
  static T largest_step(Vec2<T> h, Vec2<T> a, Vec2<T> d, T s) {
    const T zero = static_cast<T>(0);
    const T one = static_cast<T>(1);
    const T c0 = cross(h, a), c1 = cross(h, d);
    const T s2 = s * s;
    const T A = c1 * c1 - s2 * (d.x * d.x + d.y * d.y);
    const T B = static_cast<T>(2) * (c0 * c1 - s2 * (a.x * d.x + a.y * d.y));
    const T C = c0 * c0 - s2 * (a.x * a.x + a.y * a.y);
    if (C > zero) return -one;
    // The first root above 0 of A t^2 + B t + C (f(0) = C <= 0).
    T first = static_cast<T>(2);  // none in (0, 1]
    if (A == zero) {
      if (B > zero) first = -C / B;
    } else {
      const T disc = B * B - static_cast<T>(4) * A * C;
      if (disc >= zero) {
        const T sq = sm::sqrt(disc);
        const T q = static_cast<T>(-0.5) * (B + (B >= zero ? sq : -sq));
        const T r1 = q != zero ? C / q : static_cast<T>(2);
        const T r2 = q / A;
        if (r1 >= zero) first = sm::min(first, r1);
        if (r2 >= zero) first = sm::min(first, r2);
        // C == 0 with f decreasing at 0 leaves a root at 0 that is not a crossing.
        if (C == zero && B <= zero && first == zero) {
          first = static_cast<T>(2);
          if (r1 > zero) first = sm::min(first, r1);
          if (r2 > zero) first = sm::min(first, r2);
        }
      }
    }
    return sm::min(first, one);
  }

  /// The least-squares ICR of the measured lines: the null vector of
  /// M = sum a_i a_i^T, a_i = (-sin phi_i, cos phi_i, (sin phi_i y_i +
  /// cos phi_i x_i)/L), by three steps of inverse iteration from `from`.
  static Vec3<T> fit_start(const ShapeGeometry<T>& g, const Vec2<T> h[kModuleCount], T inv_L, Vec3<T> from) {
    T m00 = 0, m01 = 0, m02 = 0, m11 = 0, m12 = 0, m22 = 0;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const T r0 = -h[i].y, r1 = h[i].x, r2 = (h[i].y * g.axis[i].y + h[i].x * g.axis[i].x) * inv_L;
      m00 += r0 * r0;
      m01 += r0 * r1;
      m02 += r0 * r2;
      m11 += r1 * r1;
      m12 += r1 * r2;
      m22 += r2 * r2;
    }
    // A shift of 1e-4 of the mean eigenvalue: keeps the solve regular and
    // suppresses every direction the lines constrain by >= 1e4 per step.
    const T eps = static_cast<T>(1e-4) * (m00 + m11 + m22) / static_cast<T>(3);
    m00 += eps;
    m11 += eps;
    m22 += eps;
    // Adjugate of the symmetric matrix (the inverse up to 1/det, which the
    // normalisation removes).
    const T c00 = m11 * m22 - m12 * m12, c01 = m02 * m12 - m01 * m22, c02 = m01 * m12 - m02 * m11;
    const T c11 = m00 * m22 - m02 * m02, c12 = m01 * m02 - m00 * m12, c22 = m00 * m11 - m01 * m01;
    // A start with a component along the null vector: `from`, unless it is
    // (nearly) orthogonal to it - e.g. the target of a transient from
    // translation to rotation in place - then the adjugate's largest column,
    // which for a (near) rank-2 M is that null vector.
    Vec3<T> x = from;
    {
      const Vec3<T> col[3] = {{c00, c01, c02}, {c01, c11, c12}, {c02, c12, c22}};
      uint8_t best = 0;
      T best_n = static_cast<T>(0);
      for (uint8_t k = 0; k < 3; ++k) {
        const T n = col[k].x * col[k].x + col[k].y * col[k].y + col[k].z * col[k].z;
        if (n > best_n) {
          best_n = n;
          best = k;
        }
      }
      const Vec3<T> y = {c00 * x.x + c01 * x.y + c02 * x.z, c01 * x.x + c11 * x.y + c12 * x.z,
                         c02 * x.x + c12 * x.y + c22 * x.z};
      const T yn = y.x * y.x + y.y * y.y + y.z * y.z;
      if (yn < static_cast<T>(1e-4) * best_n) {
        x = dot(col[best], from) < static_cast<T>(0) ? neg(col[best]) : col[best];
      }
    }
    for (uint8_t k = 0; k < 3; ++k) {
      const Vec3<T> y = {c00 * x.x + c01 * x.y + c02 * x.z, c01 * x.x + c11 * x.y + c12 * x.z,
                         c02 * x.x + c12 * x.y + c22 * x.z};
      const T n = sm::sqrt(y.x * y.x + y.y * y.y + y.z * y.z);
      if (!(n > static_cast<T>(0)) || !sm::is_finite(n)) break;
      x = {y.x / n, y.y / n, y.z / n};
    }
    return x;
  }

  Vec3<T> prev_ = {static_cast<T>(1), static_cast<T>(0), static_cast<T>(0)};       ///< last commanded X
  Vec3<T> lines_icr_ = {static_cast<T>(1), static_cast<T>(0), static_cast<T>(0)};  ///< X(t) of the last tick
  Vec3<T> target_ = {static_cast<T>(1), static_cast<T>(0), static_cast<T>(0)};     ///< last target X_1
  bool have_prev_ = false;  ///< false: the next tick starts a transient (after reset or a zero command)
  bool measure_ = true;
  uint32_t started_ = 0;
  uint32_t infeasible_ = 0;
};

}  // namespace htetro
