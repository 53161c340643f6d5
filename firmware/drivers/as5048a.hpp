// AMS AS5048A absolute encoder, 14 bit, SPI mode 1, 16-bit frames sent MSB
// first, chip select raised between frames (docs/hardware.md, "Steering encoders").
//
// Frame: bit 15 even parity, bit 14 read (command) / EF (reply), bits 13..0
// address or data. The reply to a command arrives in the next frame, so
// read() sends three frames: ANGLE (reply ignored), DIAAGC (reply = angle),
// NOP (reply = diagnostics). Checked on every read, in this order: parity of
// both replies, EF in either (then CLEAR_ERROR and a NOP read and clear
// register 0x0001), OCF = 1, COF = 0, COMP_LOW = COMP_HIGH = 0.
#pragma once

#include "drivers/abs_encoder.hpp"
#include "hal/spi_bus.hpp"

namespace htetro {
namespace fw {

class As5048a : public AbsoluteEncoder {
 public:
  static constexpr uint16_t kCmdAngle = 0xFFFF;
  static constexpr uint16_t kCmdDiag = 0x7FFD;
  static constexpr uint16_t kCmdClearError = 0x4001;
  static constexpr uint16_t kCmdNop = 0xC000;
  static constexpr uint16_t kEf = 0x4000;
  static constexpr uint16_t kOcf = 1u << 8;
  static constexpr uint16_t kCof = 1u << 9;
  static constexpr uint16_t kCompLow = 1u << 10;
  static constexpr uint16_t kCompHigh = 1u << 11;

  explicit As5048a(hal::SpiBus& spi) : spi_(spi) {}

  EncoderStatus read(uint8_t module, uint16_t* counts) override;
  uint16_t counts_per_turn() const override { return 16384; }
  /// Error register bits read by the last ErrorFlag recovery.
  uint16_t last_error_register() const { return last_error_; }

  /// True when the 16-bit word has even parity (bit 15 included).
  static bool parity_even(uint16_t w);

 private:
  uint16_t frame(uint8_t cs, uint16_t out);

  hal::SpiBus& spi_;
  uint16_t last_error_ = 0;
};

}  // namespace fw
}  // namespace htetro
