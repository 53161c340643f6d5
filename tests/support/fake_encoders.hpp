// A fake steering encoder for application tests (the byte-level drivers are
// tested against fake::Spi): counts and a status per module, settable.
#pragma once

#include "drivers/abs_encoder.hpp"

namespace htetro {
namespace fw {
namespace fake {

class Encoder : public AbsoluteEncoder {
 public:
  EncoderStatus read(uint8_t module, uint16_t* counts) override;
  uint16_t counts_per_turn() const override { return cpt; }
  uint16_t counts[4] = {0, 0, 0, 0};
  EncoderStatus status[4] = {EncoderStatus::Ok, EncoderStatus::Ok, EncoderStatus::Ok, EncoderStatus::Ok};
  uint16_t cpt = 4096;
  uint32_t reads = 0;
};

}  // namespace fake
}  // namespace fw
}  // namespace htetro
