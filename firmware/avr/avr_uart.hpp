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

  // Called from the USART's ISRs only. Inline (defined here) so that each
  // ISR in avr/main.cpp compiles to straight-line code on a static object:
  // an out-of-line call makes the ISR save every call-clobbered register
  // (~130 cycles a byte measured, against ~50 inline).
  void on_rx_complete() {
    const uint8_t b = *r_.udr;
    const uint8_t head = rx_head_;
    const uint8_t next = static_cast<uint8_t>((head + 1) & (kRing - 1));
    if (next == rx_tail_) {
      rx_overflows_ = static_cast<uint8_t>(rx_overflows_ + 1);
      return;
    }
    rx_[head] = b;
    barrier();
    rx_head_ = next;
  }
  void on_data_register_empty() {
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

 private:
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

}  // namespace avr
}  // namespace fw
}  // namespace htetro
