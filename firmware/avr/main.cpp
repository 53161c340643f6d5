// AVR entry point: statically allocated board drivers wired into the HAL,
// the firmware application, and the main loop.
#include <avr/interrupt.h>
#include <avr/io.h>

#include "app/firmware.hpp"
#include "app/link_server.hpp"
#include "avr/avr_board.hpp"
#include "avr/avr_uart.hpp"
#include "avr/pin_map.hpp"
#include "hal/probe.hpp"
#if defined(HTETRO_FW_ENCODER_AS5048A)
#include "drivers/as5048a.hpp"
#else
#include "avr/encoder_sampler.hpp"
#endif

using namespace htetro::fw;

namespace {

// host (USB): its interrupt sends the LinkServer's transmit ring
avr::HostUart serial0({&UCSR0A, &UCSR0B, &UCSR0C, &UBRR0L, &UBRR0H, &UDR0});
avr::Uart serial1({&UCSR1A, &UCSR1B, &UCSR1C, &UBRR1L, &UBRR1H, &UDR1});  // RoboClaw line 0
avr::Uart serial2({&UCSR2A, &UCSR2B, &UCSR2C, &UBRR2L, &UBRR2H, &UDR2});  // RoboClaw line 1
#if defined(HTETRO_FW_ENCODER_AS5048A)
avr::Spi spi;
#endif
avr::Clock clock;
avr::TickTimer ticks;
avr::Magnets magnets;
avr::Switches switches;
avr::Eeprom eeprom;
avr::System sys;
#if defined(HTETRO_FW_ENCODER_AS5048A)
As5048a encoder(spi);
#else
avr::Amt20xSampler& encoder = avr::g_encoder_sampler;  // interrupt-driven, sampled before each tick
#endif

#if defined(HTETRO_FW_ENCODER_AS5048A)
hal::SpiBus* const spi_bus = &spi;
#else
hal::SpiBus* const spi_bus = nullptr;                  // the sampler owns the SPI (no blocking transfers)
#endif
const hal::Hal board = {
    {&serial1, &serial2}, &serial0, spi_bus, &magnets, &switches, &clock, &ticks, &eeprom, &sys};
Firmware app(board, encoder);
LinkServer host_link(app, serial0);

}  // namespace

// GPIOR0 kIsrBegin/kIsrEnd (one `out` each) let the simavr bench count the
// cycles of the handlers' bodies per tick.
#define HTETRO_UART_ISR(vect, call) \
  ISR(vect) {                       \
    GPIOR0 = kIsrBegin;             \
    call;                           \
    GPIOR0 = kIsrEnd;               \
  }
HTETRO_UART_ISR(USART0_RX_vect, serial0.on_host_rx_complete())
HTETRO_UART_ISR(USART0_UDRE_vect, serial0.on_ring_data_register_empty())  // the LinkServer's ring
HTETRO_UART_ISR(USART1_RX_vect, serial1.on_rx_complete())
HTETRO_UART_ISR(USART1_UDRE_vect, serial1.on_data_register_empty())
HTETRO_UART_ISR(USART2_RX_vect, serial2.on_rx_complete())
HTETRO_UART_ISR(USART2_UDRE_vect, serial2.on_data_register_empty())
#undef HTETRO_UART_ISR

extern "C" void __cxa_pure_virtual() {
  for (;;) {
  }  // the hardware watchdog resets the board
}

int main() {
  magnets.init();
  switches.init();
  avr::spi_init();
  clock.init();
  serial0.begin(HTETRO_FW_HOST_BAUD);
  serial1.begin(HTETRO_FW_ROBOCLAW_BAUD);
  serial2.begin(HTETRO_FW_ROBOCLAW_BAUD);
  ticks.init(HTETRO_FW_CONTROL_HZ);
#if !defined(HTETRO_FW_ENCODER_AS5048A)
  encoder.init();
#endif
  sei();
  app.begin();
  for (;;) {
    app.poll();
    GPIOR0 = 0x21;  // probe: LinkServer::poll begins (simavr harness, docs/avr_sim.md)
    // The idle pass is a few inline loads and compares; poll() runs when a
    // frame came in or a tick passed (the ring drains by interrupt).
    host_link.poll_when_needed(serial0.rx_frame_waiting(), app.tick_count());
    GPIOR0 = 0x22;  // probe: LinkServer::poll ends
  }
}
