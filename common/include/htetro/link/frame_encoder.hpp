// Frame encoder: payload -> COBS(payload || CRC-16 little-endian) 0x00, into a
// caller buffer or straight into a 256-byte transmit ring (the firmware's:
// no staging copy). Streams the CRC through the COBS stage in one pass, so no
// temporary copy; no bounds check a byte (the buffer's size is checked once).
#pragma once

#include <stdint.h>
#include <string.h>

#include "htetro/link/crc16.hpp"
#include "htetro/link/frame_limits.hpp"

namespace htetro {
namespace link {

/// COBS into a buffer known to hold the worst case, cobs_max_encoded(n)
/// bytes for n bytes put (the caller checks; no bounds checks a byte).
class CobsWriter {
 public:
  explicit CobsWriter(uint8_t* out) : code_at_(out), w_(out + 1) {}
  // Always inlined: a call a byte would cost more than the byte's work (-Os on the AVR).
  __attribute__((always_inline)) inline void put(uint8_t b) {
    if (b != 0) {
      *w_++ = b;
      if (++code_ != 0xFF) return;
    }
    *code_at_ = code_;  // a zero byte, or a full block of 254
    code_at_ = w_++;
    code_ = 1;
  }
  /// Closes the last block; the end of the encoded bytes.
  uint8_t* finish() {
    *code_at_ = code_;
    return w_;
  }

 private:
  uint8_t* code_at_;
  uint8_t* w_;
  uint8_t code_ = 1;
};

/// COBS into a 256-byte ring from index head on: the same bytes CobsWriter
/// writes, at ring[head], ring[head + 1], ... with the index wrapping from
/// 255 to 0 (uint8_t arithmetic). The caller checks the free space first.
class RingCobsWriter {
 public:
  RingCobsWriter(uint8_t* ring, uint8_t head)
      : ring_(ring), code_at_(head), w_(static_cast<uint8_t>(head + 1)) {}
  __attribute__((always_inline)) inline void put(uint8_t b) {
    if (b != 0) {
      ring_[w_++] = b;
      if (++code_ != 0xFF) return;
    }
    ring_[code_at_] = code_;
    code_at_ = w_++;
    code_ = 1;
  }
  /// Closes the last block; the index after the encoded bytes. Inline like
  /// put(): an out-of-line call would keep the writer in memory, not registers.
  __attribute__((always_inline)) inline uint8_t finish() {
    ring_[code_at_] = code_;
    return w_;
  }

 private:
  uint8_t* ring_;
  uint8_t code_at_;
  uint8_t w_;
  uint8_t code_ = 1;
};

/// One frame streamed into a 256-byte ring a payload byte at a time: CRC and
/// COBS in one pass, then finish() appends the CRC (low byte first) and the
/// delimiter. The bytes equal encode_frame's for the same payload. The caller
/// puts 1 .. kMaxPayload bytes and checks the ring holds max_wire_size(n)
/// free bytes from head (no check a byte).
class RingFrameWriter {
 public:
  RingFrameWriter(uint8_t* ring, uint8_t head) : ring_(ring), cobs_(ring, head) {}
  __attribute__((always_inline)) inline void put(uint8_t b) {
    crc_ = crc16_update(crc_, b);
    cobs_.put(b);
  }
  /// The index after the frame's delimiter (the ring's new head).
  __attribute__((always_inline)) inline uint8_t finish() {
    cobs_.put(static_cast<uint8_t>(crc_ & 0xFFu));
    cobs_.put(static_cast<uint8_t>(crc_ >> 8));
    const uint8_t end = cobs_.finish();
    ring_[end] = kDelimiter;
    return static_cast<uint8_t>(end + 1);
  }

 private:
  uint8_t* ring_;
  RingCobsWriter cobs_;
  uint16_t crc_ = kCrcInit;
};

static_assert(kMaxPayload + kCrcSize < 254, "a frame is one COBS block: its size is max_wire_size(n)");
static_assert(kMaxWireFrame < 256, "a frame fits a 256-byte ring with room to spare");

/// Encodes one frame: COBS(payload || crc_lo crc_hi) followed by the 0x00
/// delimiter, the CRC and the COBS stage in one pass. Returns the bytes
/// written, or 0 (nothing written) when n is 0, n > kMaxPayload or cap <
/// max_wire_size(n): payloads are at most kMaxPayload (< 252) bytes, so every
/// frame takes exactly max_wire_size(n) bytes and no smaller buffer holds one.
inline size_t encode_frame(const uint8_t* payload, size_t n, uint8_t* out, size_t cap) {
  if (n == 0 || n > kMaxPayload || cap < max_wire_size(n)) return 0;
  CobsWriter w(out);
  uint16_t crc = kCrcInit;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t b = payload[i];
    crc = crc16_update(crc, b);
    w.put(b);
  }
  w.put(static_cast<uint8_t>(crc & 0xFFu));
  w.put(static_cast<uint8_t>(crc >> 8));
  uint8_t* end = w.finish();
  *end = kDelimiter;
  return static_cast<size_t>(end - out) + 1;
}

/// encode_frame into a 256-byte ring from index head on (wrapping at 256):
/// the same bytes, max_wire_size(n) of them, at ring[head], ring[head + 1],
/// ... Returns the bytes written, 0 (nothing written) when n is 0 or
/// n > kMaxPayload. The caller checks the ring has max_wire_size(n) bytes
/// free from head.
inline size_t encode_frame_ring(const uint8_t* payload, size_t n, uint8_t* ring, uint8_t head) {
  if (n == 0 || n > kMaxPayload) return 0;
  RingFrameWriter w(ring, head);
  for (size_t i = 0; i < n; ++i) w.put(payload[i]);
  const uint8_t end = w.finish();
  return static_cast<uint8_t>(end - head);  // a frame is at most kMaxWireFrame (< 256) bytes
}

}  // namespace link
}  // namespace htetro
