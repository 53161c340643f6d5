// HAL: a non-blocking, buffered byte stream (a UART). Used for the RoboClaw
// lines (Serial1/Serial2) and the host link (Serial over USB).
//
// Contract: no call blocks. write() queues as many bytes as fit in the
// transmit buffer and returns how many it took; read() returns the next
// received byte or -1. Implementations buffer in statically allocated rings
// (AVR: filled and drained by the USART interrupts).
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {
namespace hal {

class ByteStream {
 public:
  /// Queues up to n bytes for transmission; returns the number queued.
  virtual uint8_t write(const uint8_t* data, uint8_t n) = 0;
  /// Free space in the transmit buffer [bytes].
  virtual uint8_t tx_free() const = 0;
  /// Number of received bytes waiting.
  virtual uint8_t available() const = 0;
  /// Next received byte (0..255), or -1 when none is waiting.
  virtual int16_t read() = 0;

 protected:
  ~ByteStream() = default;
};

}  // namespace hal
}  // namespace fw
}  // namespace htetro
