// The fixed-point tick's test vectors on the ATmega2560 (run under simavr by
// fixed_core_avr_test): GPIOR0 0x11/0x12 around every step, 0x70 + mode
// after it, 0x81/0x82 around each non-concurrency measurement; at the end the 32-bit hash to GPIOR1 (low byte
// first), then 0xEE to GPIOR0, and the core sleeps with interrupts off (simavr: done).
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>

#include "fixed_vectors.hpp"

#ifndef HTETRO_FIXED_VECTOR_CASES
#define HTETRO_FIXED_VECTOR_CASES 500
#endif

int main() {
  cli();
  const uint32_t h = htetro::fixed_vectors::run(
      HTETRO_FIXED_VECTOR_CASES, [] { GPIOR0 = 0x11; },
      [](uint8_t mode) {
        GPIOR0 = 0x12;
        GPIOR0 = static_cast<uint8_t>(0x70 + mode);
      },
      [](bool begin) { GPIOR0 = begin ? 0x81 : 0x82; });
  for (uint8_t k = 0; k < 4; ++k) GPIOR1 = static_cast<uint8_t>(h >> (8 * k));
  GPIOR0 = 0xEE;
  sleep_enable();
  for (;;) sleep_cpu();
}
