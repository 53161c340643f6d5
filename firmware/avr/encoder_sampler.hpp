// The four AMT20x steering encoders sampled in the background (ATmega2560):
// interrupt-driven SPI instead of a busy-wait with a 20 us delay per byte
// (~40,000 cycles of every tick before).
//
// Timing: Timer1's compare B fires kLeadUs before every control tick
// (compare A) and starts a sample set: module 0..3 in turn, each the
// rd_pos exchange of drivers/amt20x.hpp (Amt20xRead, the same byte machine
// the blocking driver runs). SPI_STC_vect takes each byte clocked in and
// starts Timer2 (one-shot CTC) for the datasheet's kByteGapUs gap;
// TIMER2_COMPA_vect stops it and sends the next byte. A set is 16 bytes (no busy replies): ~0.7 ms on the
// board at 500 kHz, ~2 ms under simavr (a byte takes 100 us there); the
// worst case (16 busy polls on every module) is 76 bytes, ~3.1 ms on the
// board, inside kLeadUs. The tick reads a set 4 ms old at most.
//
// read(module) (main loop): the module's latest reading once a set completed,
// once: Timeout when the set failed for it, or when no set completed since
// the last read of that module (a stuck sampler is an encoder fault, never
// a stale angle). A set still running when the next compare B fires is not
// restarted.
#pragma once

#include <stdint.h>

#include "drivers/abs_encoder.hpp"
#include "drivers/amt20x.hpp"

namespace htetro {
namespace fw {
namespace avr {

class Amt20xSampler : public AbsoluteEncoder {
 public:
  static constexpr uint16_t kLeadUs = 4000;  ///< set start before the tick [us]

  /// After Spi::init(), Clock::init() and TickTimer::init(): enables the
  /// SPI interrupt and Timer1 compare B.
  void init();
  EncoderStatus read(uint8_t module, uint16_t* counts) override;
  uint16_t counts_per_turn() const override { return 4096; }

  // Interrupt bodies, inlined into avr/encoder_sampler.cpp's ISRs (an
  // out-of-line call would make each ISR save every call-clobbered register).
  inline void on_set_start();  ///< TIMER1_COMPB_vect
  inline void on_spi_byte();   ///< SPI_STC_vect
  inline void on_gap_end();    ///< TIMER2_COMPA_vect

 private:
  inline void begin_module();
  inline void arm_gap();

  // No member is volatile (a volatile member would need a run-time
  // constructor): the ISRs own the working state, and read() takes the
  // published set under cli(), whose memory clobber forces fresh loads.
  Amt20xRead seq_;
  uint8_t module_ = 4;  ///< module in progress; 4: no set running
  uint8_t next_out_ = 0;
  uint8_t ok_work_ = 0;  ///< bit i: module i read in the running set
  uint8_t ok_done_ = 0;  ///< the same of the last completed set
  /// Each module's latest good reading, written as its exchange ends (a
  /// set still running when the tick reads gives the fresher of two valid
  /// samples, never a torn one: read() copies under cli()).
  uint16_t counts_[4] = {0, 0, 0, 0};
  uint8_t done_gen_ = 0;  ///< completed sets, wraps
  uint8_t taken_gen_[4] = {0, 0, 0, 0};
};

/// The board's one sampler (its ISRs use it).
extern Amt20xSampler g_encoder_sampler;

}  // namespace avr
}  // namespace fw
}  // namespace htetro
