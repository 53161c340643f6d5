// Sizes of a link frame. A frame on the wire is
//
//   COBS( payload || crc16_le(payload) ) 0x00
//
// payload = message type byte + message body (messages.hpp). The CRC is
// CRC-16/CCITT-FALSE over the payload, sent low byte first (crc16.hpp).
#pragma once

#include <stdint.h>
#include <string.h>  // size_t

namespace htetro {
namespace link {

constexpr uint8_t kDelimiter = 0x00;
constexpr size_t kCrcSize = 2;
/// Largest payload (type byte + body) either end sends or accepts [bytes].
constexpr size_t kMaxPayload = 96;
/// Largest decoded frame: payload + CRC [bytes]. The decoder's buffer size.
constexpr size_t kMaxRawFrame = kMaxPayload + kCrcSize;

/// Worst-case COBS output for n input bytes: one code byte per 254 bytes,
/// plus the leading one.
constexpr size_t cobs_max_encoded(size_t n) {
  return n + n / 254u + 1u;
}
/// Worst-case bytes on the wire for a payload of n bytes, delimiter included.
constexpr size_t max_wire_size(size_t payload) {
  return cobs_max_encoded(payload + kCrcSize) + 1u;
}
/// A buffer of this size holds any frame the link sends.
constexpr size_t kMaxWireFrame = max_wire_size(kMaxPayload);

}  // namespace link
}  // namespace htetro
