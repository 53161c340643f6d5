// The one pin map of the Arduino Mega 2560 board (grbl cpu_map style).
// Include it from board .cpp files only; it refuses a second inclusion so
// no header can leak pins into the portable code.
//
// | function                | Mega pins          | AVR        |
// |-------------------------|--------------------|------------|
// | host link (USB)         | 0 RX0, 1 TX0       | USART0     |
// | RoboClaw line 0 (M1-2)  | 19 RX1, 18 TX1     | USART1     |
// | RoboClaw line 1 (M3-4)  | 17 RX2, 16 TX2     | USART2     |
// | SPI SCK/MOSI/MISO/SS    | 52 / 51 / 50 / 53  | PB1/PB2/PB3/PB0 |
// | encoder CS module 1..4  | 49, 48, 47, 46     | PL0..PL3   |
// | magnets 0..6            | 22..28             | PA0..PA6   |
// | limit switches 0..6     | 37..31 (to GND, pull-up) | PC0..PC6 |
// | control tick            | -                  | Timer1 CTC |
// | microsecond clock       | -                  | Timer3 free-running, /8 |
// | encoder sample start    | -                  | Timer1 compare B (4 ms before the tick) |
// | encoder byte gap        | -                  | Timer2 one-shot CTC, /8 |
#ifdef HTETRO_FW_PIN_MAP_INCLUDED
#error "avr/pin_map.hpp included twice"
#endif
#define HTETRO_FW_PIN_MAP_INCLUDED

#include <avr/io.h>

// SPI
#define PM_SPI_DDR DDRB
#define PM_SPI_PORT PORTB
#define PM_SPI_SS_BIT PB0
#define PM_SPI_SCK_BIT PB1
#define PM_SPI_MOSI_BIT PB2
#define PM_SPI_MISO_BIT PB3

// Encoder chip selects: bit (PM_CS_FIRST_BIT + module) of PORTL.
#define PM_CS_DDR DDRL
#define PM_CS_PORT PORTL
#define PM_CS_FIRST_BIT 0

// Magnets: bits 0..6 of PORTA, high = energised (through a driver stage).
#define PM_MAGNET_DDR DDRA
#define PM_MAGNET_PORT PORTA
#define PM_MAGNET_MASK 0x7F

// Limit switches: bits 0..6 of PINC, closed switch pulls to ground.
#define PM_SWITCH_DDR DDRC
#define PM_SWITCH_PORT PORTC
#define PM_SWITCH_PIN PINC
#define PM_SWITCH_MASK 0x7F

// Baud rates [bit/s]
#ifndef HTETRO_FW_HOST_BAUD
#define HTETRO_FW_HOST_BAUD 115200UL
#endif
#ifndef HTETRO_FW_ROBOCLAW_BAUD
#define HTETRO_FW_ROBOCLAW_BAUD 115200UL
#endif
