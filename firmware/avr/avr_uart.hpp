// Register-level USART driver for the ATmega2560 (interrupt-driven rings,
// 64 bytes each way, 8N1, U2X). One object per USART, given its registers.
#pragma once

#include <avr/io.h>
#include <stdint.h>

#include "hal/byte_stream.hpp"

namespace htetro {
namespace fw {
namespace avr {

struct UartRegs {
  volatile uint8_t* ucsra;
  volatile uint8_t* ucsrb;
  volatile uint8_t* ucsrc;
  volatile uint8_t* ubrrl;
  volatile uint8_t* ubrrh;
  volatile uint8_t* udr;
};

class Uart : public hal::ByteStream {
 public:
  static constexpr uint8_t kRing = 64;  // power of two

  explicit Uart(const UartRegs& r) : r_(r) {}
  void begin(uint32_t baud);

  uint8_t write(const uint8_t* data, uint8_t n) override;
  uint8_t tx_free() const override;
  uint8_t available() const override;
  int16_t read() override;

  // Called from the USART's ISRs only. Inline (defined here, always_inline:
  // -Os otherwise shares one out-of-line copy among the ISRs) so that each
  // ISR in avr/main.cpp compiles to straight-line code on a static object:
  // an out-of-line call makes the ISR save every call-clobbered register
  // (~130 cycles a byte measured, against ~50 inline).
  // on_rx_complete returns the byte stored, or -1 when the ring was full
  // (the byte is dropped and counted); the ISRs that do not need it ignore it.
  __attribute__((always_inline)) inline int16_t on_rx_complete() {
    const uint8_t b = *r_.udr;
    const uint8_t head = rx_head_;
    const uint8_t next = static_cast<uint8_t>((head + 1) & (kRing - 1));
    if (next == rx_tail_) {
      rx_overflows_ = static_cast<uint8_t>(rx_overflows_ + 1);
      return -1;
    }
    rx_[head] = b;
    barrier();
    rx_head_ = next;
    return b;
  }
  __attribute__((always_inline)) inline void on_data_register_empty() {
    const uint8_t tail = tx_tail_;
    if (tx_head_ == tail) {
      *r_.ucsrb = static_cast<uint8_t>(*r_.ucsrb & ~(1 << UDRIE0));
      return;
    }
    *r_.udr = tx_[tail];
    barrier();
    tx_tail_ = static_cast<uint8_t>((tail + 1) & (kRing - 1));
  }

  uint8_t rx_overflows() const { return rx_overflows_; }
  /// Received bytes are waiting (inline, for the main loop's idle check).
  bool rx_waiting() const { return rx_head_ != rx_tail_; }
  uint8_t available_inline() const { return static_cast<uint8_t>((rx_head_ - rx_tail_) & (kRing - 1)); }

 protected:
  void send(uint8_t b) { *r_.udr = b; }
  void enable_udre() { *r_.ucsrb |= static_cast<uint8_t>(1 << UDRIE0); }
  void disable_udre() { *r_.ucsrb = static_cast<uint8_t>(*r_.ucsrb & ~(1 << UDRIE0)); }

  // The indices are volatile, the ring buffers are not: without this the
  // compiler may move a buffer access past the index update that publishes
  // (or frees) the slot to the other side (main loop vs ISR).
  static void barrier() { __asm__ __volatile__("" ::: "memory"); }

  UartRegs r_;
  uint8_t rx_[kRing];
  uint8_t tx_[kRing];
  volatile uint8_t rx_head_ = 0, rx_tail_ = 0;
  volatile uint8_t tx_head_ = 0, tx_tail_ = 0;
  volatile uint8_t rx_overflows_ = 0;
};

/// The host link's USART: besides the Uart's own rings it sends the bytes of
/// a 256-byte hal::TxRing it is given (the LinkServer's, attach_tx_ring), so
/// a frame is encoded once into that ring and the interrupt takes it from
/// there: no copy into the 64-byte ring, no poll pass a byte to move it.
/// Once attached, write() must not be used (the interrupt serves the ring).
/// It also counts the frame delimiters (0x00) received and read, so the main
/// loop wakes the link for a complete frame, not for every byte of one.
class HostUart : public Uart {
 public:
  /// Received bytes that wake the link without a delimiter: the decoder
  /// still drains undelimited bytes long before the 64-byte ring overflows.
  static constexpr uint8_t kRxWakeBytes = kRing / 2;

  explicit HostUart(const UartRegs& r) : Uart(r) {}

  int16_t read() override {
    const uint8_t tail = rx_tail_;
    if (rx_head_ == tail) return -1;
    const uint8_t b = rx_[tail];
    barrier();
    rx_tail_ = static_cast<uint8_t>((tail + 1) & (kRing - 1));
    if (b == 0) rx_delimiters_read_ = static_cast<uint8_t>(rx_delimiters_read_ + 1);
    return b;
  }
  /// A frame's delimiter is waiting in the receive ring, or kRxWakeBytes
  /// bytes are (inline, for the main loop's idle check).
  bool rx_frame_waiting() const {
    return rx_delimiters_in_ != rx_delimiters_read_ || available_inline() >= kRxWakeBytes;
  }
  /// USART receive complete: the Uart's ring, plus the delimiter count.
  __attribute__((always_inline)) inline void on_host_rx_complete() {
    if (on_rx_complete() == 0) rx_delimiters_in_ = static_cast<uint8_t>(rx_delimiters_in_ + 1);
  }

  bool attach_tx_ring(hal::TxRing* ring) override {
    ring_ = ring;
    return true;
  }
  void tx_ring_written() override { enable_udre(); }

  /// USART data register empty, attached: the ring's next byte, or the
  /// interrupt off when it is empty. Inline in the ISR (avr/main.cpp).
  __attribute__((always_inline)) inline void on_ring_data_register_empty() {
    hal::TxRing* const ring = ring_;
    if (ring == nullptr) {  // not attached: the Uart's own ring
      on_data_register_empty();
      return;
    }
    const uint8_t tail = ring->tail;
    if (ring->head == tail) {
      disable_udre();
      return;
    }
    send(ring->buf[tail]);
    ring->tail = static_cast<uint8_t>(tail + 1);
  }

 private:
  hal::TxRing* ring_ = nullptr;
  volatile uint8_t rx_delimiters_in_ = 0;  ///< stored by the receive interrupt (wraps)
  uint8_t rx_delimiters_read_ = 0;         ///< returned by read() (wraps)
};

}  // namespace avr
}  // namespace fw
}  // namespace htetro
