// Kinematics of one hinge move (issue 9; docs/transformation.md, "Hinge
// moves").
//
// While hinge k turns at rate omega_h = dh_k/dt with the other hinges locked
// and block 2 anchored, the moving side (hinge_chain.hpp) is one rigid body
// turning about the hinge point H_k at the block rate w = s_k omega_h
// (s_1 = -1, s_2 = s_3 = +1). Its ICR is H_k: each moving module's wheel
// heading must be perpendicular to its lever r_i = p_i - H_k (the paper's
// ICR condition, section III-B, with the hinge as the ICR), at speed
// |w| |r_i|. Every quantity of a moving module is taken in its OWN chassis
// frame, which turns with the block, so the steering target beta_d is
// constant during the move: the module steers once, before the hinge starts,
// and holds beta (beta_dot = 0). Anchored modules get zero speed.
//
// Wheels (wheel_rates.hpp with the block rate as the chassis yaw and
// beta_dot = 0): w_L,R = (v_i -+ d w) / r_w, so |w_L,R| <= (|r_i| + d)
// |omega_h| / r_w. hinge_rate_limit() keeps that within wheel_rate_max.
//
// Rate profile (closed loop): hinge_rate_command(remaining, rate_now, dt)
// returns the rate to hold for the next tick of length dt. It is the
// discrete-time trapezoid: the largest rate from which braking at accel_max
// per tick (rates v, v - a dt, v - 2 a dt, ...) covers exactly `remaining`,
// capped at rate_max and reached from rate_now by at most a dt per tick. If
// the hinge angle follows the command exactly (h += omega dt) the move ends
// on the target with rate zero and |d omega/dt| <= accel_max throughout;
// with an estimated angle the same call closes the loop (an overshoot makes
// `remaining` change sign and the hinge comes back).
//
// Estimator: from the moving modules' measured velocities v_i (wheel speeds
// and steering angles, each in its chassis frame) the block rate is the least
// squares fit of v_i = w z x r_i: w = sum((z x r_i) . v_i) / sum |r_i|^2,
// and omega_h = s_k w.
#pragma once

#include <stdint.h>

#include "htetro/hinge_chain.hpp"
#include "htetro/module_targets.hpp"
#include "htetro/params.hpp"
#include "htetro/scalar_math.hpp"
#include "htetro/shape.hpp"
#include "htetro/twist.hpp"

namespace htetro {

template <typename T>
struct HingeMoveLimits {
  T accel_max = static_cast<T>(0.5);  ///< |d omega_h / dt| bound [rad/s^2]
  T rate_cap = static_cast<T>(0.6);   ///< |omega_h| bound besides the wheels' [rad/s]
};

/// Per-module command during a hinge move. Index i is module (block) i+1.
template <typename T>
struct HingeMoveCommand {
  T beta_d[kModuleCount];       ///< steering target in the module's own chassis frame, (-pi, pi] [rad]
  T speed[kModuleCount];        ///< signed module speed along beta_d [m/s]; 0 when anchored
  T block_rate[kModuleCount];   ///< chassis yaw rate of the block relative to block 2 [rad/s]
  Vec2<T> lever[kModuleCount];  ///< r_i = steering axis - hinge, in the module's chassis frame [m]; 0 when
                                ///< anchored
  T left[kModuleCount];         ///< left wheel rate, steering held [rad/s]
  T right[kModuleCount];        ///< right wheel rate, steering held [rad/s]
  uint8_t moving;               ///< bit i: module i+1 is on the moving side
};

/// Levers r_i (axis - hinge, in block i's own frame [m]) of the blocks that
/// hinge `hinge` (0..2) turns at hinge angles h [rad]; zero for the others.
/// Returns the moving mask.
template <typename T>
uint8_t hinge_levers(const T hinge_rad[kHingeCount], uint8_t hinge, T block_side,
                     Vec2<T> lever[kModuleCount]) {
  const uint8_t moving = hinge < kHingeCount ? moving_blocks_mask(hinge) : static_cast<uint8_t>(0);
  const AnchoredChain<T> a = anchored_chain(hinge_rad, block_side);
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    lever[i] = {static_cast<T>(0), static_cast<T>(0)};
    if (!((moving >> i) & 1u)) continue;
    const Vec2<T> c = to_block_frame(a.block[i], a.hinge[hinge]);
    lever[i] = {-c.x, -c.y};
  }
  return moving;
}

