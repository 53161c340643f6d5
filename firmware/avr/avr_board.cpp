#include "avr/avr_board.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/delay_basic.h>

#include "avr/pin_map.hpp"
#include "hal/probe.hpp"

namespace {
volatile uint32_t g_clock_high_us = 0;  // Timer3 overflows x 32768 us
volatile uint8_t g_ticks_due = 0;
}  // namespace

// The reset cause, saved before the C runtime starts (.init3), and the
// stack paint (0xC5 from the end of .bss to RAMEND) for the high-water scan.
//
// The Mega's stk500v2 bootloader clears MCUSR before it jumps to the
// application, so WDRF alone never shows a watchdog reset on a real board.
// The watchdog therefore runs in interrupt + reset mode (WDIE | WDE): the
// first time-out runs WDT_vect, which only stores kWdtMagic in a .noinit
// word (SRAM survives the reset; .noinit lies past .bss, above the
// bootloader's own small .data/.bss) and re-arms nothing, so the hardware
// clears WDIE and the next time-out resets. Boot code tests and clears the
// word; MCUSR's WDRF stays a second source (no bootloader, ISP flashing).
uint8_t g_mcusr_at_boot __attribute__((section(".noinit")));
volatile uint32_t g_wdt_magic __attribute__((section(".noinit")));
constexpr uint32_t kWdtMagic = 0x57D7D06EUL;
extern "C" void htetro_early_init() __attribute__((naked, used, section(".init3")));
extern "C" void htetro_early_init() {
  g_mcusr_at_boot = MCUSR;
  MCUSR = 0;
  if (g_wdt_magic == kWdtMagic) g_mcusr_at_boot |= static_cast<uint8_t>(1 << WDRF);
  g_wdt_magic = 0;
  // After a watchdog reset the watchdog stays on at 15 ms: switch it off
  // until the firmware arms it.
  __asm__ __volatile__(
      "wdr\n\t"
      "sts %[wdtcsr], %[change]\n\t"
      "sts %[wdtcsr], __zero_reg__\n\t"
      :
      : [wdtcsr] "n"(_SFR_MEM_ADDR(WDTCSR)), [change] "r"(static_cast<uint8_t>((1 << WDCE) | (1 << WDE))));
  __asm__ __volatile__(
      "ldi r30, lo8(_end)\n\t"
      "ldi r31, hi8(_end)\n\t"
      "ldi r24, 0xC5\n\t"
      "ldi r25, hi8(__stack)\n\t"
      "1: st Z+, r24\n\t"
      "cpi r30, lo8(__stack)\n\t"
      "cpc r31, r25\n\t"
      "brlo 1b\n\t"
      "breq 1b\n\t" ::
          : "r24", "r25", "r30", "r31", "memory");
}

ISR(WDT_vect) {
  g_wdt_magic = kWdtMagic;
}  // then the next time-out resets
ISR(TIMER3_OVF_vect) {
  GPIOR0 = htetro::fw::kIsrBegin;
  g_clock_high_us += 32768u;
  GPIOR0 = htetro::fw::kIsrEnd;
}
ISR(TIMER1_COMPA_vect) {
  GPIOR0 = htetro::fw::kIsrBegin;
  if (g_ticks_due != 0xFF) ++g_ticks_due;
  GPIOR0 = htetro::fw::kIsrEnd;
}

