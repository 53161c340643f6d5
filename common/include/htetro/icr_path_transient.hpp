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
// (counted in infeasible_ticks). "A step" is each module's braking-bounded
// step first (the slew's look-ahead, below); when neither start is within
// it, the same starts are tried with the rate limit's step: a module beyond
// its braking-bounded step but within steer_rate_max dt of the start's line
// lets the path advance only while its line gets no farther from the
// measured one than at the start, so the braking bound limits how far the
// path advances, never the catch-up (before, such a tick waited, and a wait
// within the slew leaves propulsion larger than one step on lines that are
// not concurrent). A module at the ICR (1e-4 L from it) does not drive
// either. So every set of lines commanded WITH propulsion is
// exactly concurrent.
//
// The supervisor's slew limit. The firmware's supervisor moves every wheel
// toward its target by one common fraction of the change so that no wheel
// changes by more than wheel_accel_max dt (firmware/app/supervisor.hpp). A
// command beyond that reaches the wheels as a blend of the last tick's
// wheel rates and this one's: steering rates the core did not command, and
// propulsion on ticks the core had stopped it, so the set that reaches the
// wheels is not concurrent. Given the slew (WheelSlew: the wheel rates the
// supervisor applied last and its step), the tick commands only what it
// passes unchanged:
//   - each module's step is also bounded by braking: the rate from which it
//     still stops on its target line with kPlanShare of the slew step as
//     steering deceleration (a look-ahead, so the path slows down in time);
//   - the body speed is chosen as a share of the command's, along the path
//     point's twist, nearest the cos-of-the-arc share, within the slew and
//     wheel_rate_max for every wheel;
//   - if no share fits at X(t), the largest t in [0, t] that fits (bisection;
//     t = 0 first); if none, the body waits: every wheel pair's propulsion to
//     zero, each module's steering part toward the start's lines by what the
//     slew leaves (counted in slew_waits(); a propulsion larger than one
//     step cannot be removed in one tick and is reduced by the step).
// Without a slew (nullptr) the tick is the ideal-steering one above.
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
#include "htetro/wheel_rates.hpp"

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

  /// One tick without the supervisor's slew (ideal steering: host studies,
  /// tests); see the overload below.
  void step(const BodyTwist<T>& command, const ShapeGeometry<T>& g, const T beta[kModuleCount], T dt,
            const RobotParams<T>& p, TransientOutput<T>* out, ModuleTarget<T> target[kModuleCount],
            BodyTwist<T>* executed, T speed[kModuleCount]) {
    WheelRates<T> wheels;
    step(command, g, beta, dt, p, nullptr, out, target, executed, speed, &wheels);
  }

  /// One tick. command: the body twist asked for; beta[i]: measured steering
  /// angles [rad]; dt [s] > 0; slew: the supervisor's wheel slew limit
  /// (nullptr: none). Writes the steering rates etc. into *out, the targets
  /// (end headings of this transient, beta_d and signed speed at the
  /// command) into target[], the twist the wheels are to drive (before the
  /// common scale) into *executed, each module's speed along its measured
  /// heading [m/s] (before the common scale) into speed[] and the wheel rates
  /// into *wheels. With a slew, the wheel rates are within slew->step of
  /// slew->left/right, so the supervisor passes them unchanged: the steering
  /// set that reaches the wheels is the commanded one (see "The
  /// supervisor's slew limit" in the header comment).
  void step(const BodyTwist<T>& command, const ShapeGeometry<T>& g, const T beta[kModuleCount], T dt,
            const RobotParams<T>& p, const WheelSlew<T>* slew, TransientOutput<T>* out,
            ModuleTarget<T> target[kModuleCount], BodyTwist<T>* executed, T speed[kModuleCount],
            WheelRates<T>* wheels) {
    const T zero = static_cast<T>(0);
    const T one = static_cast<T>(1);
    const T L = p.block_side;
    const T inv_L = one / L;
    Plan pl;
    pl.dt = dt;
    pl.inv_L = inv_L;
    pl.step_max = p.steer_rate_max * dt;
    // Measured headings and the idle outputs.
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      pl.phi[i] = beta[i] + g.alpha[i];
      sm::sincos(pl.phi[i], &pl.h[i].y, &pl.h[i].x);
      out->beta_dot[i] = zero;
      out->beta_error[i] = zero;
      out->alignment[i] = one;
      speed[i] = zero;
      target[i].beta_d = sm::is_finite(beta[i]) ? sm::wrap_pi(beta[i]) : zero;
      target[i].speed = zero;
      target[i].dir = pl.h[i];
      target[i].moving = false;
    }
    out->mode = TransientMode::Idle;
    out->reference = 0;
    out->progress = zero;
    out->commanded = Concurrency<T>{{zero, zero}, zero, zero, true, 0};
    *executed = BodyTwist<T>{zero, zero, zero};
    *wheels = constrained_wheel_rates(speed, out->beta_dot, zero, p);

    const Vec3<T> raw = {command.vx, command.vy, command.omega * L};
    pl.norm = sm::sqrt(raw.x * raw.x + raw.y * raw.y + raw.z * raw.z);
    if (!(pl.norm >= p.speed_epsilon && sm::is_finite(pl.norm))) {
      reset();
      return;
    }
    pl.x1 = {raw.x / pl.norm, raw.y / pl.norm, raw.z / pl.norm};

    // 1. Where the path starts: the commanded ICR of the last tick (the
    // modules were sent to its lines; a lagging module is waited for by the
    // time scaling below), or, at a transient from rest, the ICR the
    // measured lines agree on. From X_1: where the measured lines leave a
    // family of twists (shape I's collinear modules driving sideways: every
    // ICR on their axis), the member nearest the target, so the path is the
    // shortest; its sign is settled below.
    Vec3<T> xs = fit_start(g, pl.h, inv_L, pl.x1);

    // Module velocities at the target, per unit X.
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      pl.b[i] = axis_velocity(pl.x1, g.axis[i], inv_L);
      pl.b_norm[i] = sm::hypot(pl.b[i].x, pl.b[i].y);
    }

    // 2. The flip: a new transient picks the sign of X_s, else continuity.
    const bool jumped = have_prev_ && dot(pl.x1, target_) < kRestartCos();
    const bool fresh = !have_prev_ || jumped;
    if (!fresh && dot(xs, prev_) < zero) xs = neg(xs);
    if (fresh) {
      xs = choose_flip(g, xs, pl.x1, pl.b, pl.b_norm, inv_L);
      ++started_;
    }

    // The per-module step limit: steer_rate_max dt, and with the slew the
    // braking bound, the rate from which the module can still stop on its
    // target line with the steering deceleration the slew leaves
    // (kPlanShare of slew->step on the steering part of its wheels).
    const T k_steer = p.wheel_to_centre / p.wheel_radius;  // wheel rate per steering rate [-]
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      pl.step_i[i] = pl.step_max;
      if (slew == nullptr || !(k_steer > zero) || pl.b_norm[i] < kAtIcr()) continue;
      // The braking deceleration [rad/s^2]: kPlanShare of the slew step over
      // the steering gain k_steer, per dt^2. That is 1/dt (50 at 50 Hz) times
      // the deceleration the slew itself allows ((step / k_steer) / dt), so
      // the bound brakes only in the last tick or two before the line; the
      // variant with the slew's own deceleration brakes earlier and measured
      // on the paper's course I -1.8 s, S +1.0 s, J +0.5 s (README): not taken.
      const T decel = kPlanShare() * slew->step / (k_steer * dt * dt);
      const T cr = sm::abs(cross(pl.h[i], pl.b[i]));
      const T dp = sm::abs(pl.h[i].x * pl.b[i].x + pl.h[i].y * pl.b[i].y);
      const T e = sm::atan2(cr, dp);  // the remaining turn to the target line [rad]
      // Largest r with r dt + r^2 / (2 decel) <= e: stops within e.
      const T r = decel * (sm::sqrt(dt * dt + static_cast<T>(2) * e / decel) - dt);
      pl.step_i[i] = sm::min(pl.step_max, sm::max(r * dt, kMinStep() * pl.step_max));
    }

    // 3./4. Time scaling from the measured lines. t is limited so that the
    // line of X(t) stays within one rate-limited step of each measured line
    // (a lagging module, already part of a step behind, lets the path advance
    // only by what is left); when some module is more than a step from the
    // start's lines, the path restarts from the measured lines' own ICR if
    // every module is within a step of that; otherwise the body waits
    // (no propulsion) while every module steers toward that ICR's lines.
    const T sin_settle = sm::sin(p.steer_settle);
    bool settled = true;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (pl.b_norm[i] < kAtIcr()) continue;
      if (sm::abs(cross(pl.h[i], pl.b[i])) > sin_settle * pl.b_norm[i]) settled = false;
    }
    T t_cap = one;
    if (!settled && p.steer_kp > zero) t_cap = sm::min(one, p.steer_kp * dt);
    T s_i[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) s_i[i] = sm::sin(pl.step_i[i]);
    uint8_t limiting = 0;
    // First with every module within its braking-bounded step of the
    // start's lines (X_s, then the last commanded ICR); if neither, the
    // same starts held (t = 0) with a module up to the rate limit's step
    // from its line: the braking bound limits the advance, not the catch-up.
    const T s_max = sm::sin(pl.step_max);
    const Vec3<T> xs0 = xs;
    T t = -one;
    for (uint8_t pass = 0; pass < 2 && t < zero; ++pass) {
      const bool hold = pass == 1;
      t = path_step(g, pl.h, xs0, pl.b, inv_L, s_i, s_max, hold, t_cap, &limiting);
      xs = xs0;
      if (t < zero && have_prev_) {
        Vec3<T> xm = lines_icr_;
        if (dot(xm, xs0) < zero) xm = neg(xm);
        const T tm = path_step(g, pl.h, xm, pl.b, inv_L, s_i, s_max, hold, t_cap, &limiting);
        if (tm >= zero) {
          xs = xm;
          t = tm;
        }
      }
    }
    bool wait = false;
    if (t < zero) {
      wait = true;
      t = zero;
    }
    pl.xs = xs;
    for (uint8_t i = 0; i < kModuleCount; ++i) pl.a[i] = axis_velocity(xs, g.axis[i], inv_L);

    // 5./6. The commanded lines of X(t) and the twist driven.
    Emit e;
    emit(g, pl, t, wait, &e);
    *wheels = constrained_wheel_rates(e.speed, e.beta_dot, e.executed.omega, p);
    if (slew != nullptr && !within_slew(*wheels, *slew)) {
      // The supervisor would spread this change over several ticks (one
      // common fraction of every wheel's change), and the lines that reach
      // the wheels would not be those commanded. The largest part of the
      // path step, and of the body speed at it, that the slew passes:
      // the largest feasible t by bisection (feasibility at t = 0 first);
      // if none, the body waits, every propulsion going to zero.
      bool ok = !wait && fit_speed_to_slew(&e, *slew, p, wheels);
      if (!ok && !wait && t > zero) {
        Emit e0;
        emit(g, pl, zero, false, &e0);
        WheelRates<T> w0;
        if (fit_speed_to_slew(&e0, *slew, p, &w0)) {
          T lo = zero, hi = t;
          e = e0;
          *wheels = w0;
          for (uint8_t k = 0; k < kBisections; ++k) {
            const T mid = static_cast<T>(0.5) * (lo + hi);
            Emit em;
            emit(g, pl, mid, false, &em);
            WheelRates<T> wm;
            if (fit_speed_to_slew(&em, *slew, p, &wm)) {
              lo = mid;
              e = em;
              *wheels = wm;
            } else {
              hi = mid;
            }
          }
          t = lo;
          ok = true;
        }
      }
      if (!ok) {
        // Waiting: propulsion to zero, each module steering toward the
        // start's lines by what the slew leaves its wheels after that.
        if (!wait) {
          wait = true;
          t = zero;
          emit(g, pl, zero, true, &e);
        }
        wait_within_slew(*slew, p, dt, &e, wheels);
        ++slew_waits_;
      }
    }
    if (wait) ++infeasible_;

    // State for the next tick.
    if (e.valid) {
      lines_icr_ = e.lines;
      prev_ = e.xh;
      have_prev_ = true;
    }
    target_ = pl.x1;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      out->beta_dot[i] = e.beta_dot[i];
      speed[i] = e.speed[i];
    }
    *executed = e.executed;

    // Targets: the end lines, pointing the way continuity along the arc leads.
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (pl.b_norm[i] < kAtIcr()) continue;
      const T sgn = (pl.a[i].x * pl.h[i].x + pl.a[i].y * pl.h[i].y) < zero ? -one : one;
      const Vec2<T> dir = {sgn * pl.b[i].x / pl.b_norm[i], sgn * pl.b[i].y / pl.b_norm[i]};
      target[i].dir = dir;
      target[i].beta_d = sm::wrap_pi(sm::atan2(dir.y, dir.x) - g.alpha[i]);
      target[i].speed = sgn * pl.b_norm[i] * pl.norm;
      target[i].moving = true;
      out->beta_error[i] = sm::wrap_pi(target[i].beta_d - beta[i]);
      out->alignment[i] = pl.h[i].x * dir.x + pl.h[i].y * dir.y;
    }
    out->mode = TransientMode::IcrPath;
    out->reference = limiting;
    out->progress = t;
    if (measure_) out->commanded = normals_concurrency(g, e.phi_next, e.use, p.parallel_tolerance);
  }

  /// Ticks on which the slew limit left no concurrent step with propulsion
  /// and the body waited (included in infeasible_ticks()).
  uint32_t slew_waits() const { return slew_waits_; }

 private:
  /// What one tick's plan fixes before the path point is chosen.
  struct Plan {
    Vec2<T> h[kModuleCount];  ///< measured headings (unit, F_b)
    T phi[kModuleCount];      ///< measured headings [rad]
    Vec2<T> a[kModuleCount];  ///< u_i(X_s)
    Vec2<T> b[kModuleCount];  ///< u_i(X_1)
    T b_norm[kModuleCount];
    T step_i[kModuleCount];  ///< each module's largest turn this tick [rad]
    Vec3<T> xs, x1;
    T norm;  ///< |(v_x, v_y, omega L)| of the command
    T dt, inv_L, step_max;
  };

  /// The command of the path point X(t).
  struct Emit {
    T beta_dot[kModuleCount];    ///< [rad/s]
    T speed[kModuleCount];       ///< along the measured heading [m/s]
    T speed_full[kModuleCount];  ///< the same at the command's speed (kappa = 1) [m/s]
    BodyTwist<T> executed_full;  ///< the twist at the command's speed
    T kappa;                     ///< the speed share driven: cos of the remaining arc, 0 waiting
    T phi_next[kModuleCount];    ///< commanded headings at the end of the tick [rad]
    bool use[kModuleCount];      ///< driving
    BodyTwist<T> executed;
    Vec3<T> lines;  ///< X(t), unit
    Vec3<T> xh;     ///< the twist's direction
    bool valid;     ///< X(t) is finite and not zero
  };

  /// Steps 5 and 6 for the path point t (t = 0 and wait: the body waits).
  void emit(const ShapeGeometry<T>& g, const Plan& pl, T t, bool wait, Emit* e) const {
    const T zero = static_cast<T>(0);
    const T one = static_cast<T>(1);
    const T at_icr = kAtIcr();
    const Vec3<T> xn = {(one - t) * pl.xs.x + t * pl.x1.x, (one - t) * pl.xs.y + t * pl.x1.y,
                        (one - t) * pl.xs.z + t * pl.x1.z};
    const T xn_norm = sm::sqrt(xn.x * xn.x + xn.y * xn.y + xn.z * xn.z);
    Vec2<T> h_next[kModuleCount];
    bool held[kModuleCount];
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      e->beta_dot[i] = zero;
      e->speed[i] = zero;
      e->speed_full[i] = zero;
      e->use[i] = false;
      e->phi_next[i] = pl.phi[i];
      h_next[i] = pl.h[i];
      Vec2<T> u = {(one - t) * pl.a[i].x + t * pl.b[i].x, (one - t) * pl.a[i].y + t * pl.b[i].y};
      T un = sm::hypot(u.x, u.y);
      held[i] = !(un >= at_icr * xn_norm) || !sm::is_finite(un);
      if (held[i]) {
        // At the ICR its line is free and it does not drive: it turns
        // toward the line it leaves the ICR along (b - a), or holds.
        u = {pl.b[i].x - pl.a[i].x, pl.b[i].y - pl.a[i].y};
        un = sm::hypot(u.x, u.y);
        if (!(un >= at_icr) || !sm::is_finite(un)) continue;
      } else {
        e->use[i] = !wait;
      }
      T cr = cross(pl.h[i], u);
      T dt_ = pl.h[i].x * u.x + pl.h[i].y * u.y;
      if (dt_ < zero) {  // the line, not the direction
        cr = -cr;
        dt_ = -dt_;
      }
      T delta = sm::atan2(cr, dt_);
      // Driving modules are within their step by construction (the clamp
      // only removes rounding at the boundary): the braking bound's step,
      // or at t = 0 the rate limit's (path_step holds the path at the
      // start for a module between the two); while the body waits, or for
      // a module at the ICR, a module is turned at its braking-bounded limit.
      const T lim = e->use[i] ? pl.step_max : pl.step_i[i];
      delta = sm::clamp(delta, -lim, lim);
      e->beta_dot[i] = delta / pl.dt;
      e->phi_next[i] = pl.phi[i] + delta;
      if (!held[i]) h_next[i] = {u.x / un, u.y / un};
    }
    e->executed = BodyTwist<T>{zero, zero, zero};
    e->executed_full = e->executed;
    e->kappa = zero;
    e->valid = xn_norm > zero && sm::is_finite(xn_norm);
    if (!e->valid) return;
    // The twist of the commanded lines nearest the target: X(t) itself
    // when the lines fix the ICR; when they do not (collinear modules on
    // their common normal, e.g. shape I driving sideways), the member of
    // the family nearest X_1, so noise in the measured lines never turns
    // into motion the command did not ask for.
    Vec3<T> xh = {xn.x / xn_norm, xn.y / xn_norm, xn.z / xn_norm};
    Vec3<T> xf = fit_start(g, h_next, pl.inv_L, pl.x1);
    if (dot(xf, xn) < zero) xf = neg(xf);
    // xf replaces X(t) only where the lines do not tell them apart (1 mrad).
    const T tol = static_cast<T>(1e-3);
    bool same_lines = true;
    for (uint8_t i = 0; i < kModuleCount && same_lines; ++i) {
      if (held[i]) continue;
      const Vec2<T> uf = axis_velocity(xf, g.axis[i], pl.inv_L);
      same_lines = sm::abs(cross(h_next[i], uf)) <= tol * sm::hypot(uf.x, uf.y);
    }
    if (same_lines) xh = xf;
    e->lines = {xn.x / xn_norm, xn.y / xn_norm, xn.z / xn_norm};
    e->xh = xh;
    e->kappa = wait ? zero : sm::max(zero, dot(xh, pl.x1));
    const T scale = pl.norm * e->kappa;
    e->executed = BodyTwist<T>{scale * xh.x, scale * xh.y, scale * xh.z * pl.inv_L};
    e->executed_full = BodyTwist<T>{pl.norm * xh.x, pl.norm * xh.y, pl.norm * xh.z * pl.inv_L};
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (held[i] || wait) continue;  // exactly 0: a module at the ICR, or waiting, does not drive
      const Vec2<T> v = point_velocity(e->executed_full, g.axis[i]);
      e->speed_full[i] = v.x * pl.h[i].x + v.y * pl.h[i].y;
      e->speed[i] = e->kappa * e->speed_full[i];
    }
  }

  /// Wheel rates w that change by at most slew.step.
  static bool within_slew(const WheelRates<T>& w, const WheelSlew<T>& slew) {
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!(sm::abs(w.left[i] - slew.left[i]) <= slew.step)) return false;
      if (!(sm::abs(w.right[i] - slew.right[i]) <= slew.step)) return false;
    }
    return true;
  }

  /// With the slew: the body speed along the path point's twist, as a
  /// share sigma in [0, 1] of the command's (sigma = kappa without the
  /// slew), that keeps every wheel within the slew and within
  /// wheel_rate_max; the one nearest kappa. Writes the wheel rates, speeds
  /// and twist of that share into *w and *e; false when no share is
  /// feasible (e and w unchanged).
  static bool fit_speed_to_slew(Emit* e, const WheelSlew<T>& slew, const RobotParams<T>& p,
                                WheelRates<T>* w) {
    const T zero = static_cast<T>(0);
    const T one = static_cast<T>(1);
    const T none[kModuleCount] = {zero, zero, zero, zero};
    const WheelRates<T> s = constrained_wheel_rates(none, e->beta_dot, zero, p);
    const WheelRates<T> f = constrained_wheel_rates(e->speed_full, e->beta_dot, e->executed_full.omega, p);
    if (f.steering_saturated) return false;
    T lo = zero, hi = one;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      for (uint8_t side = 0; side < 2; ++side) {
        const T st = side ? s.right[i] : s.left[i];
        const T pr = (side ? f.right[i] : f.left[i]) - st;  // propulsion per unit share
        const T prev = side ? slew.right[i] : slew.left[i];
        // |sigma pr + st - prev| <= step and |sigma pr + st| <= wheel_rate_max.
        const T bounds[2][2] = {{prev - slew.step, prev + slew.step}, {-p.wheel_rate_max, p.wheel_rate_max}};
        for (uint8_t b = 0; b < 2; ++b) {
          const T l = bounds[b][0] - st, u = bounds[b][1] - st;  // l <= sigma pr <= u
          if (pr > zero) {
            lo = sm::max(lo, l / pr);
            hi = sm::min(hi, u / pr);
          } else if (pr < zero) {
            lo = sm::max(lo, u / pr);
            hi = sm::min(hi, l / pr);
          } else if (!(l <= zero && zero <= u)) {
            return false;
          }
        }
      }
    }
    if (!(lo <= hi)) return false;
    const T sigma = sm::clamp(e->kappa, lo, hi);
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      w->left[i] = s.left[i] + sigma * (f.left[i] - s.left[i]);
      w->right[i] = s.right[i] + sigma * (f.right[i] - s.right[i]);
      e->speed[i] = e->speed_full[i];
    }
    // The twist and speeds at the command's scale; the common scale carries
    // sigma (a share of f's propulsion parts, which carry f's own scale).
    e->executed = e->executed_full;
    w->propulsion_scale = sigma * f.propulsion_scale;
    w->steering_saturated = false;
    return true;
  }

  /// Waiting within the slew: every wheel's propulsion part (the mean of its
  /// pair) goes to zero, and each module's steering part moves toward the
  /// waiting command's by what the slew leaves after that; a module whose
  /// propulsion exceeds the slew keeps what the slew cannot remove.
  static void wait_within_slew(const WheelSlew<T>& slew, const RobotParams<T>& p, T dt, Emit* e,
                               WheelRates<T>* w) {
    const T zero = static_cast<T>(0);
    const T half = static_cast<T>(0.5);
    const T k_steer = p.wheel_to_centre / p.wheel_radius;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const T p0 = half * (slew.left[i] + slew.right[i]);
      const T s0 = half * (slew.right[i] - slew.left[i]);
      const T budget = slew.step - sm::abs(p0);
      T pn = zero, sn = s0;
      if (budget >= zero) {
        sn = s0 + sm::clamp(k_steer * e->beta_dot[i] - s0, -budget, budget);
      } else {
        pn = p0 - (p0 > zero ? slew.step : -slew.step);
      }
      w->left[i] = pn - sn;
      w->right[i] = pn + sn;
      const T rate = k_steer > zero ? sn / k_steer : zero;
      e->phi_next[i] += (rate - e->beta_dot[i]) * dt;
      e->beta_dot[i] = rate;
      e->speed[i] = zero;
      e->use[i] = pn != zero;
    }
    e->executed = BodyTwist<T>{zero, zero, zero};
    w->propulsion_scale = zero;
    w->steering_saturated = false;
  }
  /// cos of the target jump that starts a new transient (0.1 rad).
  static T kRestartCos() { return static_cast<T>(0.995); }
  /// The share of the slew step the braking bound plans the steering
  /// deceleration with (the rest is left for catching up a lag).
  static T kPlanShare() { return static_cast<T>(0.5); }
  /// The braking bound never limits a module's step below this share of
  /// steer_rate_max dt (the slew check catches what it then allows).
  static T kMinStep() { return static_cast<T>(0.2); }
  /// Bisection steps for the largest path step the slew passes.
  static constexpr uint8_t kBisections = 8;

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
  /// ICR of X_s, the line of u_i(X(t')) stays within asin(s_i) of the
  /// measured line h_i for all t' in [0, t]; *limiting is the module that
  /// sets it. A module at the start's ICR constrains nothing (its line is
  /// free; it does not drive until it leaves the ICR within a step of its
  /// line). s_i is each module's step with the braking bound, s_max the
  /// rate limit's (s_i <= s_max). -1 when some module is farther than
  /// asin(s_i) from its line at X_s; with hold, the braking bound limits
  /// only how far the path advances: a module farther than asin(s_i) but
  /// within asin(s_max) lets the path advance only while its line gets no
  /// farther than at the start (largest_step; the module turning at up to
  /// steer_rate_max), -1 only beyond asin(s_max).
  static T path_step(const ShapeGeometry<T>& g, const Vec2<T> h[kModuleCount], const Vec3<T>& xs,
                     const Vec2<T> b[kModuleCount], T inv_L, const T s_i[kModuleCount], T s_max, bool hold,
                     T t_cap, uint8_t* limiting) {
    T t = t_cap;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      const Vec2<T> a = axis_velocity(xs, g.axis[i], inv_L);
      const Vec2<T> d = {b[i].x - a.x, b[i].y - a.y};
      if (sm::hypot(a.x, a.y) < kAtIcr()) {
        // Leaving the ICR: its line tends to that of d; until it is within a
        // step of it, the path waits at the start (t = 0).
        const T dn = sm::hypot(d.x, d.y);
        if (dn >= kAtIcr() && sm::abs(cross(h[i], d)) > s_i[i] * dn && t > static_cast<T>(0)) {
          t = static_cast<T>(0);
          *limiting = i;
        }
        continue;
      }
      const T ti = largest_step(h[i], a, d, s_i[i], hold ? s_max : s_i[i]);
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
  /// is farther than asin(s_hold) at t = 0 (s <= s_hold). Between the two
  /// (the start's line reachable, but beyond the braking bound's step) the
  /// bound is the start's own offset: the path advances while the line
  /// stays no farther than it is at t = 0 (0 if it moves away at once).
  /// (cross(h, a + t d))^2 <= s^2 |a + t d|^2 is the quadratic
  /// A t^2 + B t + C <= 0.
  static T largest_step(Vec2<T> h, Vec2<T> a, Vec2<T> d, T s, T s_hold) {
    const T zero = static_cast<T>(0);
    const T one = static_cast<T>(1);
    const T c0 = cross(h, a), c1 = cross(h, d);
    const T aa = a.x * a.x + a.y * a.y;
    T s2 = s * s;
    T C = c0 * c0 - s2 * aa;
    if (C > zero) {
      if (c0 * c0 - s_hold * s_hold * aa > zero) return -one;
      s2 = c0 * c0 / aa;  // the start's offset, sin^2
      C = zero;
    }
    const T A = c1 * c1 - s2 * (d.x * d.x + d.y * d.y);
    const T B = static_cast<T>(2) * (c0 * c1 - s2 * (a.x * d.x + a.y * d.y));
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
  uint32_t slew_waits_ = 0;
};

}  // namespace htetro
