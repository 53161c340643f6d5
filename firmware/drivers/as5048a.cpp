#include "drivers/as5048a.hpp"

namespace htetro {
namespace fw {

bool As5048a::parity_even(uint16_t w) {
  uint8_t ones = 0;
  for (uint8_t i = 0; i < 16; ++i) ones = static_cast<uint8_t>(ones + ((static_cast<unsigned>(w) >> i) & 1u));
  return (ones & 1u) == 0;
}

uint16_t As5048a::frame(uint8_t cs, uint16_t out) {
  spi_.begin(cs, hal::SpiMode::Mode1);
  const uint8_t hi = spi_.transfer(static_cast<uint8_t>(out >> 8));
  const uint8_t lo = spi_.transfer(static_cast<uint8_t>(out));
  spi_.end(cs);
  return static_cast<uint16_t>((hi << 8) | lo);
}

EncoderStatus As5048a::read(uint8_t module, uint16_t* counts) {
  if (module >= 4) return EncoderStatus::BadModule;
  frame(module, kCmdAngle);
  const uint16_t angle = frame(module, kCmdDiag);
  const uint16_t diag = frame(module, kCmdNop);
  if (!parity_even(angle) || !parity_even(diag)) return EncoderStatus::Parity;
  if ((angle & kEf) || (diag & kEf)) {
    frame(module, kCmdClearError);
    last_error_ = static_cast<uint16_t>(frame(module, kCmdNop) & 0x3FFF);
    return EncoderStatus::ErrorFlag;
  }
  if (!(diag & kOcf)) return EncoderStatus::NotReady;
  if (diag & kCof) return EncoderStatus::Overflow;
  if (diag & (kCompLow | kCompHigh)) return EncoderStatus::MagnetField;
  *counts = static_cast<uint16_t>(angle & 0x3FFF);
  return EncoderStatus::Ok;
}

}  // namespace fw
}  // namespace htetro
