// Frame encoder: payload -> COBS(payload || CRC-16 little-endian) 0x00, into a
// caller buffer. Streams the CRC through the COBS stage, so no temporary copy.
#pragma once

#include <stdint.h>
#include <string.h>

#include "htetro/link/crc16.hpp"
#include "htetro/link/frame_limits.hpp"

namespace htetro {
namespace link {

/// COBS encoder writing into a bounded buffer. Feed bytes, then finish().
/// Any write past the capacity makes ok() false; nothing is written out of bounds.
class CobsWriter {
 public:
  CobsWriter(uint8_t* out, size_t cap)
      : out_(out), cap_(cap), pos_(1), code_pos_(0), code_(1), ok_(cap > 0) {}

  void put(uint8_t b) {
    if (b == 0) {
      close_block();
      return;
    }
    write(b);
    if (++code_ == 0xFF) close_block();
  }

  /// Closes the last block; returns the encoded length (0 if the buffer was too small).
  size_t finish() {
    if (ok_) out_[code_pos_] = code_;
    return ok_ ? pos_ : 0;
  }

  bool ok() const { return ok_; }

 private:
  void write(uint8_t b) {
    if (pos_ < cap_) {
      out_[pos_] = b;
    } else {
      ok_ = false;
    }
    ++pos_;
  }
  void close_block() {
    if (ok_) out_[code_pos_] = code_;
    code_pos_ = pos_;
    write(0);  // placeholder for the next code byte
    code_ = 1;
  }

  uint8_t* out_;
  size_t cap_;
  size_t pos_;
  size_t code_pos_;
  uint8_t code_;
  bool ok_;
};

/// Encodes one frame: COBS(payload || crc_lo crc_hi) followed by the 0x00
/// delimiter. Returns the bytes written, or 0 when n is 0, n > kMaxPayload or
/// cap is too small (max_wire_size(n) always suffices).
inline size_t encode_frame(const uint8_t* payload, size_t n, uint8_t* out, size_t cap) {
  if (n == 0 || n > kMaxPayload || cap < 2) return 0;
  CobsWriter w(out, cap - 1);  // keep one byte for the delimiter
  const uint16_t crc = crc16(payload, n);
  for (size_t i = 0; i < n; ++i) w.put(payload[i]);
  w.put(static_cast<uint8_t>(crc & 0xFFu));
  w.put(static_cast<uint8_t>(crc >> 8));
  const size_t len = w.finish();
  if (len == 0) return 0;
  out[len] = kDelimiter;
  return len + 1;
}

}  // namespace link
}  // namespace htetro
