// CUI AMT20x (AMT203) absolute encoder, 12 bit, SPI mode 0
// (docs/hardware.md, "Steering encoders").
//
// read(): send rd_pos (0x10), ignore the byte clocked in with it (it
// predates the command), then NOPs (0x00) while the reply is not the
// echo 0x10 (0xA5 = busy), at most kMaxPolls NOPs, else Timeout; after the
// echo, two NOPs return MSB and LSB: position = (MSB & 0x0F) << 8 | LSB.
// set_zero(): send set_zero_point (0x70), NOPs until the reply is 0x80
// (bounded); it takes effect after a power cycle.
// kByteGapUs (20 us) separates bytes, as the datasheet asks.
// Chip select: held low for the whole command by default; set
// kToggleCsPerByte to raise it around every byte (the common Mega example).
#pragma once

#include "drivers/abs_encoder.hpp"
#include "hal/clock.hpp"
#include "hal/spi_bus.hpp"

namespace htetro {
namespace fw {

class Amt20x : public AbsoluteEncoder {
 public:
  static constexpr uint8_t kRdPos = 0x10;
  static constexpr uint8_t kSetZero = 0x70;
  static constexpr uint8_t kZeroDone = 0x80;
  static constexpr uint8_t kNop = 0x00;
  static constexpr uint8_t kBusy = 0xA5;
  static constexpr uint8_t kMaxPolls = 16;
  static constexpr uint16_t kByteGapUs = 20;
  static constexpr bool kToggleCsPerByte = false;

  Amt20x(hal::SpiBus& spi, hal::Clock& clock) : spi_(spi), clock_(clock) {}

  EncoderStatus read(uint8_t module, uint16_t* counts) override;
  uint16_t counts_per_turn() const override { return 4096; }
  EncoderStatus set_zero(uint8_t module);

 private:
  uint8_t xfer(uint8_t cs, uint8_t out);
  /// Sends cmd (its reply ignored) then NOPs until the reply equals want (bounded).
  bool command_until(uint8_t cs, uint8_t cmd, uint8_t want);

  hal::SpiBus& spi_;
  hal::Clock& clock_;
};

}  // namespace fw
}  // namespace htetro