namespace htetro {
namespace fw {
namespace avr {

// --- SPI --------------------------------------------------------------------
void spi_init() {
  PM_CS_PORT |= static_cast<uint8_t>(0x0F << PM_CS_FIRST_BIT);
  PM_CS_DDR |= static_cast<uint8_t>(0x0F << PM_CS_FIRST_BIT);
  PM_SPI_PORT |= static_cast<uint8_t>(1 << PM_SPI_SS_BIT);  // SS high, output: stay master
  PM_SPI_DDR |= static_cast<uint8_t>((1 << PM_SPI_SS_BIT) | (1 << PM_SPI_SCK_BIT) | (1 << PM_SPI_MOSI_BIT));
  PM_SPI_DDR &= static_cast<uint8_t>(~(1 << PM_SPI_MISO_BIT));
  SPCR = static_cast<uint8_t>((1 << SPE) | (1 << MSTR) | (1 << SPR1));  // F_CPU/64 ...
  SPSR = static_cast<uint8_t>(1 << SPI2X);                              // ... x2 = 500 kHz
}

void Spi::begin(uint8_t cs, hal::SpiMode mode) {
  const uint8_t m = static_cast<uint8_t>(mode);
  SPCR = static_cast<uint8_t>((SPCR & ~((1 << CPOL) | (1 << CPHA))) | ((m & 2) ? (1 << CPOL) : 0) |
                              ((m & 1) ? (1 << CPHA) : 0));
  PM_CS_PORT &= static_cast<uint8_t>(~(1 << (PM_CS_FIRST_BIT + (cs & 3))));
}

uint8_t Spi::transfer(uint8_t out) {
  SPDR = out;
  for (uint16_t guard = 0; !(SPSR & (1 << SPIF)) && guard < 2000; ++guard) {
  }
  return SPDR;
}

void Spi::end(uint8_t cs) {
  PM_CS_PORT |= static_cast<uint8_t>(1 << (PM_CS_FIRST_BIT + (cs & 3)));
}

// --- clock ------------------------------------------------------------------
void Clock::init() {
  TCCR3A = 0;
  TCCR3B = static_cast<uint8_t>(1 << CS31);  // /8: 2 MHz, overflow every 32.768 ms
  TCNT3 = 0;
  TIMSK3 = static_cast<uint8_t>(1 << TOIE3);
}

uint32_t Clock::micros() const {
  const uint8_t sreg = SREG;
  cli();
  uint32_t high = g_clock_high_us;
  uint16_t t = TCNT3;
  if ((TIFR3 & (1 << TOV3)) && t < 0x8000u) high += 32768u;  // overflow pending
  SREG = sreg;
  return high + (t >> 1);
}

void Clock::delay_us(uint16_t us) {
  // _delay_loop_2: 4 cycles an iteration = 0.25 us at 16 MHz.
  if (us) _delay_loop_2(static_cast<uint16_t>(us * (F_CPU / 4000000UL)));
}

// --- control tick -------------------------------------------------------------
void TickTimer::init(uint16_t hz) {
  const uint32_t top = F_CPU / 64u / hz - 1u;
  period_us_ = (top + 1u) * 64u / (F_CPU / 1000000UL);
  TCCR1A = 0;
  TCCR1B = static_cast<uint8_t>((1 << WGM12) | (1 << CS11) | (1 << CS10));  // CTC, /64
  OCR1A = static_cast<uint16_t>(top);
  TCNT1 = 0;
  TIMSK1 = static_cast<uint8_t>(1 << OCIE1A);
}

uint8_t TickTimer::take_ticks() {
  const uint8_t sreg = SREG;
  cli();
  const uint8_t n = g_ticks_due;
  g_ticks_due = 0;
  SREG = sreg;
  return n;
}

// --- GPIO -------------------------------------------------------------------
void Magnets::init() {
  PM_MAGNET_PORT &= static_cast<uint8_t>(~PM_MAGNET_MASK);
  PM_MAGNET_DDR |= PM_MAGNET_MASK;
}

void Magnets::set_mask(uint8_t mask) {
  PM_MAGNET_PORT = static_cast<uint8_t>((PM_MAGNET_PORT & ~PM_MAGNET_MASK) | (mask & PM_MAGNET_MASK));
}

void Switches::init() {
  PM_SWITCH_DDR &= static_cast<uint8_t>(~PM_SWITCH_MASK);
  PM_SWITCH_PORT |= PM_SWITCH_MASK;  // pull-ups
}

uint8_t Switches::read_closed_mask() {
  return static_cast<uint8_t>(~PM_SWITCH_PIN & PM_SWITCH_MASK);
}

// --- EEPROM -----------------------------------------------------------------
static void eeprom_wait() {
  while (EECR & (1 << EEPE)) __asm__ __volatile__("wdr");
}

bool Eeprom::read(uint16_t addr, uint8_t* dst, uint16_t n) {
  if (static_cast<uint32_t>(addr) + n > E2END + 1u) return false;
  for (uint16_t i = 0; i < n; ++i) {
    eeprom_wait();
    EEAR = static_cast<uint16_t>(addr + i);
    EECR |= static_cast<uint8_t>(1 << EERE);
    dst[i] = EEDR;
  }
  return true;
}

bool Eeprom::write(uint16_t addr, const uint8_t* src, uint16_t n) {
  if (static_cast<uint32_t>(addr) + n > E2END + 1u) return false;
  for (uint16_t i = 0; i < n; ++i) {
    uint8_t current;
    read(static_cast<uint16_t>(addr + i), &current, 1);
    if (current == src[i]) continue;
    eeprom_wait();
    EEAR = static_cast<uint16_t>(addr + i);
    EEDR = src[i];
    const uint8_t sreg = SREG;
    cli();
    EECR |= static_cast<uint8_t>(1 << EEMPE);  // EEPE must follow within 4 cycles
    EECR |= static_cast<uint8_t>(1 << EEPE);
    SREG = sreg;
  }
  eeprom_wait();
  return true;
}

// --- system -----------------------------------------------------------------
void System::arm_watchdog() {
  __asm__ __volatile__(
      "in __tmp_reg__, __SREG__\n\t"
      "cli\n\t"
      "wdr\n\t"
      "sts %[wdtcsr], %[change]\n\t"
      "sts %[wdtcsr], %[value]\n\t"
      "out __SREG__, __tmp_reg__\n\t"
      :
      : [wdtcsr] "n"(_SFR_MEM_ADDR(WDTCSR)), [change] "r"(static_cast<uint8_t>((1 << WDCE) | (1 << WDE))),
        [value] "r"(static_cast<uint8_t>((1 << WDIE) | (1 << WDE) | (1 << WDP1) | (1 << WDP0)))
      : "r0");
}

void System::kick_watchdog() {
  __asm__ __volatile__("wdr");
  // WDIE cleared by hardware: WDT_vect ran, yet the loop is back in time and
  // the board was not reset. Forget the magic (a later external or DTR
  // reset must not read as a watchdog reset) and re-enable the interrupt
  // stage, outside the ISR as the datasheet asks. WDIE needs no timed write.
  if (!(WDTCSR & (1 << WDIE))) {
    const uint8_t sreg = SREG;
    cli();
    g_wdt_magic = 0;
    WDTCSR |= static_cast<uint8_t>(1 << WDIE);  // also clears WDIF (write one)
    SREG = sreg;
  }
}

bool System::reset_by_watchdog() const {
  return (g_mcusr_at_boot & (1 << WDRF)) != 0;
}

extern "C" uint8_t _end;
extern "C" uint8_t __stack;

uint16_t System::stack_unused_bytes() const {
  // Counts the painted (0xC5) bytes from the end of .bss upward; the count
  // stops at the first byte the stack has touched, and that is the result.
  if (scan_cursor_ == nullptr) scan_cursor_ = &_end;
  for (uint8_t k = 0; k < kStackScanChunk; ++k) {
    if (scan_cursor_ > &__stack || *scan_cursor_ != 0xC5) {
      scan_result_ = scan_run_;
      scan_cursor_ = &_end;
      scan_run_ = 0;
      break;
    }
    ++scan_cursor_;
    ++scan_run_;
  }
  return scan_result_;
}

}  // namespace avr
}  // namespace fw
}  // namespace htetro
