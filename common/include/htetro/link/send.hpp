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

/// The frame of payload (type, bytes[0 .. n-1]) encoded into a 256-byte
/// ring from index head on, streamed from the caller's bytes with no payload
/// copy (encode_frame_ring's contract: 1 + n <= kMaxPayload, the caller
/// checks the ring has max_wire_size(1 + n) bytes free). Returns the bytes
/// written.
inline size_t encode_typed_frame_ring(uint8_t type, const uint8_t* bytes, size_t n, uint8_t* ring,
                                      uint8_t head) {
  RingFrameWriter w(ring, head);
  w.put(type);
  for (size_t i = 0; i < n; ++i) w.put(bytes[i]);
  return static_cast<uint8_t>(w.finish() - head);
}

/// One Telemetry frame encoded into a 256-byte ring from index head on (the
/// caller checks the ring has max_wire_size(kTelemetrySize) bytes free);
/// returns the bytes written. Where the struct's bytes are the wire's
/// (kTelemetryStructIsWire: the AVR) they stream into the CRC and COBS as
/// they are; elsewhere the payload is encoded first. The bytes are the same.
inline size_t encode_telemetry_frame_ring(const Telemetry& m, uint8_t* ring, uint8_t head) {
  if (kTelemetryStructIsWire) {
    return encode_typed_frame_ring(static_cast<uint8_t>(MsgType::Telemetry),
                                   reinterpret_cast<const uint8_t*>(&m), kTelemetrySize - 1, ring, head);
  }
  uint8_t payload[kTelemetrySize];
  return encode_frame_ring(payload, encode(m, payload, sizeof payload), ring, head);
}

}  // namespace link
}  // namespace htetro
