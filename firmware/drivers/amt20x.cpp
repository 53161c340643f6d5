#include "drivers/amt20x.hpp"

namespace htetro {
namespace fw {

uint8_t Amt20x::xfer(uint8_t cs, uint8_t out) {
  if (kToggleCsPerByte) spi_.begin(cs, hal::SpiMode::Mode0);
  const uint8_t in = spi_.transfer(out);
  if (kToggleCsPerByte) spi_.end(cs);
  clock_.delay_us(kByteGapUs);
  return in;
}

bool Amt20x::command_until(uint8_t cs, uint8_t cmd, uint8_t want) {
  // The byte clocked in while cmd goes out was loaded before the encoder saw
  // cmd: it can never be the reply (a stale 0x10 there is not an echo).
  (void)xfer(cs, cmd);
  for (uint8_t polls = 0; polls < kMaxPolls; ++polls) {
    if (xfer(cs, kNop) == want) return true;
  }
  return false;
}

EncoderStatus Amt20x::read(uint8_t module, uint16_t* counts) {
  if (module >= 4) return EncoderStatus::BadModule;
  if (!kToggleCsPerByte) spi_.begin(module, hal::SpiMode::Mode0);
  Amt20xRead seq;
  uint8_t out = seq.start();
  Amt20xRead::Step step = Amt20xRead::Step::Send;
  while (step == Amt20xRead::Step::Send) step = seq.on_byte(xfer(module, out), &out);
  const EncoderStatus st = step == Amt20xRead::Step::Done ? EncoderStatus::Ok : EncoderStatus::Timeout;
  if (st == EncoderStatus::Ok) *counts = seq.counts();
  if (!kToggleCsPerByte) spi_.end(module);
  return st;
}

EncoderStatus Amt20x::set_zero(uint8_t module) {
  if (module >= 4) return EncoderStatus::BadModule;
  if (!kToggleCsPerByte) spi_.begin(module, hal::SpiMode::Mode0);
  const bool ok = command_until(module, kSetZero, kZeroDone);
  if (!kToggleCsPerByte) spi_.end(module);
  return ok ? EncoderStatus::Ok : EncoderStatus::Timeout;
}

}  // namespace fw
}  // namespace htetro
