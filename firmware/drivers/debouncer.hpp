// Debouncer for up to eight digital inputs, on the samples' timestamps.
//
// A bit's stable state changes when every raw sample for at least `window`
// of time disagrees with it: from the first disagreeing sample (time t0) to
// a later disagreeing sample at t >= t0 + window, with no agreeing sample in
// between (an agreeing sample restarts the wait). The sampling rate does not
// matter: samples 1 ms apart and samples 20 ms apart (the AVR main loop while
// the control tick runs) both accept a change after `window` of time, so a
// change is accepted at the first sample taken `window` or more after the
// first sample that saw it. A window of 0 accepts every sample as it comes.
// Timestamps are a wrapping microsecond clock (differences are taken).
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {

class Debouncer {
 public:
  /// window_ms [ms]; initial stable state `initial`.
  void reset(uint8_t window_ms, uint8_t initial);
  /// Feeds one raw sample taken at now_us [us]; returns the debounced state.
  uint8_t update(uint8_t raw, uint32_t now_us);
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
  uint32_t window_us_ = 0;
  uint8_t stable_ = 0;
  uint8_t opened_ = 0;
  uint8_t pending_ = 0;  ///< bits disagreeing since since_us_[bit]
  uint32_t since_us_[8] = {0, 0, 0, 0, 0, 0, 0, 0};
};

}  // namespace fw
}  // namespace htetro