/// Largest |omega_h| [rad/s] for which no wheel of the moving side exceeds
/// p.wheel_rate_max: wheel_rate_max r_w / max_i (|r_i| + d), and at most cap.
template <typename T>
T hinge_rate_limit(const T hinge_rad[kHingeCount], uint8_t hinge, const RobotParams<T>& p, T cap) {
  Vec2<T> lever[kModuleCount];
  const uint8_t moving = hinge_levers(hinge_rad, hinge, p.block_side, lever);
  T worst = static_cast<T>(0);
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    if (!((moving >> i) & 1u)) continue;
    worst = sm::max(worst, sm::sqrt(lever[i].x * lever[i].x + lever[i].y * lever[i].y) + p.wheel_to_centre);
  }
  if (!(worst > static_cast<T>(0))) return static_cast<T>(0);
  return sm::min(cap, p.wheel_rate_max * p.wheel_radius / worst);
}

/// Module targets and wheel rates for hinge `hinge` (0..2) turning at omega_h
/// [rad/s] at hinge angles h [rad]. beta_now [rad]: current steering angles
/// (the nearer of the two headings along the perpendicular is chosen, with
/// flip_hysteresis, as in module_targets.hpp). The steering target does not
/// depend on omega_h, so it is defined at omega_h = 0 (steer before moving).
template <typename T>
HingeMoveCommand<T> hinge_move_command(const T hinge_rad[kHingeCount], uint8_t hinge, T omega_h,
                                       const T beta_now[kModuleCount], const RobotParams<T>& p,
                                       T flip_hysteresis = sm::deg(static_cast<T>(10))) {
  HingeMoveCommand<T> out;
  out.moving = hinge_levers(hinge_rad, hinge, p.block_side, out.lever);
  const T w = static_cast<T>(hinge < kHingeCount ? moving_side_sign(hinge) : 0) * omega_h;
  const T inv_rw = static_cast<T>(1) / p.wheel_radius;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    if (!((out.moving >> i) & 1u)) {
      out.beta_d[i] = sm::wrap_pi(beta_now[i]);
      out.speed[i] = static_cast<T>(0);
      out.block_rate[i] = static_cast<T>(0);
      out.left[i] = static_cast<T>(0);
      out.right[i] = static_cast<T>(0);
      continue;
    }
    // In the block's own frame the hinge c = -r is the ICR; a unit block rate
    // gives the heading and the signed speed per unit rate (module_targets.hpp).
    const Vec2<T> c = {-out.lever[i].x, -out.lever[i].y};
    const ModuleTarget<T> unit = module_target(
        twist_from_icr_point(c, static_cast<T>(1)), Vec2<T>{static_cast<T>(0), static_cast<T>(0)},
        static_cast<T>(0), beta_now[i], static_cast<T>(0), flip_hysteresis);
    out.beta_d[i] = unit.beta_d;
    out.speed[i] = unit.speed * w;
    out.block_rate[i] = w;
    out.left[i] = (out.speed[i] - p.wheel_to_centre * w) * inv_rw;
    out.right[i] = (out.speed[i] + p.wheel_to_centre * w) * inv_rw;
  }
  return out;
}

