#include "fake_encoders.hpp"

namespace htetro {
namespace fw {
namespace fake {

EncoderStatus Encoder::read(uint8_t module, uint16_t* c) {
  ++reads;
  if (module >= 4) return EncoderStatus::BadModule;
  if (status[module] != EncoderStatus::Ok) return status[module];
  *c = counts[module];
  return EncoderStatus::Ok;
}

}  // namespace fake
}  // namespace fw
}  // namespace htetro
