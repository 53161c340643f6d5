// The shape-lock state machine.
//
//   Unlocked --confirm(s)--> Confirming(s) --all switches of s closed--> Locked(s)
//   Confirming --timeout--> Unlocked (event Timeout, magnets off)
//   Locked --a required switch opens (even briefly)--> Lost (event Lost; magnets stay on)
//   any --release()--> Unlocked (magnets off)
//   any --confirm(s')--> Confirming(s')
//   Locked --begin_move()--> Moving (a hinge move owns the magnets)
//   Moving --adopt(lattice, ...)--> Locked(lattice) (the move's target switch confirmed)
//   Moving --lose(magnets)--> Lost (the move failed; the latched hinges' magnets stay on)
// Magnets: off while Unlocked/Confirming (the hinge must be free to settle),
// the shape's mask once Locked, unchanged when Lost.
//
// Locked is a lattice state (hinge angles, docs/transformation.md): one of
// the seven shapes (named), or an intermediate state of a transformation
// plan that is no shape; switches required and magnets held are stored when
// the lock is made.
#pragma once

#include <stdint.h>

#include "app/config.hpp"

namespace htetro {
namespace fw {

enum class LockState : uint8_t { Unlocked = 0, Confirming = 1, Locked = 2, Lost = 3, Moving = 4 };
enum class LockEvent : uint8_t { None = 0, Locked = 1, Timeout = 2, Lost = 3 };

class ShapeLock {
 public:
  /// Boot state: Unlocked with the given magnets energised.
  void reset(uint8_t boot_magnets);
  void release();
  void confirm(Shape s, uint32_t now_us);
  /// Advances with the debounced switch mask; call once per tick.
  /// opened_since: switches that opened (debounced) since the last call,
  /// even if closed again (Debouncer::take_opened); while Locked, any
  /// required one among them means Lost.
  LockEvent update(uint8_t switches_closed, uint32_t now_us, const LockTable& table, uint32_t timeout_us,
                   uint8_t opened_since = 0);

  /// Locked -> Moving; magnets are then set with set_magnets() by the move.
  void begin_move() { state_ = LockState::Moving; }
  void set_magnets(uint8_t m) { magnets_ = m; }
  /// Moving -> Locked in the lattice state h, with these switches required
  /// and magnets held; named: h is shape s.
  void adopt(const HingeAnglesDeg& h, bool named, Shape s, uint8_t required, uint8_t magnets);
  /// -> Lost, holding `magnets`.
  void lose(uint8_t magnets) {
    state_ = LockState::Lost;
    magnets_ = magnets;
  }

  LockState state() const { return state_; }
  Shape shape() const { return shape_; }
  uint8_t magnets() const { return magnets_; }
  /// Locked in one of the seven shapes.
  bool locked_in(Shape s) const { return state_ == LockState::Locked && named_ && shape_ == s; }
  /// Locked in some lattice state (lattice() says which).
  bool locked() const { return state_ == LockState::Locked; }
  bool named() const { return named_; }
  const HingeAnglesDeg& lattice() const { return lattice_; }

 private:
  LockState state_ = LockState::Unlocked;
  Shape shape_ = Shape::O;
  bool named_ = true;
  HingeAnglesDeg lattice_ = {{0, 180, 0}};
  uint8_t required_ = 0;
  uint8_t magnets_ = 0;
  uint32_t since_us_ = 0;
};

}  // namespace fw
}  // namespace htetro
