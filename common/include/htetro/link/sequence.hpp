// Sequence-number rules (docs/protocol.md, "Sequence numbers"): 16-bit,
// compared in serial-number arithmetic so they wrap. A Hello resets the
// window; after it a command is New when 1 <= (seq - last) <= 32767,
// Duplicate when seq == last (a replay of the last command), Stale otherwise.
// The firmware consumes the seq of every well-formed new command, accepted
// or not, so no earlier frame can be replayed into a command later.
#pragma once

#include <stdint.h>

#include "htetro/link/protocol.hpp"

namespace htetro {
namespace link {

/// (a - b) as a signed 16-bit distance: > 0 when a is newer than b.
inline int16_t seq_distance(uint16_t a, uint16_t b) {
  const uint16_t d = static_cast<uint16_t>(a - b);
  return d < 0x8000u ? static_cast<int16_t>(d) : static_cast<int16_t>(static_cast<int32_t>(d) - 0x10000);
}

class SeqTracker {
 public:
  /// Starts a window at the Hello's seq: the next command must be newer.
  void reset(uint16_t hello_seq) {
    last_ = hello_seq;
    valid_ = true;
  }
  /// Ok for a new seq, Duplicate, Stale, or NoHandshake before any reset().
  Error check(uint16_t seq) const {
    if (!valid_) return Error::NoHandshake;
    const int16_t d = seq_distance(seq, last_);
    if (d > 0) return Error::Ok;
    return d == 0 ? Error::Duplicate : Error::Stale;
  }
  /// Records seq as the newest seen (call after check() returned Ok).
  void consume(uint16_t seq) { last_ = seq; }
  uint16_t last() const { return last_; }
  bool valid() const { return valid_; }
  /// Forgets the window (link lost): commands are NoHandshake until reset().
  void invalidate() { valid_ = false; }

 private:
  uint16_t last_ = 0;
  bool valid_ = false;
};

}  // namespace link
}  // namespace htetro
