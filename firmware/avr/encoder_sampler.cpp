#include "avr/encoder_sampler.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

#include "avr/pin_map.hpp"
#include "hal/probe.hpp"

namespace htetro {
namespace fw {
namespace avr {

Amt20xSampler g_encoder_sampler;

namespace {
// Timer2 (8-bit, otherwise unused) times the gap: CTC at F_CPU / 8 = 2 MHz,
// started per gap and stopped by its compare ISR (a one-shot), so the
// microsecond clock's Timer3 is never touched.
constexpr uint8_t kTimer2PerUs = 2;
// Timer1 runs at F_CPU / 64: 4 us a count.
constexpr uint16_t kTimer1Us = 4;
}  // namespace

void Amt20xSampler::init() {
  // SPI mode 0 (the AMT20x's), interrupt on every completed byte.
  SPCR = static_cast<uint8_t>((SPCR & ~((1 << CPOL) | (1 << CPHA))) | (1 << SPIE));
  TCCR2B = 0;                                 // stopped until a gap starts
  TCCR2A = static_cast<uint8_t>(1 << WGM21);  // CTC
  OCR2A = static_cast<uint8_t>(Amt20x::kByteGapUs * kTimer2PerUs - 1);
  TIMSK2 = static_cast<uint8_t>(1 << OCIE2A);
  OCR1B = static_cast<uint16_t>(OCR1A - kLeadUs / kTimer1Us);
  TIFR1 = static_cast<uint8_t>(1 << OCF1B);
  TIMSK1 |= static_cast<uint8_t>(1 << OCIE1B);
}

__attribute__((always_inline)) inline void Amt20xSampler::begin_module() {
  PM_CS_PORT &= static_cast<uint8_t>(~(1 << (PM_CS_FIRST_BIT + module_)));
  next_out_ = seq_.start();
}

__attribute__((always_inline)) inline void Amt20xSampler::arm_gap() {
  TCNT2 = 0;
  TIFR2 = static_cast<uint8_t>(1 << OCF2A);
  TCCR2B = static_cast<uint8_t>(1 << CS21);  // /8: start
}

__attribute__((always_inline)) inline void Amt20xSampler::on_set_start() {
  if (module_ < 4) return;  // the last set still runs: it is not restarted
  module_ = 0;
  ok_work_ = 0;
  begin_module();
  SPDR = next_out_;
}

__attribute__((always_inline)) inline void Amt20xSampler::on_spi_byte() {
  const uint8_t in = SPDR;
  const Amt20xRead::Step step = seq_.on_byte(in, &next_out_);
  if (step != Amt20xRead::Step::Send) {  // this module's exchange ended
    const uint8_t m = module_;
    if (step == Amt20xRead::Step::Done) {
      counts_[m] = seq_.counts();
      ok_work_ |= static_cast<uint8_t>(1u << m);
    }
    PM_CS_PORT |= static_cast<uint8_t>(1 << (PM_CS_FIRST_BIT + m));
    if (m == 3) {  // the set is complete: publish it
      ok_done_ = ok_work_;
      done_gen_ = static_cast<uint8_t>(done_gen_ + 1);
      module_ = 4;
      return;
    }
    module_ = static_cast<uint8_t>(m + 1);
    begin_module();
  }
  arm_gap();
}

__attribute__((always_inline)) inline void Amt20xSampler::on_gap_end() {
  TCCR2B = 0;  // stop: one gap
  SPDR = next_out_;
}

EncoderStatus Amt20xSampler::read(uint8_t module, uint16_t* counts) {
  if (module >= 4) return EncoderStatus::BadModule;
  const uint8_t sreg = SREG;
  cli();
  const uint8_t gen = done_gen_;
  const bool ok = (ok_done_ & (1u << module)) != 0;
  const uint16_t c = counts_[module];
  SREG = sreg;
  if (gen == taken_gen_[module]) return EncoderStatus::Timeout;  // no new set since the last read
  taken_gen_[module] = gen;
  if (!ok) return EncoderStatus::Timeout;
  *counts = c;
  return EncoderStatus::Ok;
}

}  // namespace avr
}  // namespace fw
}  // namespace htetro

// GPIOR0 kIsrBegin/kIsrEnd: the simavr bench counts these bodies per tick.
ISR(TIMER1_COMPB_vect) {
  GPIOR0 = htetro::fw::kIsrBegin;
  htetro::fw::avr::g_encoder_sampler.on_set_start();
  GPIOR0 = htetro::fw::kIsrEnd;
}
ISR(SPI_STC_vect) {
  GPIOR0 = htetro::fw::kIsrBegin;
  htetro::fw::avr::g_encoder_sampler.on_spi_byte();
  GPIOR0 = htetro::fw::kIsrEnd;
}
ISR(TIMER2_COMPA_vect) {
  GPIOR0 = htetro::fw::kIsrBegin;
  htetro::fw::avr::g_encoder_sampler.on_gap_end();
  GPIOR0 = htetro::fw::kIsrEnd;
}
