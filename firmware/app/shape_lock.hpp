// The shape-lock state machine.
//
//   Unlocked --confirm(s)--> Confirming(s) --all switches of s closed--> Locked(s)
//   Confirming --timeout--> Unlocked (event Timeout, magnets off)
//   Locked --a required switch opens (even briefly)--> Lost (event Lost; magnets stay on)
//   any --release()--> Unlocked (magnets off)
//   any --confirm(s')--> Confirming(s')
// Magnets: off while Unlocked/Confirming (the hinge must be free to settle),
// the shape's mask once Locked, unchanged when Lost.
#pragma once

#include <stdint.h>

#include "app/config.hpp"

namespace htetro {
namespace fw {

enum class LockState : uint8_t { Unlocked = 0, Confirming = 1, Locked = 2, Lost = 3 };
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

  LockState state() const { return state_; }
  Shape shape() const { return shape_; }
  uint8_t magnets() const { return magnets_; }
  bool locked_in(Shape s) const { return state_ == LockState::Locked && shape_ == s; }

 private:
  LockState state_ = LockState::Unlocked;
  Shape shape_ = Shape::O;
  uint8_t magnets_ = 0;
  uint32_t since_us_ = 0;
};

}  // namespace fw
}  // namespace htetro
