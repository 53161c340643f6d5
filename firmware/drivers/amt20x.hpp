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
//
// The rd_pos exchange is one byte machine, Amt20xRead, shared by the
// blocking read() (tests, the SITL board) and the AVR's interrupt-driven
// sampler (avr/encoder_sampler.hpp), which clocks the same bytes from the
// SPI interrupt with the 20 us gaps timed by Timer3.
#pragma once

#include "drivers/abs_encoder.hpp"
#include "hal/clock.hpp"
#include "hal/spi_bus.hpp"

namespace htetro {
namespace fw {

/// One rd_pos exchange, byte by byte: start() gives the first byte to send;
/// every byte clocked in goes to on_byte(), which says what to send next or
/// that the exchange ended (counts() valid after Done). No I/O of its own.
class Amt20xRead {
 public:
  enum class Step : uint8_t { Send = 0, Done = 1, Timeout = 2 };
  inline uint8_t start();
  /// in: the byte clocked in with the last byte sent; *next: the byte to send on Send.
  /// Inline: the AVR sampler runs it in the SPI interrupt.
  inline Step on_byte(uint8_t in, uint8_t* next);
  uint16_t counts() const { return counts_; }

 private:
  uint8_t stage_ = 0;  ///< 0 command sent, 1 polling for the echo, 2 MSB due, 3 LSB due
  uint8_t polls_ = 0;
  uint8_t msb_ = 0;
  uint16_t counts_ = 0;
};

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

uint8_t Amt20xRead::start() {
  stage_ = 0;
  polls_ = 0;
  return Amt20x::kRdPos;
}

Amt20xRead::Step Amt20xRead::on_byte(uint8_t in, uint8_t* next) {
  *next = Amt20x::kNop;
  switch (stage_) {
    case 0:  // the byte clocked in with rd_pos predates it: never the echo
      stage_ = 1;
      return Step::Send;
    case 1:
      if (in == Amt20x::kRdPos) {
        stage_ = 2;
        return Step::Send;
      }
      return ++polls_ >= Amt20x::kMaxPolls ? Step::Timeout : Step::Send;
    case 2:
      msb_ = in;
      stage_ = 3;
      return Step::Send;
    default:
      counts_ = static_cast<uint16_t>(((msb_ & 0x0F) << 8) | in);
      return Step::Done;
  }
}

}  // namespace fw
}  // namespace htetro
