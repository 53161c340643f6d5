// One hinge move of a shape transformation, as a firmware state (issue 9;
// docs/transformation.md, "Executing a move").
//
// The paper transforms hTetro by releasing hinge electromagnets and driving
// the modules, with limit switches confirming the new configuration. One
// move turns one hinge between two lattice angles with block 2 anchored and
// the other hinges latched. Phases:
//
//   Steering  every magnet of the start state stays on (the body is rigid);
//             the moving modules turn on the spot to the heading the core's
//             hinge_move_command() asks (perpendicular to the lever from the
//             hinge, in their own chassis frame); anchored modules hold 0.
//   Turning   the moving hinge's magnet is released; the hinge rate follows
//             hinge_rate_command() (acceleration-limited, no wheel above its
//             limit) toward the target on the hinge angle estimated from the
//             moving modules' wheel encoders and steering encoders
//             (estimate_hinge_rate(), integrated); near the target the hinge
//             creeps on until the target switch closes.
//   Latching  the target switch is closed (debounced): wheels zero, the
//             target set's magnet on; Done on the next tick.
//
// Failures (the caller stops every wheel at once and latches a fault; the
// magnets of the latched hinges stay on):
//   Morphology  a switch of a hinge that should stay latched opened;
//   Stalled     the target switch has not closed by the estimated angle plus
//               kOvershootMarginDeg + kOvershootMarginFraction x the sweep
//               (the wheel-based estimate runs ahead under traction loss),
//               or by the time limit (a stalled or
//               blocked hinge), or the modules could not steer in time.
// The mover never decides whether a move may start: Firmware::move_hinge
// checks the preconditions (at rest, latched, a collision-free lattice move).
#pragma once

#include <stdint.h>

#include "app/supervisor.hpp"
#include "htetro/hinge_move.hpp"
#include "htetro/lock_points.hpp"
#include "htetro/params.hpp"

namespace htetro {
namespace fw {

enum class MovePhase : uint8_t { Idle = 0, Steering = 1, Turning = 2, Latching = 3, Done = 4, Failed = 5 };
enum class MoveEnd : uint8_t { None = 0, Done = 1, Morphology = 2, Stalled = 3 };

/// What the mover reads each tick.
struct MoveInputs {
  const float* beta;         ///< calibrated steering angles [rad], 4
  const float* wheel_left;   ///< measured wheel rates [rad/s], 4 (encoder counts over the tick)
  const float* wheel_right;  ///< same, right wheels
  uint8_t switches;          ///< debounced closed mask
  uint8_t opened_since;      ///< switches that opened (debounced) since the last tick
  float dt;                  ///< tick length [s]
  uint32_t now_us;
};

class HingeMover {
 public:
  static constexpr float kSteerToleranceRad = 0.035f;  ///< pre-steer done within 2 deg
  static constexpr float kOvershootMarginDeg =
      8.0f;  ///< estimate past the target without the switch: stalled,
  static constexpr float kOvershootMarginFraction = 0.2f;  ///< ... plus this fraction of the sweep
  static constexpr float kCreepRate = 0.05f;  ///< [rad/s] toward the target once the profile has stopped
  static constexpr float kAccelMax = 0.5f;    ///< hinge acceleration limit [rad/s^2]
  static constexpr float kRateCap = 0.6f;     ///< hinge rate cap [rad/s]
  static constexpr uint32_t kSteerTimeLimitUs = 3000000u;
  static constexpr uint32_t kLatchTicks = 2;  ///< ticks with zero wheels and the new magnet on

  /// Begins a move of `hinge` (0..2) from the lattice state `from` [deg] to
  /// to_deg [deg]. The caller has checked that the move is allowed.
  void start(const HingeAnglesDeg& from, uint8_t hinge, int16_t to_deg, uint32_t now_us,
             const RobotParams<float>& p);
  /// One control tick: wheel rates for the four modules in *wheels.
  MoveEnd update(const MoveInputs& in, const RobotParams<float>& p, WheelSet* wheels);
  /// Ends the move now (another fault stopped the robot): Failed.
  void abort() { s_.phase = MovePhase::Failed; }

  bool active() const {
    return s_.phase == MovePhase::Steering || s_.phase == MovePhase::Turning ||
           s_.phase == MovePhase::Latching;
  }
  MovePhase phase() const { return s_.phase; }
  uint8_t hinge() const { return s_.hinge; }
  int16_t target_deg() const { return s_.to_deg; }
  /// Magnets to energise now: the start state's sets; without the moving
  /// hinge's from Turning on; plus the target set once Latching/Done.
  uint8_t magnets() const { return s_.magnets; }
  /// The switches that must stay closed (the other hinges' sets).
  uint8_t watched() const { return s_.watch; }
  /// Estimated angle of the moving hinge [rad].
  float estimate_rad() const { return s_.h[s_.hinge]; }
  /// Lattice state after a completed move (the start state while moving).
  const HingeAnglesDeg& lattice() const { return s_.lattice; }

 private:
  MoveEnd fail(MoveEnd why, WheelSet* wheels);

  /// The move's state: an aggregate without member initialisers, so that
  /// `s_{}` zero-fills it as a block (field by field, ~110 single-byte
  /// stores in the firmware's static constructor on the AVR).
  struct State {
    MovePhase phase;  ///< Idle (0) until start()
    HingeAnglesDeg from;
    HingeAnglesDeg lattice;
    uint8_t hinge;
    int16_t to_deg;
    float h[3];  ///< estimated hinge angles [rad]
    float target_rad;
    float direction;  ///< sign of the move (set by start())
    float rate;       ///< hinge rate commanded last tick [rad/s]
    float beta_d[4];
    uint8_t moving;
    uint8_t magnets;
    uint8_t watch;
    uint8_t target_bit;
    bool target_seen_open;  ///< the target switch opened since the turn began (same set at both ends)
    bool steering_chosen;
    float overshoot_margin;  ///< [rad]
    float rate_max;          ///< hinge_rate_limit of the move [rad/s] (the levers are constant)
    float unit_left[4];      ///< wheel rates per unit hinge rate, from the turn's start
    float unit_right[4];
    uint32_t phase_since_us;
    uint32_t time_limit_us;
    uint8_t latch_ticks;
  };
  State s_{};
};

}  // namespace fw
}  // namespace htetro
