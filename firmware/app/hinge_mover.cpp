#include "app/hinge_mover.hpp"

#include "htetro/scalar_math.hpp"

namespace htetro {
namespace fw {

constexpr float HingeMover::kSteerToleranceRad;
constexpr float HingeMover::kOvershootMarginDeg;
constexpr float HingeMover::kOvershootMarginFraction;
constexpr float HingeMover::kCreepRate;
constexpr float HingeMover::kAccelMax;
constexpr float HingeMover::kRateCap;
constexpr uint32_t HingeMover::kSteerTimeLimitUs;
constexpr uint32_t HingeMover::kLatchTicks;

namespace {

constexpr float kDegToRad = 0.017453292519943295f;

/// Wheel rates that turn a module on the spot at beta_dot (E1:
/// beta_dot = r_w (w_R - w_L) / (2 d)), added to (*left, *right).
void add_steering(float beta_dot, const RobotParams<float>& p, float* left, float* right) {
  const float w = p.wheel_to_centre * beta_dot / p.wheel_radius;
  *left -= w;
  *right += w;
}

/// P steering toward beta_d, limited to steer_rate_max [rad/s].
float steer_rate(float beta_d, float beta, const RobotParams<float>& p) {
  return sm::clamp(p.steer_kp * sm::wrap_pi(beta_d - beta), -p.steer_rate_max, p.steer_rate_max);
}

}  // namespace

void HingeMover::start(const HingeAnglesDeg& from, uint8_t hinge, int16_t to_deg, uint32_t now_us,
                       const RobotParams<float>& p) {
  s_.from = from;
  s_.lattice = from;
  s_.hinge = hinge;
  s_.to_deg = to_deg;
  for (uint8_t k = 0; k < kHingeCount; ++k) s_.h[k] = static_cast<float>(from.h[k]) * kDegToRad;
  s_.target_rad = static_cast<float>(to_deg) * kDegToRad;
  s_.direction = to_deg > from.h[hinge] ? 1.0f : -1.0f;
  s_.rate = 0.0f;
  s_.moving = moving_blocks_mask(hinge);
  s_.magnets = lock_mask(from);
  s_.watch = static_cast<uint8_t>(lock_mask(from) & ~hinge_lock_group(hinge));
  s_.target_bit = lock_bit(hinge, to_deg);
  s_.target_seen_open = false;
  s_.steering_chosen = false;
  s_.latch_ticks = 0;
  s_.phase_since_us = now_us;
  // Time limit of the turn: the trapezoid's duration at the slowest rate the
  // wheels allow over the sweep, doubled, plus 3 s for the creep to the switch.
  // The levers (module positions from the hinge in each moving block's own
  // frame) do not change while the hinge turns: the wheel limit's rate is
  // computed once here, the wheel rates per unit hinge rate at the turn's start.
  const float rate_max = hinge_rate_limit(s_.h, hinge, p, kRateCap);
  s_.rate_max = rate_max;
  const float sweep = sm::abs(s_.target_rad - s_.h[hinge]);
  // The estimate integrates the wheels: traction loss makes it run ahead of
  // the hinge in proportion to the sweep, so the margin grows with it.
  s_.overshoot_margin = kOvershootMarginDeg * kDegToRad + kOvershootMarginFraction * sweep;
  const float t = rate_max > 0.0f ? sweep / rate_max + rate_max / kAccelMax : 10.0f;
  s_.time_limit_us = static_cast<uint32_t>((2.0f * t + 3.0f) * 1e6f);
  s_.phase = MovePhase::Steering;
}

MoveEnd HingeMover::fail(MoveEnd why, WheelSet* wheels) {
  *wheels = zero_wheels();
  s_.phase = MovePhase::Failed;
  return why;
}

MoveEnd HingeMover::update(const MoveInputs& in, const RobotParams<float>& p, WheelSet* wheels) {
  *wheels = zero_wheels();
  if (!active()) return MoveEnd::None;
  // A latched hinge's switch opened: the body is not in the state we think.
  if ((s_.watch & static_cast<uint8_t>(~in.switches)) != 0 || (s_.watch & in.opened_since) != 0) {
    return fail(MoveEnd::Morphology, wheels);
  }
  const uint32_t in_phase = in.now_us - s_.phase_since_us;

  if (s_.phase == MovePhase::Steering) {
    if (!s_.steering_chosen) {
      // The heading (and its 180 deg flip) is chosen once, from where the
      // modules point now, and kept for the whole move.
      const HingeMoveCommand<float> c =
          hinge_move_command(s_.h, s_.hinge, 0.0f, in.beta, p, p.flip_hysteresis);
      for (uint8_t i = 0; i < kModuleCount; ++i) s_.beta_d[i] = c.beta_d[i];
      s_.steering_chosen = true;
    }
    bool aligned = true;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!((s_.moving >> i) & 1u)) continue;
      aligned = aligned && sm::abs(sm::wrap_pi(s_.beta_d[i] - in.beta[i])) <= kSteerToleranceRad;
      add_steering(steer_rate(s_.beta_d[i], in.beta[i], p), p, &wheels->left[i], &wheels->right[i]);
    }
    if (aligned) {
      // Wheel rates per unit hinge rate for the whole turn (the headings
      // chosen above are held, so the flip choice does not change either).
      const HingeMoveCommand<float> unit =
          hinge_move_command(s_.h, s_.hinge, 1.0f, in.beta, p, p.flip_hysteresis);
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        s_.unit_left[i] = unit.left[i];
        s_.unit_right[i] = unit.right[i];
      }
      *wheels = zero_wheels();
      s_.magnets = static_cast<uint8_t>(s_.magnets & ~hinge_lock_group(s_.hinge));
      s_.phase = MovePhase::Turning;
      s_.phase_since_us = in.now_us;
    } else if (in_phase > kSteerTimeLimitUs) {
      return fail(MoveEnd::Stalled, wheels);
    }
    return MoveEnd::None;
  }

  if (s_.phase == MovePhase::Turning) {
    // The hinge angle, integrated from the moving modules' measured wheels.
    const float w_est = estimate_hinge_rate(s_.h, s_.hinge, in.beta, in.wheel_left, in.wheel_right, p);
    s_.h[s_.hinge] += w_est * in.dt;
    const bool target_closed = s_.target_bit != 0 && (in.switches & s_.target_bit) == s_.target_bit;
    if (!target_closed) s_.target_seen_open = true;
    if (target_closed && s_.target_seen_open) {
      s_.magnets = static_cast<uint8_t>(s_.magnets | s_.target_bit);
      s_.phase = MovePhase::Latching;
      s_.phase_since_us = in.now_us;
      s_.rate = 0.0f;
      return MoveEnd::None;
    }
    const float past = (s_.h[s_.hinge] - s_.target_rad) * s_.direction;  // > 0: beyond the target
    if (past > s_.overshoot_margin || in_phase > s_.time_limit_us) return fail(MoveEnd::Stalled, wheels);
    float w = hinge_rate_command(s_.target_rad - s_.h[s_.hinge], s_.rate, in.dt, s_.rate_max, kAccelMax);
    // Never slower than the creep toward the target before the switch closes
    // (the estimate may be short or long of the true angle).
    w = s_.direction * sm::max(s_.direction * w, kCreepRate);
    w = sm::clamp(w, s_.rate - kAccelMax * in.dt, s_.rate + kAccelMax * in.dt);
    s_.rate = w;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!((s_.moving >> i) & 1u)) continue;
      wheels->left[i] = s_.unit_left[i] * w;  // hinge_move_command is linear in the rate
      wheels->right[i] = s_.unit_right[i] * w;
      // Hold the heading against disturbances while the block turns.
      add_steering(steer_rate(s_.beta_d[i], in.beta[i], p), p, &wheels->left[i], &wheels->right[i]);
    }
    return MoveEnd::None;
  }

  // Latching: wheels at zero, the target magnet on, for kLatchTicks ticks.
  if (++s_.latch_ticks >= kLatchTicks) {
    s_.lattice.h[s_.hinge] = s_.to_deg;
    s_.h[s_.hinge] = s_.target_rad;
    s_.phase = MovePhase::Done;
    return MoveEnd::Done;
  }
  return MoveEnd::None;
}

}  // namespace fw
}  // namespace htetro
