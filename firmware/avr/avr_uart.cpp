#include "avr/avr_uart.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

namespace htetro {
namespace fw {
namespace avr {

namespace {
// The indices are volatile, the ring buffers are not: without this the
// compiler may move a buffer access past the index update that publishes
// (or frees) the slot to the other side (main loop vs ISR).
inline void barrier() { __asm__ __volatile__("" ::: "memory"); }
}  // namespace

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
  uint8_t k = 0;
  while (k < n) {
    const uint8_t next = static_cast<uint8_t>((tx_head_ + 1) & (kRing - 1));
    if (next == tx_tail_) break;  // full
    tx_[tx_head_] = data[k++];
    barrier();
    tx_head_ = next;
  }
  if (k) *r_.ucsrb |= static_cast<uint8_t>(1 << UDRIE0);
  return k;
}

uint8_t Uart::tx_free() const {
  return static_cast<uint8_t>((kRing - 1) - ((tx_head_ - tx_tail_) & (kRing - 1)));
}

uint8_t Uart::available() const { return static_cast<uint8_t>((rx_head_ - rx_tail_) & (kRing - 1)); }

int16_t Uart::read() {
  if (rx_head_ == rx_tail_) return -1;
  const uint8_t b = rx_[rx_tail_];
  barrier();
  rx_tail_ = static_cast<uint8_t>((rx_tail_ + 1) & (kRing - 1));
  return b;
}

void Uart::on_rx_complete() {
  const uint8_t b = *r_.udr;
  const uint8_t next = static_cast<uint8_t>((rx_head_ + 1) & (kRing - 1));
  if (next == rx_tail_) {
    ++rx_overflows_;
    return;
  }
  rx_[rx_head_] = b;
  barrier();
  rx_head_ = next;
}

void Uart::on_data_register_empty() {
  if (tx_head_ == tx_tail_) {
    *r_.ucsrb &= static_cast<uint8_t>(~(1 << UDRIE0));
    return;
  }
  *r_.udr = tx_[tx_tail_];
  barrier();
  tx_tail_ = static_cast<uint8_t>((tx_tail_ + 1) & (kRing - 1));
}

}  // namespace avr
}  // namespace fw
}  // namespace htetro
