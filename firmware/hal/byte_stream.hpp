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

/// A 256-byte transmit ring, uint8_t indices wrapping at 256 (255 bytes
/// usable: head == tail is empty). The producer writes buf[head..] and then
/// publishes by storing head; the consumer sends buf[tail] and then stores
/// tail. volatile: the consumer may be an interrupt (attach_tx_ring).
struct TxRing {
  uint8_t buf[256];
  volatile uint8_t head = 0;  ///< next byte written (producer)
  volatile uint8_t tail = 0;  ///< next byte sent (consumer)
};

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
  /// Optional zero-copy transmit: true when the stream sends ring's bytes
  /// itself from now on (AVR host UART: its interrupt advances ring->tail),
  /// so the caller only publishes bytes and calls tx_ring_written(); false
  /// (the default): not supported, the caller drains the ring by write().
  virtual bool attach_tx_ring(TxRing* ring) {
    (void)ring;
    return false;
  }
  /// Bytes were published to the attached ring (starts the transmitter).
  virtual void tx_ring_written() {}

 protected:
  ~ByteStream() = default;
};

}  // namespace hal
}  // namespace fw
}  // namespace htetro
