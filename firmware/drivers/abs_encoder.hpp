// The steering-encoder interface the application reads: one absolute
// encoder per module, raw counts over one turn.
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {

enum class EncoderStatus : uint8_t {
  Ok = 0,
  Timeout = 1,      ///< AMT20x: echo never came within the bounded wait
  Parity = 2,       ///< AS5048A: reply parity wrong
  ErrorFlag = 3,    ///< AS5048A: EF set (error register read and cleared)
  NotReady = 4,     ///< AS5048A: OCF = 0 (offset compensation not finished)
  Overflow = 5,     ///< AS5048A: COF = 1 (CORDIC overflow)
  MagnetField = 6,  ///< AS5048A: COMP_LOW or COMP_HIGH (field out of range)
  BadModule = 7,
};

class AbsoluteEncoder {
 public:
  /// Reads module's raw angle, 0 .. counts_per_turn()-1.
  virtual EncoderStatus read(uint8_t module, uint16_t* counts) = 0;
  virtual uint16_t counts_per_turn() const = 0;

 protected:
  ~AbsoluteEncoder() = default;
};

}  // namespace fw
}  // namespace htetro