/// Closed-loop rate command [rad/s] for the next tick (see the header
/// comment): remaining = target - estimated angle [rad], rate_now = the rate
/// commanded (or estimated) last tick [rad/s], dt > 0 [s], rate_max > 0,
/// accel_max > 0. Returns 0 on bad inputs.
template <typename T>
T hinge_rate_command(T remaining, T rate_now, T dt, T rate_max, T accel_max) {
  const T zero = static_cast<T>(0);
  if (!(dt > zero) || !(rate_max > zero) || !(accel_max > zero) || !sm::is_finite(remaining) ||
      !sm::is_finite(rate_now)) {
    return zero;
  }
  const T ad = accel_max * dt;
  const T unit = ad * dt;  // distance of one tick at rate a dt
  const T e = sm::abs(remaining);
  // Braking from rate (m + f) a dt covers unit ((m + 1) f + m (m + 1) / 2),
  // f in [0, 1]: m is the largest integer with m (m + 1) / 2 <= e / unit.
  const T x = e / unit;
  T mf = (sm::sqrt(static_cast<T>(8) * x + static_cast<T>(1)) - static_cast<T>(1)) / static_cast<T>(2);
  T v_brake;
  if (mf > static_cast<T>(1e6)) {
    v_brake = rate_max;  // far from the target: the cap rules
  } else {
    int32_t m = static_cast<int32_t>(mf);
    while (m > 0 && static_cast<T>(m) * static_cast<T>(m + 1) / static_cast<T>(2) > x) --m;
    while (static_cast<T>(m + 1) * static_cast<T>(m + 2) / static_cast<T>(2) <= x) ++m;
    const T tri = static_cast<T>(m) * static_cast<T>(m + 1) / static_cast<T>(2);
    const T f = sm::clamp((x - tri) / static_cast<T>(m + 1), zero, static_cast<T>(1));
    v_brake = (static_cast<T>(m) + f) * ad;
  }
  const T target = (remaining < zero ? -static_cast<T>(1) : static_cast<T>(1)) * sm::min(rate_max, v_brake);
  return sm::clamp(target, rate_now - ad, rate_now + ad);
}

/// Least-squares block rate w [rad/s] from n levers r_i [m] and measured
/// velocities v_i [m/s] (same frame per module): sum((z x r_i) . v_i) /
/// sum |r_i|^2. Returns 0 when every lever is zero.
template <typename T>
T block_rate_least_squares(const Vec2<T>* lever, const Vec2<T>* velocity, uint8_t n) {
  T num = static_cast<T>(0), den = static_cast<T>(0);
  for (uint8_t i = 0; i < n; ++i) {
    num += -lever[i].y * velocity[i].x + lever[i].x * velocity[i].y;
    den += lever[i].x * lever[i].x + lever[i].y * lever[i].y;
  }
  return den > static_cast<T>(0) ? num / den : static_cast<T>(0);
}

/// Estimated hinge rate omega_h [rad/s] of hinge `hinge` at angles h [rad]
/// from the measured steering angles beta[i] [rad, chassis frame] and wheel
/// rates [rad/s] of the moving modules: v_i = r_w (w_L + w_R) / 2 along beta_i.
template <typename T>
T estimate_hinge_rate(const T hinge_rad[kHingeCount], uint8_t hinge, const T beta[kModuleCount],
                      const T wheel_left[kModuleCount], const T wheel_right[kModuleCount],
                      const RobotParams<T>& p) {
  if (hinge >= kHingeCount) return static_cast<T>(0);
  Vec2<T> lever_all[kModuleCount];
  const uint8_t moving = hinge_levers(hinge_rad, hinge, p.block_side, lever_all);
  Vec2<T> lever[kModuleCount];
  Vec2<T> vel[kModuleCount];
  uint8_t n = 0;
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    if (!((moving >> i) & 1u)) continue;
    const T v = p.wheel_radius * (wheel_left[i] + wheel_right[i]) / static_cast<T>(2);
    lever[n] = lever_all[i];
    vel[n] = {v * sm::cos(beta[i]), v * sm::sin(beta[i])};
    ++n;
  }
  return static_cast<T>(moving_side_sign(hinge)) * block_rate_least_squares(lever, vel, n);
}

}  // namespace htetro
