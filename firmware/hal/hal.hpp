// The HAL in one object: pointers to the statically allocated drivers of one
// board (AVR: avr/avr_board.cpp; the simulator: host/sim SitlBoard; tests: tests/support). Wired at
// start-up; the application reaches hardware only through these.
#pragma once

#include "hal/byte_stream.hpp"
#include "hal/clock.hpp"
#include "hal/digital_io.hpp"
#include "hal/spi_bus.hpp"
#include "hal/storage.hpp"
#include "hal/system.hpp"

namespace htetro {
namespace fw {
namespace hal {

constexpr uint8_t kMotorLineCount = 2;

struct Hal {
  ByteStream* motor_line[kMotorLineCount];  ///< RoboClaw lines (AVR: Serial1, Serial2)
  ByteStream* host;                         ///< host link (AVR: Serial/USB, 115200)
  SpiBus* spi;                              ///< steering encoders
  MagnetBank* magnets;
  SwitchBank* switches;
  Clock* clock;
  TickSource* ticks;
  Storage* storage;
  System* system;
};

}  // namespace hal
}  // namespace fw
}  // namespace htetro
