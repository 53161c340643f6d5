// Debouncer for up to eight digital inputs sampled at a fixed rate.
//
// A bit's stable state changes only after `samples` consecutive raw samples
// disagree with it (a counter per bit, reset by any agreeing sample). With
// samples = N at a 1 kHz sampling rate, a change is accepted N ms after it
// settles, and a bounce shorter than N ms is ignored.
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {

class Debouncer {
 public:
  /// samples >= 1; initial stable state `initial`.
  void reset(uint8_t samples, uint8_t initial);
  /// Feeds one raw sample; returns the debounced state.
  uint8_t update(uint8_t raw);
  uint8_t stable() const { return stable_; }
  /// Bits whose stable state went 1 -> 0 (switch opened) since the last
  /// call, even if they are back to 1 now; clears the record. Lets a reader
  /// that samples stable() less often than the debounce time (the 50 Hz
  /// tick) still see a short opening.
  uint8_t take_opened() {
    const uint8_t o = opened_;
    opened_ = 0;
    return o;
  }

 private:
  uint8_t samples_ = 1;
  uint8_t stable_ = 0;
  uint8_t opened_ = 0;
  uint8_t count_[8] = {0, 0, 0, 0, 0, 0, 0, 0};
};

}  // namespace fw
}  // namespace htetro
