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
  from_ = from;
  lattice_ = from;
  hinge_ = hinge;
  to_deg_ = to_deg;
  for (uint8_t k = 0; k < kHingeCount; ++k) h_[k] = static_cast<float>(from.h[k]) * kDegToRad;
  target_rad_ = static_cast<float>(to_deg) * kDegToRad;
  direction_ = to_deg > from.h[hinge] ? 1.0f : -1.0f;
  rate_ = 0.0f;
  moving_ = moving_blocks_mask(hinge);
  magnets_ = lock_mask(from);
  watch_ = static_cast<uint8_t>(lock_mask(from) & ~hinge_lock_group(hinge));
  target_bit_ = lock_bit(hinge, to_deg);
  target_seen_open_ = false;
  steering_chosen_ = false;
  latch_ticks_ = 0;
  phase_since_us_ = now_us;
  // Time limit of the turn: the trapezoid's duration at the slowest rate the
  // wheels allow over the sweep, doubled, plus 3 s for the creep to the switch.
  // The levers (module positions from the hinge in each moving block's own
  // frame) do not change while the hinge turns: the wheel limit's rate is
  // computed once here, the wheel rates per unit hinge rate at the turn's start.
  const float rate_max = hinge_rate_limit(h_, hinge, p, kRateCap);
  rate_max_ = rate_max;
  const float sweep = sm::abs(target_rad_ - h_[hinge]);
  // The estimate integrates the wheels: traction loss makes it run ahead of
  // the hinge in proportion to the sweep, so the margin grows with it.
  overshoot_margin_ = kOvershootMarginDeg * kDegToRad + kOvershootMarginFraction * sweep;
  const float t = rate_max > 0.0f ? sweep / rate_max + rate_max / kAccelMax : 10.0f;
  time_limit_us_ = static_cast<uint32_t>((2.0f * t + 3.0f) * 1e6f);
  phase_ = MovePhase::Steering;
}

MoveEnd HingeMover::fail(MoveEnd why, WheelSet* wheels) {
  *wheels = zero_wheels();
  phase_ = MovePhase::Failed;
  return why;
}

MoveEnd HingeMover::update(const MoveInputs& in, const RobotParams<float>& p, WheelSet* wheels) {
  *wheels = zero_wheels();
  if (!active()) return MoveEnd::None;
  // A latched hinge's switch opened: the body is not in the state we think.
  if ((watch_ & static_cast<uint8_t>(~in.switches)) != 0 || (watch_ & in.opened_since) != 0) {
    return fail(MoveEnd::Morphology, wheels);
  }
  const uint32_t in_phase = in.now_us - phase_since_us_;

  if (phase_ == MovePhase::Steering) {
    if (!steering_chosen_) {
      // The heading (and its 180 deg flip) is chosen once, from where the
      // modules point now, and kept for the whole move.
      const HingeMoveCommand<float> c = hinge_move_command(h_, hinge_, 0.0f, in.beta, p, p.flip_hysteresis);
      for (uint8_t i = 0; i < kModuleCount; ++i) beta_d_[i] = c.beta_d[i];
      steering_chosen_ = true;
    }
    bool aligned = true;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!((moving_ >> i) & 1u)) continue;
      aligned = aligned && sm::abs(sm::wrap_pi(beta_d_[i] - in.beta[i])) <= kSteerToleranceRad;
      add_steering(steer_rate(beta_d_[i], in.beta[i], p), p, &wheels->left[i], &wheels->right[i]);
    }
    if (aligned) {
      // Wheel rates per unit hinge rate for the whole turn (the headings
      // chosen above are held, so the flip choice does not change either).
      const HingeMoveCommand<float> unit =
          hinge_move_command(h_, hinge_, 1.0f, in.beta, p, p.flip_hysteresis);
      for (uint8_t i = 0; i < kModuleCount; ++i) {
        unit_left_[i] = unit.left[i];
        unit_right_[i] = unit.right[i];
      }
      *wheels = zero_wheels();
      magnets_ = static_cast<uint8_t>(magnets_ & ~hinge_lock_group(hinge_));
      phase_ = MovePhase::Turning;
      phase_since_us_ = in.now_us;
    } else if (in_phase > kSteerTimeLimitUs) {
      return fail(MoveEnd::Stalled, wheels);
    }
    return MoveEnd::None;
  }

  if (phase_ == MovePhase::Turning) {
    // The hinge angle, integrated from the moving modules' measured wheels.
    const float w_est = estimate_hinge_rate(h_, hinge_, in.beta, in.wheel_left, in.wheel_right, p);
    h_[hinge_] += w_est * in.dt;
    const bool target_closed = target_bit_ != 0 && (in.switches & target_bit_) == target_bit_;
    if (!target_closed) target_seen_open_ = true;
    if (target_closed && target_seen_open_) {
      magnets_ = static_cast<uint8_t>(magnets_ | target_bit_);
      phase_ = MovePhase::Latching;
      phase_since_us_ = in.now_us;
      rate_ = 0.0f;
      return MoveEnd::None;
    }
    const float past = (h_[hinge_] - target_rad_) * direction_;  // > 0: beyond the target
    if (past > overshoot_margin_ || in_phase > time_limit_us_) return fail(MoveEnd::Stalled, wheels);
    float w = hinge_rate_command(target_rad_ - h_[hinge_], rate_, in.dt, rate_max_, kAccelMax);
    // Never slower than the creep toward the target before the switch closes
    // (the estimate may be short or long of the true angle).
    w = direction_ * sm::max(direction_ * w, kCreepRate);
    w = sm::clamp(w, rate_ - kAccelMax * in.dt, rate_ + kAccelMax * in.dt);
    rate_ = w;
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      if (!((moving_ >> i) & 1u)) continue;
      wheels->left[i] = unit_left_[i] * w;  // hinge_move_command is linear in the rate
      wheels->right[i] = unit_right_[i] * w;
      // Hold the heading against disturbances while the block turns.
      add_steering(steer_rate(beta_d_[i], in.beta[i], p), p, &wheels->left[i], &wheels->right[i]);
    }
    return MoveEnd::None;
  }

  // Latching: wheels at zero, the target magnet on, for kLatchTicks ticks.
  if (++latch_ticks_ >= kLatchTicks) {
    lattice_.h[hinge_] = to_deg_;
    h_[hinge_] = target_rad_;
    phase_ = MovePhase::Done;
    return MoveEnd::Done;
  }
  return MoveEnd::None;
}

}  // namespace fw
}  // namespace htetro
