// Message -> wire bytes in one call: encodes the message into a stack
// payload buffer, then frames it (COBS + CRC + delimiter) into out.
#pragma once

#include <stdint.h>
#include <string.h>

#include "htetro/link/commands.hpp"
#include "htetro/link/frame_encoder.hpp"
#include "htetro/link/frame_limits.hpp"
#include "htetro/link/replies.hpp"
#include "htetro/link/telemetry.hpp"

namespace htetro {
namespace link {

/// Wire bytes of message m written to out, or 0 when cap is too small.
/// cap >= kMaxWireFrame always suffices. M is any struct with an encode().
template <typename M>
size_t encode_message_frame(const M& m, uint8_t* out, size_t cap) {
  uint8_t payload[kMaxPayload];
  const size_t n = encode(m, payload, sizeof payload);
  return n == 0 ? 0 : encode_frame(payload, n, out, cap);
}

}  // namespace link
}  // namespace htetro
