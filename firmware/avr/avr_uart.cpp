#include "avr/avr_uart.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

namespace htetro {
namespace fw {
namespace avr {

void Uart::begin(uint32_t baud) {
  // U2X: UBRR = F_CPU / (8 baud) - 1, rounded as Arduino does
  // (115200 -> 16, 117,647 baud, +2.1 %).
  const uint16_t ubrr = static_cast<uint16_t>((F_CPU / 4 / baud - 1) / 2);
  *r_.ucsra = static_cast<uint8_t>(1 << U2X0);
  *r_.ubrrh = static_cast<uint8_t>(ubrr >> 8);
  *r_.ubrrl = static_cast<uint8_t>(ubrr);
  *r_.ucsrc = static_cast<uint8_t>((1 << UCSZ01) | (1 << UCSZ00));  // 8N1
  *r_.ucsrb = static_cast<uint8_t>((1 << RXEN0) | (1 << TXEN0) | (1 << RXCIE0));
}

uint8_t Uart::write(const uint8_t* data, uint8_t n) {
  // One read of the ISR's index, one publication of the new head.
  uint8_t head = tx_head_;
  const uint8_t space = static_cast<uint8_t>((kRing - 1) - ((head - tx_tail_) & (kRing - 1)));
  if (n > space) n = space;
  for (uint8_t k = 0; k < n; ++k) {
    tx_[head] = data[k];
    head = static_cast<uint8_t>((head + 1) & (kRing - 1));
  }
  if (n) {
    barrier();
    tx_head_ = head;
    *r_.ucsrb |= static_cast<uint8_t>(1 << UDRIE0);
  }
  return n;
}

uint8_t Uart::tx_free() const {
  return static_cast<uint8_t>((kRing - 1) - ((tx_head_ - tx_tail_) & (kRing - 1)));
}

uint8_t Uart::available() const {
  return available_inline();
}

int16_t Uart::read() {
  if (rx_head_ == rx_tail_) return -1;
  const uint8_t b = rx_[rx_tail_];
  barrier();
  rx_tail_ = static_cast<uint8_t>((rx_tail_ + 1) & (kRing - 1));
  return b;
}

}  // namespace avr
}  // namespace fw
}  // namespace htetro
