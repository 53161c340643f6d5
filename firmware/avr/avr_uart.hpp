// Register-level USART driver for the ATmega2560 (interrupt-driven rings,
// 64 bytes each way, 8N1, U2X). One object per USART, given its registers.
#pragma once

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

  // Called from the USART's ISRs only.
  void on_rx_complete();
  void on_data_register_empty();

  uint8_t rx_overflows() const { return rx_overflows_; }

 private:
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
