// Incremental frame decoder: fed one received byte at a time, it undoes COBS
// on the fly into a bounded buffer and checks the CRC at each 0x00 delimiter.
//
// Robustness contract:
//  - a 0x00 always ends the current frame, so after any noise the decoder is
//    back in sync at the next delimiter; the garbage before it is one bad frame;
//  - a frame longer than kMaxRawFrame decoded bytes is dropped whole and
//    counted (overlong); the buffer is never written past its end;
//  - a frame cut inside a COBS block, or shorter than type + CRC, is a bad frame;
//  - a CRC mismatch is counted (bad_crc) and produces nothing: the sender of a
//    corrupted frame is unknown, so it is not NACKed;
//  - an empty frame (two delimiters in a row) is idle fill, not an error.
// Counters wrap at 2^16; readers take differences.
#pragma once

#include <stdint.h>
#include <string.h>

#include "htetro/link/crc16.hpp"
#include "htetro/link/frame_limits.hpp"

namespace htetro {
namespace link {

enum class FrameStatus : uint8_t {
  Pending = 0,   ///< byte consumed, no frame finished
  Frame = 1,     ///< a frame with a good CRC is ready: payload(), payload_size()
  Idle = 2,      ///< empty frame (delimiter after delimiter): ignored
  BadFrame = 3,  ///< truncated COBS block or shorter than type + CRC
  BadCrc = 4,    ///< CRC mismatch
  Overlong = 5,  ///< more than kMaxRawFrame decoded bytes: dropped
};

struct FrameCounters {
  uint16_t frames_ok = 0;
  uint16_t bad_frame = 0;  ///< truncated or too short
  uint16_t bad_crc = 0;
  uint16_t overlong = 0;
};

class FrameDecoder {
 public:
  /// Feeds one received byte. On FrameStatus::Frame the payload stays valid
  /// until the next call to feed().
  FrameStatus feed(uint8_t b) {
    if (b == kDelimiter) {
      const FrameStatus s = finish();
      restart();
      return s;
    }
    started_ = true;
    if (overflow_) return FrameStatus::Pending;
    if (block_left_ == 0) {  // b is a COBS code byte
      if (zero_pending_) push(0);
      zero_pending_ = (b != 0xFF);
      block_left_ = static_cast<uint8_t>(b - 1);
    } else {
      push(b);
      --block_left_;
    }
    return FrameStatus::Pending;
  }

  /// Type byte + body of the last good frame.
  const uint8_t* payload() const { return buf_; }
  size_t payload_size() const { return frame_size_; }
  const FrameCounters& counters() const { return counters_; }
  /// Drops any partial frame (e.g. after reopening the port). Counters are kept.
  void restart() {
    len_ = 0;
    block_left_ = 0;
    zero_pending_ = false;
    overflow_ = false;
    started_ = false;
  }

 private:
  void push(uint8_t b) {
    if (len_ < kMaxRawFrame) {
      buf_[len_++] = b;
    } else {
      overflow_ = true;
    }
  }

  FrameStatus finish() {
    frame_size_ = 0;
    if (!started_) return FrameStatus::Idle;
    if (overflow_) {
      ++counters_.overlong;
      return FrameStatus::Overlong;
    }
    if (block_left_ != 0 || len_ < 1 + kCrcSize) {
      ++counters_.bad_frame;
      return FrameStatus::BadFrame;
    }
    const size_t n = len_ - kCrcSize;
    const uint16_t rx = static_cast<uint16_t>(buf_[n] | (static_cast<uint16_t>(buf_[n + 1]) << 8));
    if (crc16(buf_, n) != rx) {
      ++counters_.bad_crc;
      return FrameStatus::BadCrc;
    }
    ++counters_.frames_ok;
    frame_size_ = n;
    return FrameStatus::Frame;
  }

  uint8_t buf_[kMaxRawFrame] = {};
  size_t len_ = 0;
  size_t frame_size_ = 0;
  uint8_t block_left_ = 0;
  bool zero_pending_ = false;
  bool overflow_ = false;
  bool started_ = false;
  FrameCounters counters_;
};

}  // namespace link
}  // namespace htetro
