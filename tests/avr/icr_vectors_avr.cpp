// The ICR path's fixed-point tick's test vectors on the ATmega2560 (run under
// simavr by fixed_icr_avr_test): GPIOR0 0x21/0x22 around every tick, then
// 0x80 + 16 rule + 2 shape + slewed (rule 0 the lambda core, 1 the ICR
// path), and inside an ICR tick 0x30 + k at the end of its phase k; at the
// end the 32-bit hash to GPIOR1 (low byte first), then 0xEE to GPIOR0, and
// the core sleeps with interrupts off (simavr: done).
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
// The ICR tick marks its phases (fixed_icr_path.hpp) on GPIOR0 as 0x30 + k.
#define HTETRO_ICR_PHASE(n) (GPIOR0 = (n))

#include "icr_vectors.hpp"

#ifndef HTETRO_ICR_VECTOR_CASES
#define HTETRO_ICR_VECTOR_CASES 140
#endif

int main() {
  cli();
  const uint32_t h = htetro::icr_vectors::run(
      HTETRO_ICR_VECTOR_CASES, [] { GPIOR0 = 0x21; },
      [](uint8_t rule, uint8_t shape, bool slewed) {
        GPIOR0 = 0x22;
        GPIOR0 = static_cast<uint8_t>(0x80 + 16 * rule + 2 * shape + (slewed ? 1 : 0));
      });
  for (uint8_t k = 0; k < 4; ++k) GPIOR1 = static_cast<uint8_t>(h >> (8 * k));
  GPIOR0 = 0xEE;
  sleep_enable();
  for (;;) sleep_cpu();
}
